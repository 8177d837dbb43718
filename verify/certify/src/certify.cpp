#include "trailercert/certify.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "trailercert/lq.hpp"

#ifndef TRAILERCERT_VERSION
#define TRAILERCERT_VERSION "unknown"
#endif

namespace trailercert {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double min_eigenvalue(const Eigen::MatrixXd& M) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

double abs_sum(const Eigen::MatrixXd& M) { return M.cwiseAbs().sum(); }

// An enclosure of the sum of |M_ij| whose upper end is never below the exact sum.
Interval abs_sum_upper(const Eigen::MatrixXd& M) {
  Interval s(0.0);
  for (Eigen::Index k = 0; k < M.size(); ++k) s = s + Interval(std::abs(M.data()[k]));
  return s;
}

// The initial error of the closed-loop demonstration, like Paper C's: a lateral offset and a
// heading error, joint angles at their nominal values.
Eigen::VectorXd demonstration_error(std::size_t num_states) {
  Eigen::VectorXd e = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(num_states));
  e(0) = 0.5;
  if (num_states > 1) e(1) = 0.05;
  return e;
}

}  // namespace

bool CertifyOptions::IsValid(std::string* reason) const {
  auto fail = [&](const std::string& why) {
    if (reason != nullptr) *reason = why;
    return false;
  };
  if (direction != 1 && direction != -1) return fail("direction must be +1 (forward) or -1 (backward)");
  if (!std::isfinite(max_curvature)) return fail("max_curvature must be finite");
  if (!(joint_band >= 0.0 && joint_band < 1.5)) return fail("joint_band must lie in [0, 1.5) rad");
  if (!(slope_bound >= 0.0 && std::isfinite(slope_bound))) return fail("slope_bound must be finite and >= 0");
  if (!(decay_rate > 0.0 && std::isfinite(decay_rate))) return fail("decay_rate must be finite and > 0");
  if (!(lmi_margin > 0.0 && lmi_margin < 1.0)) return fail("lmi_margin must lie in (0, 1)");
  for (double w : lq_state_weights) {
    if (!(w >= 0.0 && std::isfinite(w))) return fail("lq_state_weights must be finite and >= 0");
  }
  if (!(lq_input_weight > 0.0 && std::isfinite(lq_input_weight))) return fail("lq_input_weight must be finite and > 0");
  if (monte_carlo_runs < 0) return fail("monte_carlo_runs must be >= 0");
  return ldi.IsValid(reason);
}

ParameterSet CertifyOptions::parameter_set(const VehicleGeometry& vehicle) const {
  if (set) {
    ParameterSet s = *set;
    s.direction = direction;
    return s;
  }
  const std::size_t n = vehicle.num_trailers();
  const double limit = std::min(vehicle.max_curvature(), equilibrium_curvature_limit(vehicle));
  return ParameterSet{direction, max_curvature < 0.0 ? 0.8 * limit : max_curvature,
                      std::vector<double>(n, joint_band), std::vector<double>(n, slope_bound)};
}

CertifyResult certify(const VehicleGeometry& vehicle, const CertifyOptions& options) {
  const auto t_start = Clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw InputError("<options>", "certify", "", why);
  CertifyResult r;
  r.vehicle = vehicle;
  r.options = options;
  r.set = options.parameter_set(vehicle);
  validate_parameter_set(vehicle, r.set, "<options>");
  const std::size_t nx = vehicle.num_trailers() + 2;
  if (!options.lq_state_weights.empty() && options.lq_state_weights.size() != nx) {
    throw InputError("<options>", "lq_state_weights", std::to_string(options.lq_state_weights.size()) + " entries",
                     "needs one weight per error state (" + std::to_string(nx) + ")");
  }

  // 1. The proved LDI.
  try {
    r.ldi = ldi::build_ldi(vehicle, r.set, options.ldi);
  } catch (const std::runtime_error& e) {
    r.reason = std::string("no proved LDI for this parameter set: ") + e.what();
    r.seconds.total = since(t_start);
    return r;
  }
  r.seconds.optimization = r.ldi.optimization_seconds;
  r.seconds.interval_proof = r.ldi.proof_seconds;

  for (const ldi::EntryBound& e : r.ldi.entries) {
    if (!std::isfinite(e.lo) || !std::isfinite(e.hi)) {
      r.reason = "the parameter set reaches where the linearized model is unbounded in interval arithmetic (" + e.name +
                 " has no finite bound: a joint angle near pi/2 or outside the domain of definition)";
      r.seconds.total = since(t_start);
      return r;
    }
  }

  // 2. LQ on the straight path, in the certified direction.
  auto t0 = Clock::now();
  const Linearization straight = linearize_path_error(vehicle, options.direction, as_nominal(*circular_equilibrium(vehicle, 0.0)));
  Eigen::VectorXd q = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(nx));
  for (std::size_t i = 0; i < options.lq_state_weights.size(); ++i) q(static_cast<Eigen::Index>(i)) = options.lq_state_weights[i];
  try {
    const lq::CareSolution care = lq::solve_care(straight.A, straight.B, q.asDiagonal().toDenseMatrix(),
                                                 Eigen::MatrixXd::Constant(1, 1, options.lq_input_weight));
    r.K_lq = care.K;
    r.P_lq = care.P;
  } catch (const lq::LqError& e) {
    r.reason = std::string("no LQ gain on the straight path: ") + e.what();
    r.seconds.total = since(t_start);
    return r;
  }
  r.seconds.lq = since(t0);

  // 3. LMI synthesis close to the LQ gain, (4.48)-(4.50).
  t0 = Clock::now();
  std::vector<lmi::Vertex> vertices;
  vertices.reserve(r.ldi.vertices.size());
  for (const ldi::Vertex& v : r.ldi.vertices) vertices.push_back({v.A, v.B});
  lmi::Options lmi_options;
  lmi_options.margin = options.lmi_margin;
  r.design = lmi::synthesize_near_gain(vertices, r.K_lq, options.decay_rate, lmi_options);
  r.seconds.sdp = since(t0);
  r.decay_rate = options.decay_rate;
  if (!r.design.feasible) {
    // The message says whether the solver proved infeasibility or merely stopped.
    r.reason = "no K and P from the LMIs (4.48)-(4.50) for this parameter set at decay rate " +
               std::to_string(options.decay_rate) + ": " + r.design.message;
    r.seconds.total = since(t_start);
    return r;
  }

  // 4. Margins in double; the exact checker confirms them.  P is normalized so lambda_min = 1.
  t0 = Clock::now();
  r.K = r.design.K;
  Eigen::MatrixXd P = 0.5 * (r.design.P + r.design.P.transpose());
  const double p_min = min_eigenvalue(P);
  if (!(p_min > 0.0)) {
    r.reason = "the synthesized P is not positive definite in double precision";
    r.seconds.total = since(t_start);
    return r;
  }
  P /= p_min;
  r.P = 0.5 * (P + P.transpose());
  r.margin_P = 0.5 * min_eigenvalue(r.P);
  const std::vector<double> margins = lmi::vertex_margins(vertices, r.K, r.P, r.decay_rate);
  const double smallest = *std::min_element(margins.begin(), margins.end());
  r.smallest_vertex_eigenvalue = smallest;
  r.margin_vertices = 0.5 * smallest;
  // ||dM||_2 <= 2 ||P||_2 (||dA||_2 + ||dB||_2 ||K||_2), each norm bounded by its entry sum.
  // In outward-rounded intervals, so that the exact recomputation can never exceed the record
  // (a relative allowance is not enough when the radii are subnormal).
  r.perturbation_bound = (Interval(2.0) * abs_sum_upper(r.P) *
                          (abs_sum_upper(r.ldi.fixed_radius_A) + abs_sum_upper(r.ldi.fixed_radius_B) * abs_sum_upper(r.K)))
                             .hi();
  // The eigenvalues in double are accurate to about 1e-16 ||M||; demand far more than that, with
  // ||M|| <= 2 ||P|| (||A|| + ||B|| ||K|| + eps) bounded by entry sums over the vertices.
  double vertex_scale = 0.0;
  for (const ldi::Vertex& v : r.ldi.vertices) {
    vertex_scale = std::max(vertex_scale, abs_sum(v.A) + abs_sum(v.B) * abs_sum(r.K) + r.decay_rate);
  }
  const double rounding_floor = 1e-12 * 2.0 * abs_sum(r.P) * vertex_scale;
  r.seconds.margins = since(t0);
  if (!(smallest > rounding_floor)) {
    r.reason = "the synthesized K and P do not satisfy the vertex LMIs in double precision (smallest eigenvalue " +
               std::to_string(smallest) + ")";
  } else if (!(r.margin_vertices > r.perturbation_bound)) {
    r.reason = "the vertex margin " + std::to_string(r.margin_vertices) +
               " does not cover the fixed entries' perturbation bound " + std::to_string(r.perturbation_bound);
  } else {
    r.certified = true;
  }

  // 5. Falsification: the nonlinear closed loop on a figure eight, and Monte Carlo.
  // A figure eight needs some curvature: below 1 % of kappa_max (e.g. a straight-lines-only
  // parameter set) the demonstration is skipped rather than made kilometres long.
  if (options.simulate && r.certified && r.set.max_curvature >= 0.01 * vehicle.max_curvature()) {
    t0 = Clock::now();
    sim::ClosedLoopOptions sim_options;
    sim_options.direction = options.direction;
    r.reference = sim::eight_reference(vehicle, 0.8 * r.set.max_curvature);
    r.reference_extent = sim::extent(vehicle, r.reference, options.direction);
    const Eigen::RowVectorXd K = r.K.row(0);
    r.run = sim::simulate_closed_loop(vehicle, r.reference, K, r.P, demonstration_error(nx), sim_options);
    r.open_loop_run = sim::simulate_closed_loop(vehicle, r.reference, Eigen::RowVectorXd::Zero(K.size()), r.P,
                                                demonstration_error(nx), sim_options);
    // The level set: |z~| <= 0.3 m and every angle error <= 0.05 rad on it.
    const Eigen::MatrixXd Pinv = r.P.inverse();
    double level = 0.3 * 0.3 / Pinv(0, 0);
    for (Eigen::Index i = 1; i < static_cast<Eigen::Index>(nx); ++i) level = std::min(level, 0.05 * 0.05 / Pinv(i, i));
    r.monte_carlo = sim::monte_carlo(vehicle, r.reference, K, r.P, level, options.monte_carlo_runs, options.seed, sim_options);
    r.seconds.simulation = since(t0);
  }

  // 6. The independent checker decides: the certificate exists only if it accepts it.
  if (r.certified) {
    t0 = Clock::now();
    r.seconds.total = since(t_start);
    std::string text = certificate_json(r, tool_version()).dump(1) + "\n";
    r.check = check::check_certificate(text, "<the certificate of this run>");
    r.seconds.check = since(t0);
    if (r.check.verdict == check::Verdict::valid) {
      r.certificate = std::move(text);
    } else {
      r.certified = false;
      r.reason = "the independent checker rejected the certificate: claim '" + r.check.claim + "' at " + r.check.where +
                 ": " + r.check.detail;
    }
  }
  r.seconds.total = since(t_start);
  return r;
}

const char* tool_version() { return TRAILERCERT_VERSION; }

}  // namespace trailercert
