// The parameter set's model expressions: equilibrium joints without radii, the Dual-number
// Jacobian against autodiff, and interval enclosure of the Jacobian over boxes.
#include <gtest/gtest.h>

#include <random>

#include "test_support.hpp"

namespace trailercert {
namespace {

TEST(ParameterSet, EquilibriumJointsAgreeWithTheRadiusForm) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const VehicleGeometry v = trial == 0 ? test::default_truck()
                                         : test::random_vehicle(rng, 1 + trial % 4, trial % 3 == 0);
    const double limit = equilibrium_existence_limit(v);
    const double cap = std::isfinite(limit) ? 0.95 * limit : 0.5;
    const double kappa = test::uniform(rng, -cap, cap);
    const auto eq = circular_equilibrium(v, kappa);
    ASSERT_TRUE(eq.has_value());
    const std::vector<double> joints = equilibrium_joints(v, kappa);
    for (std::size_t k = 0; k < joints.size(); ++k) EXPECT_NEAR(joints[k], eq->joints[k], 1e-12);
  }
}

TEST(ParameterSet, DualJacobianEqualsAutodiff) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 100; ++trial) {
    const VehicleGeometry v = trial == 0 ? test::default_truck() : test::random_vehicle(rng, trial % 4, false);
    const std::size_t n = v.num_trailers(), nx = n + 2;
    NominalPathPoint<double> p;
    p.kappa = test::uniform(rng, -0.1, 0.1);
    for (std::size_t k = 0; k < n; ++k) {
      p.joints.push_back(test::uniform(rng, -0.4, 0.4));
      p.joint_slopes.push_back(test::uniform(rng, -0.05, 0.05));
    }
    const int d = trial % 2 ? 1 : -1;
    const Linearization lin = linearize_path_error(v, d, p);
    const std::vector<double> e = error_jacobian_entries(v, d, p);
    ASSERT_EQ(e.size(), nx * nx + nx);
    for (std::size_t r = 0; r < nx; ++r) {
      for (std::size_t c = 0; c < nx; ++c) {
        EXPECT_NEAR(e[r * nx + c], lin.A(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)), 1e-13);
      }
      EXPECT_NEAR(e[nx * nx + r], lin.B(static_cast<Eigen::Index>(r), 0), 1e-13);
    }
  }
  EXPECT_EQ(jacobian_entry_name(4, 6), "A[1][2]");
  EXPECT_EQ(jacobian_entry_name(4, 17), "B[1][0]");
}

TEST(ParameterSet, IntervalJacobianEnclosesPointJacobians) {
  std::mt19937 rng(13);
  const VehicleGeometry v = test::default_truck();
  ParameterSet set{-1, 0.09, {0.05, 0.05}, {0.01, 0.01}};
  validate_parameter_set(v, set, "test");
  const std::vector<double> lo = set.lower(), hi = set.upper();
  for (int box = 0; box < 50; ++box) {
    std::vector<Interval> pb;
    for (std::size_t i = 0; i < lo.size(); ++i) {
      double a = test::uniform(rng, lo[i], hi[i]), b = test::uniform(rng, lo[i], hi[i]);
      if (a > b) std::swap(a, b);
      pb.emplace_back(a, b);
    }
    const std::vector<Interval> jb = error_jacobian_entries(v, set.direction, nominal_at(v, pb));
    for (int k = 0; k < 200; ++k) {
      std::vector<double> p;
      for (const Interval& x : pb) p.push_back(test::uniform(rng, x.lo(), x.hi()));
      const std::vector<double> j = error_jacobian_entries(v, set.direction, nominal_at(v, p));
      for (std::size_t e = 0; e < j.size(); ++e) ASSERT_TRUE(jb[e].contains(j[e])) << jacobian_entry_name(4, e);
    }
  }
}

TEST(ParameterSet, ValidationNamesTheField) {
  const VehicleGeometry v = test::default_truck();
  try {
    validate_parameter_set(v, ParameterSet{-1, 0.2, {0.0, 0.0}, {0.0, 0.0}}, "cli");
    FAIL() << "accepted a curvature beyond the equilibrium limit";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "max_curvature");
  }
  EXPECT_THROW(validate_parameter_set(v, ParameterSet{0, 0.05, {0.0, 0.0}, {0.0, 0.0}}, "cli"), InputError);
  EXPECT_THROW(validate_parameter_set(v, ParameterSet{1, 0.05, {0.0}, {0.0, 0.0}}, "cli"), InputError);
  EXPECT_THROW(validate_parameter_set(v, ParameterSet{1, 0.05, {0.0, -1.0}, {0.0, 0.0}}, "cli"), InputError);
}

}  // namespace
}  // namespace trailercert
