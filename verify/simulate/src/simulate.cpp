#include "trailercert/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <limits>
#include <stdexcept>

#include <Eigen/Cholesky>

namespace trailercert::sim {
namespace {

// Index i and weight w with at = (1 - w) s[i] + w s[i+1], clamped.
void locate(const std::vector<double>& s, double at, std::size_t& i, double& w) {
  if (s.size() < 2) throw std::invalid_argument("reference path needs at least two samples");
  at = std::clamp(at, s.front(), s.back());
  const auto it = std::upper_bound(s.begin(), s.end(), at);
  i = std::min<std::size_t>(static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - s.begin() - 1, 0)), s.size() - 2);
  w = (at - s[i]) / (s[i + 1] - s[i]);
}

double lerp(const std::vector<double>& v, std::size_t i, double w) { return (1.0 - w) * v[i] + w * v[i + 1]; }

// Row-wise interpolation of per-sample vectors (joint angles, slopes).
std::vector<double> lerp_rows(const std::vector<std::vector<double>>& rows, std::size_t i, double w) {
  std::vector<double> out(rows[i].size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = (1.0 - w) * rows[i][k] + w * rows[i + 1][k];
  return out;
}

}  // namespace

NominalPathPoint<double> ReferencePath::nominal(double at) const {
  std::size_t i = 0;
  double w = 0.0;
  locate(s, at, i, w);
  NominalPathPoint<double> p;
  p.kappa = lerp(kappa, i, w);
  p.joints = lerp_rows(joints, i, w);
  p.joint_slopes = lerp_rows(slopes, i, w);
  return p;
}

void ReferencePath::pose(double at, double& px, double& py, double& heading) const {
  std::size_t i = 0;
  double w = 0.0;
  locate(s, at, i, w);
  px = lerp(x, i, w);
  py = lerp(y, i, w);
  heading = lerp(theta, i, w);
}

ReferencePath reference_from_curvature(const VehicleGeometry& vehicle,
                                       const std::function<double(double)>& truck_curvature,
                                       double distance, double spacing) {
  if (!(distance > 0.0) || !(spacing > 0.0)) throw std::invalid_argument("reference_from_curvature: distance and spacing must be positive");
  const std::size_t n = vehicle.num_trailers();
  const double h = std::min(0.01, spacing / 4.0);
  Eigen::VectorXd state = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n + 3));
  auto rates = [&](double tau, const Eigen::VectorXd& xs) { return n_trailer_spatial<double>(vehicle, xs, 1, truck_curvature(tau)); };
  // Raw samples every RK4 step: last-axle arc length, pose, curvature, joints, slopes.
  ReferencePath raw;
  double arc = 0.0;
  auto record = [&](double tau, const Eigen::VectorXd& xs) {
    const double k = truck_curvature(tau);
    std::vector<double> joints(xs.data() + 3, xs.data() + 3 + n);
    const AxleMotion<double> m = propagate_axles(vehicle, joints, 1.0, k);
    const Eigen::VectorXd dx = rates(tau, xs);
    std::vector<double> slopes(n);
    for (std::size_t j = 0; j < n; ++j) slopes[j] = dx(static_cast<Eigen::Index>(3 + j)) / m.speed[n];
    raw.s.push_back(arc);
    raw.x.push_back(xs(0));
    raw.y.push_back(xs(1));
    raw.theta.push_back(xs(2));
    raw.kappa.push_back(k);
    raw.joints.push_back(std::move(joints));
    raw.slopes.push_back(std::move(slopes));
    return m.speed[n];
  };
  double tau = 0.0;
  double speed = record(tau, state);
  const long steps = static_cast<long>(std::ceil(distance / h));
  for (long k = 0; k < steps; ++k) {
    const Eigen::VectorXd k1 = rates(tau, state);
    const Eigen::VectorXd k2 = rates(tau + h / 2, state + h / 2 * k1);
    const Eigen::VectorXd k3 = rates(tau + h / 2, state + h / 2 * k2);
    const Eigen::VectorXd k4 = rates(tau + h, state + h * k3);
    state += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    tau += h;
    const double previous = speed;
    std::vector<double> joints(state.data() + 3, state.data() + 3 + n);
    if (!check_domain(vehicle, joints, truck_curvature(tau)).inside) {
      throw std::invalid_argument("reference_from_curvature: the vehicle leaves its domain of definition at " + std::to_string(tau) + " m");
    }
    const double current = propagate_axles(vehicle, joints, 1.0, truck_curvature(tau)).speed[n];
    arc += 0.5 * h * (previous + current);  // trapezoidal arc length of the last axle
    speed = record(tau, state);
  }
  // Resample uniformly in arc length.
  ReferencePath ref;
  for (double at = 0.0; at <= arc; at += spacing) {
    std::size_t i = 0;
    double w = 0.0;
    locate(raw.s, at, i, w);
    ref.s.push_back(at);
    ref.x.push_back(lerp(raw.x, i, w));
    ref.y.push_back(lerp(raw.y, i, w));
    ref.theta.push_back(lerp(raw.theta, i, w));
    ref.kappa.push_back(lerp(raw.kappa, i, w));
    ref.joints.push_back(lerp_rows(raw.joints, i, w));
    ref.slopes.push_back(lerp_rows(raw.slopes, i, w));
  }
  return ref;
}

ParameterSet extent(const VehicleGeometry& vehicle, const ReferencePath& reference, int direction) {
  const std::size_t n = vehicle.num_trailers();
  ParameterSet set{direction, 0.0, std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  for (std::size_t i = 0; i < reference.s.size(); ++i) {
    set.max_curvature = std::max(set.max_curvature, std::abs(reference.kappa[i]));
    const std::vector<double> eq = equilibrium_joints(vehicle, reference.kappa[i]);
    for (std::size_t k = 0; k < n; ++k) {
      set.joint_band[k] = std::max(set.joint_band[k], std::abs(reference.joints[i][k] - eq[k]));
      set.slope_bound[k] = std::max(set.slope_bound[k], std::abs(reference.slopes[i][k]));
    }
  }
  return set;
}

ReferencePath eight_reference(const VehicleGeometry& vehicle, double peak_curvature) {
  if (!(peak_curvature > 0.0)) throw std::invalid_argument("eight_reference: peak curvature must be positive");
  constexpr double lead = 20.0;
  // Each half of kappa_m sin(2 pi t / P) turns the truck by kappa_m P / pi = 5 pi / 3.
  const double period = 5.0 * std::numbers::pi * std::numbers::pi / (3.0 * peak_curvature);
  auto kappa = [=](double tau) {
    if (tau < lead || tau > lead + period) return 0.0;
    return peak_curvature * std::sin(2.0 * std::numbers::pi * (tau - lead) / period);
  };
  return reference_from_curvature(vehicle, kappa, period + 2.0 * lead);
}

std::string to_string(RunEnd end) {
  switch (end) {
    case RunEnd::reached_end: return "reached-end";
    case RunEnd::left_domain: return "left-domain";
    case RunEnd::left_tube: return "left-tube";
    case RunEnd::stalled: return "stalled";
    case RunEnd::integration_failure: return "integration-failure";
  }
  return "unknown";
}

ClosedLoopRun simulate_closed_loop(const VehicleGeometry& vehicle, const ReferencePath& reference,
                                   const Eigen::RowVectorXd& K, const Eigen::MatrixXd& P,
                                   const Eigen::VectorXd& initial_error, const ClosedLoopOptions& options) {
  const std::size_t n = vehicle.num_trailers();
  const Eigen::Index nx = static_cast<Eigen::Index>(n + 2);
  if (K.size() != nx || P.rows() != nx || P.cols() != nx || initial_error.size() != nx) {
    throw std::invalid_argument("simulate_closed_loop: K, P and the initial error must match the error state (n + 2)");
  }
  const int d = options.direction;
  const double kappa_max = vehicle.max_curvature();
  const double s_start = d > 0 ? 0.0 : reference.length();
  const double s_goal = d > 0 ? reference.length() : 0.0;

  auto input = [&](const NominalPathPoint<double>& nominal, const Eigen::VectorXd& e) {
    double k = nominal.kappa + K.dot(e);
    if (options.saturate) k = std::clamp(k, -kappa_max, kappa_max);
    return k;
  };
  auto rhs = [&](double, const Eigen::VectorXd& y) {
    const NominalPathPoint<double> nominal = reference.nominal(y(0));
    const Eigen::VectorXd e = y.tail(nx);
    double s_rate = 0.0;
    const Eigen::VectorXd de = path_error_rates<double>(vehicle, d, nominal, e, input(nominal, e) - nominal.kappa, &s_rate);
    Eigen::VectorXd dy(nx + 1);
    dy(0) = s_rate;
    dy.tail(nx) = de;
    return dy;
  };
  struct Margins {
    double domain, tube, progress;
    std::string violated;
  };
  auto margins = [&](const Eigen::VectorXd& y) {
    const NominalPathPoint<double> nominal = reference.nominal(y(0));
    const Eigen::VectorXd e = y.tail(nx);
    std::vector<double> joints(n);
    for (std::size_t k = 0; k < n; ++k) joints[k] = nominal.joints[k] + e(static_cast<Eigen::Index>(2 + k));
    const DomainCheck dc = check_domain(vehicle, joints, input(nominal, e));
    const double path_curvature = nominal_path_curvature(vehicle, nominal);
    return Margins{dc.margin, 1.0 - path_curvature * e(0), d > 0 ? s_goal - y(0) : y(0) - s_goal, dc.violated};
  };
  auto event = [&](double, const Eigen::VectorXd& y) {
    const Margins m = margins(y);
    return std::min({m.domain, m.tube, m.progress});
  };

  Eigen::VectorXd y0(nx + 1);
  y0(0) = s_start;
  y0.tail(nx) = initial_error;
  IntegrationSettings settings;
  settings.max_step = options.record_spacing;
  settings.relative_tolerance = 1e-8;
  settings.absolute_tolerance = 1e-10;
  const double horizon = options.max_distance_factor * std::max(reference.length(), 1.0);
  const Trajectory traj = integrate(rhs, 0.0, horizon, y0, settings, event);

  ClosedLoopRun run;
  const double V0 = initial_error.dot(P * initial_error);
  for (std::size_t k = 0; k < traj.s.size(); ++k) {
    const Eigen::VectorXd& y = traj.x[k];
    const Eigen::VectorXd e = y.tail(nx);
    const NominalPathPoint<double> nominal = reference.nominal(y(0));
    run.distance.push_back(traj.s[k]);
    run.path_s.push_back(y(0));
    run.error.push_back(e);
    run.V.push_back(e.dot(P * e));
    run.kappa.push_back(input(nominal, e));
    double px = 0.0, py = 0.0, heading = 0.0;
    reference.pose(y(0), px, py, heading);
    run.x.push_back(px - e(0) * std::sin(heading));  // z~ along the left normal
    run.y.push_back(py + e(0) * std::cos(heading));
    if (k > 0 && V0 > 0.0) {
      const double rise = (run.V[k] - run.V[k - 1]) / V0;
      run.max_V_increase = std::isfinite(rise) ? std::max(run.max_V_increase, rise) : std::numeric_limits<double>::infinity();
    }
  }
  run.final_error_norm = run.error.empty() ? 0.0 : run.error.back().norm();
  if (traj.status == IntegrationStatus::kEvent) {
    const Margins m = margins(traj.x.back());
    const double smallest = std::min({m.domain, m.tube, m.progress});
    if (m.progress <= smallest) {
      run.end = RunEnd::reached_end;
    } else if (m.domain <= smallest) {
      run.end = RunEnd::left_domain;
      run.detail = m.violated.empty() ? "the domain of definition (2.21) (|beta_i| < pi/2, C_i > 0)" : m.violated;
    } else {
      run.end = RunEnd::left_tube;
      run.detail = "1 - kappa_r z~ > 0";
    }
  } else if (traj.status == IntegrationStatus::kCompleted) {
    run.end = RunEnd::stalled;
    run.detail = "did not reach the end of the reference within " + std::to_string(horizon) + " m";
  } else {
    run.end = RunEnd::integration_failure;
    run.detail = to_string(traj.status);
  }
  return run;
}

MonteCarlo monte_carlo(const VehicleGeometry& vehicle, const ReferencePath& reference,
                       const Eigen::RowVectorXd& K, const Eigen::MatrixXd& P, double level, int runs,
                       std::uint64_t seed, const ClosedLoopOptions& options) {
  if (!(level > 0.0) || runs < 0) throw std::invalid_argument("monte_carlo: level must be positive and runs >= 0");
  const Eigen::LLT<Eigen::MatrixXd> llt(P);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("monte_carlo: P must be positive definite");
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  MonteCarlo mc;
  mc.level = level;
  const Eigen::Index nx = P.rows();
  for (int r = 0; r < runs; ++r) {
    Eigen::VectorXd u(nx);
    for (Eigen::Index i = 0; i < nx; ++i) u(i) = normal(rng);
    u /= u.norm();
    // x' P x = level with P = L L': x = sqrt(level) L^-T u.
    const Eigen::VectorXd x0 = std::sqrt(level) * llt.matrixU().solve(u);
    const ClosedLoopRun run = simulate_closed_loop(vehicle, reference, K, P, x0, options);
    ++mc.runs;
    const bool grew = run.max_V_increase > 1e-9;
    // Every run that does not reach the end (left the domain or tube, stalled, failed) counts.
    const bool left = run.end != RunEnd::reached_end;
    mc.V_grew += grew ? 1 : 0;
    mc.left_domain += left ? 1 : 0;
    if (run.end == RunEnd::reached_end && run.V.back() < 0.01 * level) ++mc.converged;
    if (grew || left) mc.counterexamples.push_back(x0);
  }
  return mc;
}

}  // namespace trailercert::sim
