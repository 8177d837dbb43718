// The nonlinear closed loop: the figure-eight reference is consistent with the model, the
// reverse run with the LQ gain converges from a Paper C-like initial error, and without
// feedback the reversing vehicle leaves its domain of definition.
#include <gtest/gtest.h>

#include <cmath>

#include "trailercert/lq.hpp"
#include "trailercert/simulate.hpp"

namespace trailercert {
namespace {

VehicleGeometry truck() { return load_vehicle(std::string(TRAILERCERT_VEHICLES_DIR) + "/truck-dolly-trailer.yaml"); }

Eigen::RowVectorXd lq_gain(const VehicleGeometry& v, int direction, Eigen::MatrixXd* P) {
  const Linearization lin = linearize_path_error(v, direction, as_nominal(*circular_equilibrium(v, 0.0)));
  const lq::CareSolution care = lq::solve_care(lin.A, lin.B, Eigen::MatrixXd::Identity(4, 4), Eigen::MatrixXd::Identity(1, 1));
  *P = care.P;
  return care.K.row(0);
}

TEST(Simulate, EightReferenceIsAFeasiblePathOfTheModel) {
  const VehicleGeometry v = truck();
  const sim::ReferencePath ref = sim::eight_reference(v, 0.07);
  ASSERT_GT(ref.length(), 200.0);
  // The nominal error model along the reference is at rest: zero error stays zero.
  for (double s = 1.0; s < ref.length() - 1.0; s += 7.3) {
    const NominalPathPoint<double> p = ref.nominal(s);
    const Eigen::VectorXd de = path_error_rates<double>(v, -1, p, Eigen::VectorXd::Zero(4), 0.0);
    EXPECT_LT(de.norm(), 2e-3) << "at s = " << s;  // linear interpolation of 5 cm samples
  }
  // Two loops of opposite sense: the truck curvature changes sign, the heading turns both ways.
  double lo = 0.0, hi = 0.0;
  for (double k : ref.kappa) {
    lo = std::min(lo, k);
    hi = std::max(hi, k);
  }
  EXPECT_NEAR(hi, 0.07, 1e-3);
  EXPECT_NEAR(lo, -0.07, 1e-3);
  const ParameterSet extent = sim::extent(v, ref, -1);
  EXPECT_NEAR(extent.max_curvature, 0.07, 1e-3);
  EXPECT_GT(extent.slope_bound[0], 0.0);
}

TEST(Simulate, ReverseEightConvergesWithFeedbackAndDivergesWithout) {
  const VehicleGeometry v = truck();
  const sim::ReferencePath ref = sim::eight_reference(v, 0.07);
  Eigen::MatrixXd P;
  const Eigen::RowVectorXd K = lq_gain(v, -1, &P);
  Eigen::VectorXd x0(4);
  x0 << 0.5, 0.05, 0.0, 0.0;  // like Paper C: lateral offset and heading error
  sim::ClosedLoopOptions o;
  o.direction = -1;
  const sim::ClosedLoopRun run = sim::simulate_closed_loop(v, ref, K, P, x0, o);
  EXPECT_EQ(run.end, sim::RunEnd::reached_end) << run.detail;
  EXPECT_LT(run.final_error_norm, 1e-3 * x0.norm());
  EXPECT_LT(run.V.back(), 1e-6 * run.V.front());
  EXPECT_GT(run.path_s.front(), run.path_s.back());  // driven from the end of the path to its start

  const sim::ClosedLoopRun open = sim::simulate_closed_loop(v, ref, Eigen::RowVectorXd::Zero(4), P, x0, o);
  EXPECT_EQ(open.end, sim::RunEnd::left_domain);
  EXPECT_FALSE(open.detail.empty());
}

TEST(Simulate, MonteCarloIsSeededAndCountsFailures) {
  const VehicleGeometry v = truck();
  const sim::ReferencePath ref = sim::eight_reference(v, 0.07);
  Eigen::MatrixXd P;
  const Eigen::RowVectorXd K = lq_gain(v, -1, &P);
  sim::ClosedLoopOptions o;
  o.direction = -1;
  const sim::MonteCarlo a = sim::monte_carlo(v, ref, K, P, 1e-3, 8, 42, o);
  const sim::MonteCarlo b = sim::monte_carlo(v, ref, K, P, 1e-3, 8, 42, o);
  EXPECT_EQ(a.runs, 8);
  EXPECT_EQ(a.converged, b.converged);
  EXPECT_EQ(a.left_domain, 0);
  // Without feedback every reversing run is a counterexample.
  const sim::MonteCarlo c = sim::monte_carlo(v, ref, Eigen::RowVectorXd::Zero(4), P, 1e-3, 4, 42, o);
  EXPECT_EQ(static_cast<int>(c.counterexamples.size()), 4);
}

}  // namespace
}  // namespace trailercert
