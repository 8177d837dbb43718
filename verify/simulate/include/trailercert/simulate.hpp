// trailercert::simulate — the nonlinear closed loop kappa = kappa_r + K x~ on the vehicle, and
// Monte Carlo falsification of a Lyapunov certificate.  Simulation is falsification, never
// proof: a run in which V grows or the vehicle leaves its domain of definition is a
// counterexample to be reported, and runs that behave prove nothing.
//
//   ReferencePath ref = eight_reference(vehicle, 0.07);       // a figure eight, driven forward
//   ClosedLoopRun run = simulate_closed_loop(vehicle, ref, K, P, x0, {.direction = -1});
//   MonteCarlo mc = monte_carlo(vehicle, ref, K, P, level, 200, /*seed=*/1, {.direction = -1});
//
// The reference is the path of the last axle with the vehicle's joint angles and truck
// curvature along it, produced by simulating the vehicle forward; it is feasible for the model
// in both directions (the kinematics are reversible), so the reverse run follows it from its
// end to its start.  The closed loop is integrated in the Frenet frame of the reference: the
// state is (s, x~) with the exact nonlinear error model (4.33)-(4.35), per metre driven by the
// truck.  Positions for plots are recovered as reference(s) + z~ * normal(s).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trailercert/models.hpp"

namespace trailercert::sim {

// Samples of the nominal path, uniform in the last axle's arc length s.
struct ReferencePath {
  std::vector<double> s, x, y, theta, kappa;   // kappa: the truck's nominal curvature
  std::vector<std::vector<double>> joints;     // beta_r in state order, per sample
  std::vector<std::vector<double>> slopes;     // d beta_r / ds, per sample
  double length() const { return s.empty() ? 0.0 : s.back(); }
  // Linear interpolation, clamped to [0, length()].
  NominalPathPoint<double> nominal(double at) const;
  void pose(double at, double& px, double& py, double& heading) const;
};

// The smallest parameter set (models/parameter_set.hpp) that contains every sample of the
// reference: largest |kappa_r|, |beta_r - beta_e(kappa_r)| and |d beta_r / ds| per joint.
ParameterSet extent(const VehicleGeometry& vehicle, const ReferencePath& reference, int direction);

// Drives the vehicle forward from the straight configuration with truck curvature
// kappa(distance) for `distance` metres, samples every `spacing` metres of the last axle's path.
ReferencePath reference_from_curvature(const VehicleGeometry& vehicle,
                                       const std::function<double(double)>& truck_curvature,
                                       double distance, double spacing = 0.05);

// A figure eight: straight, a sinusoidal-curvature pair of opposite loops (peak curvature
// `peak_curvature`, each turning 300 degrees), straight.  The Paper C test case is this path
// driven in reverse.
ReferencePath eight_reference(const VehicleGeometry& vehicle, double peak_curvature);

struct ClosedLoopOptions {
  int direction = -1;
  bool saturate = true;            // |kappa| <= kappa_max of the truck
  double max_distance_factor = 3;  // give up after this many reference lengths driven
  double record_spacing = 0.25;    // metres driven between recorded samples
};

enum class RunEnd { reached_end, left_domain, left_tube, stalled, integration_failure };
std::string to_string(RunEnd end);

struct ClosedLoopRun {
  RunEnd end = RunEnd::integration_failure;
  std::vector<double> distance;             // driven by the truck [m]
  std::vector<double> path_s;               // along the reference
  std::vector<Eigen::VectorXd> error;       // x~
  std::vector<double> V;                    // x~' P x~
  std::vector<double> kappa;                // applied truck curvature
  std::vector<double> x, y;                 // last axle in the plane
  double max_V_increase = 0.0;              // largest V(k+1) - V(k) over the run, relative to V(0)
  double final_error_norm = 0.0;
  std::string detail;                       // e.g. which domain condition failed
};

ClosedLoopRun simulate_closed_loop(const VehicleGeometry& vehicle, const ReferencePath& reference,
                                   const Eigen::RowVectorXd& K, const Eigen::MatrixXd& P,
                                   const Eigen::VectorXd& initial_error, const ClosedLoopOptions& options = {});

struct MonteCarlo {
  int runs = 0;
  int V_grew = 0;        // runs in which V increased anywhere by more than 1e-9 V(0)
  int left_domain = 0;   // runs that did not reach the end: left the domain or the tube, or stalled
  int converged = 0;     // runs that reached the end with V below 1 % of V(0)
  double level = 0.0;    // initial errors on the level set V = level
  std::vector<Eigen::VectorXd> counterexamples;  // initial errors of the runs that failed
};

// N initial errors drawn (seeded) uniformly on the ellipsoid x~' P x~ = level, each driven
// along the reference from its start (forward) or its end (backward).
MonteCarlo monte_carlo(const VehicleGeometry& vehicle, const ReferencePath& reference,
                       const Eigen::RowVectorXd& K, const Eigen::MatrixXd& P, double level, int runs,
                       std::uint64_t seed, const ClosedLoopOptions& options = {});

}  // namespace trailercert::sim
