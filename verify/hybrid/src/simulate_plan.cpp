// Closed-loop simulation of planned paths (falsification, never proof).
#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "trailercert/hybrid.hpp"
#include "trailercert/report.hpp"
#include "trailercert/simulate.hpp"

namespace trailercert::hybrid {
namespace {

// The primitive's nominal path as a sim::ReferencePath: in the path's forward order (driving
// order reversed for backward primitives), arc length of the last axle, every sample interval
// refined by RK4 from its sample (the nominal of hybrid.hpp).
sim::ReferencePath reference_of(const VehicleGeometry& vehicle, const lattice::Primitive& p) {
  constexpr int kSub = 4;
  const std::size_t n = vehicle.num_trailers();
  std::vector<Eigen::VectorXd> states;
  std::vector<double> us;
  for (std::size_t k = 0; k + 1 < p.s.size(); ++k) {
    Eigen::VectorXd z = p.z[k];
    const double h = (p.s[k + 1] - p.s[k]) / kSub;
    for (int i = 0; i < kSub; ++i) {
      states.push_back(z);
      us.push_back(p.u[k]);
      z = lattice::primitive_step(vehicle, p.direction, z, p.u[k], h);
    }
  }
  states.push_back(p.z.back());
  if (p.direction < 0) std::reverse(states.begin(), states.end());
  sim::ReferencePath ref;
  double arc = 0.0;
  for (std::size_t k = 0; k < states.size(); ++k) {
    const Eigen::VectorXd& z = states[k];
    if (k > 0) arc += std::hypot(z(0) - states[k - 1](0), z(1) - states[k - 1](1));
    const NominalPathPoint<double> nominal = nominal_point(vehicle, p.direction, z);
    ref.s.push_back(arc);
    ref.x.push_back(z(0));
    ref.y.push_back(z(1));
    ref.theta.push_back(z(2));
    ref.kappa.push_back(nominal.kappa);
    ref.joints.push_back(nominal.joints);
    ref.slopes.push_back(nominal.joint_slopes);
  }
  (void)n;
  return ref;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

PlanSimulation simulate_plan(const lattice::Lattice& lattice, const std::vector<ControllerCertificate>& controllers,
                             const std::vector<int>& primitive_ids, const PlanSimulationOptions& options) {
  const VehicleGeometry& vehicle = lattice.vehicle;
  const Eigen::Index nx = static_cast<Eigen::Index>(vehicle.num_trailers() + 2);
  std::vector<sim::ReferencePath> refs;
  std::vector<const ControllerCertificate*> ctrl;
  PlanSimulation out;
  double driven = 0.0;
  out.distance.push_back(0.0);
  for (int id : primitive_ids) {
    if (id < 0 || static_cast<std::size_t>(id) >= lattice.primitives.size()) {
      throw std::invalid_argument("simulate_plan: unknown primitive id " + std::to_string(id));
    }
    const lattice::Primitive& p = lattice.primitives[static_cast<std::size_t>(id)];
    const ControllerCertificate* c = nullptr;
    for (const ControllerCertificate& cc : controllers) c = cc.direction == p.direction ? &cc : c;
    if (c == nullptr) throw std::invalid_argument("simulate_plan: no controller for the direction of primitive " + std::to_string(id));
    refs.push_back(reference_of(vehicle, p));
    ctrl.push_back(c);
    driven += p.length;
    out.distance.push_back(driven);
  }
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> finals;
  for (int r = 0; r < options.runs; ++r) {
    Eigen::VectorXd x(nx);
    for (Eigen::Index i = 0; i < nx; ++i) x(i) = options.initial_error * normal(rng);
    std::vector<double> norms{x.norm()};
    std::vector<std::array<double, 2>> trace{{0.0, x.norm()}};
    bool diverged = false;
    for (std::size_t k = 0; k < refs.size() && !diverged; ++k) {
      sim::ClosedLoopOptions o;
      o.direction = lattice.primitives[static_cast<std::size_t>(primitive_ids[k])].direction;
      o.record_spacing = 0.5;
      const sim::ClosedLoopRun run = sim::simulate_closed_loop(vehicle, refs[k], ctrl[k]->K, ctrl[k]->P, x, o);
      if (run.end != sim::RunEnd::reached_end || run.error.empty()) {
        diverged = true;
        break;
      }
      for (std::size_t q = 1; q < run.error.size(); ++q) {
        trace.push_back({out.distance[k] + run.distance[q], run.error[q].norm()});
      }
      x = run.error.back();
      for (Eigen::Index i = 0; i < nx; ++i) x(i) += options.disturbance * normal(rng);
      trace.push_back({out.distance[k + 1], x.norm()});  // the kick at the vertex
      norms.push_back(x.norm());
      diverged = !(x.norm() < options.divergence);
    }
    out.diverged += diverged ? 1 : 0;
    for (double v : norms) out.max_error = std::max(out.max_error, v);
    if (!diverged) finals.push_back(norms.back());
    out.error_norm.push_back(std::move(norms));
    out.trace.push_back(std::move(trace));
  }
  out.final_error_median = median(finals);
  return out;
}

std::string plan_simulation_svg(const std::vector<std::pair<std::string, PlanSimulation>>& runs) {
  static const char* colors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd"};
  report::LinePlot plot;
  plot.title = "Closed-loop tracking error along the plan (disturbance kicks at the vertices)";
  plot.x_label = "distance driven [m]";
  plot.y_label = "|x~|";
  plot.log_y = true;
  for (std::size_t g = 0; g < runs.size(); ++g) {
    const PlanSimulation& s = runs[g].second;
    // At most eight runs per plan are drawn (the legend counts all): the file stays small.
    for (std::size_t r = 0; r < std::min<std::size_t>(s.trace.size(), 8); ++r) {
      report::Series series;
      series.label = r == 0 ? runs[g].first + " (" + std::to_string(s.trace.size()) + " runs, " +
                                  std::to_string(s.diverged) + " diverged)"
                            : "";
      for (const auto& point : s.trace[r]) {
        series.x.push_back(point[0]);
        series.y.push_back(point[1]);
      }
      series.color = colors[g % 4];
      series.dashed = g % 2 == 0;
      plot.series.push_back(std::move(series));
    }
  }
  return report::standalone_svg(report::svg(plot));
}

}  // namespace trailercert::hybrid
