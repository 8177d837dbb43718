#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace trailercert {
namespace {

Eigen::VectorXd equilibrium_state(const CircularEquilibrium& eq) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3 + eq.joints.size());
  for (std::size_t k = 0; k < eq.joints.size(); ++k) x(3 + k) = eq.joints[k];
  return x;
}

// All joint rates vanish at the closed form, and the last axle drives its circle.
void expect_stationary(const VehicleGeometry& v, double kappa) {
  const auto eq = circular_equilibrium(v, kappa);
  ASSERT_TRUE(eq.has_value()) << "kappa " << kappa;
  const Eigen::VectorXd dx = n_trailer_spatial(v, equilibrium_state(*eq), 1, kappa);
  for (std::size_t k = 0; k < eq->joints.size(); ++k) {
    EXPECT_LT(std::abs(dx(3 + k)), 1e-12) << "joint slot " << k << " kappa " << kappa;
  }
  // theta' = v * curvature of the last axle's circle.
  const double speed = std::hypot(dx(0), dx(1));
  EXPECT_NEAR(dx(2), speed * eq->last_axle_curvature, 1e-12);
}

TEST(Equilibrium, DefaultTruckLimitMatchesReference) {
  const VehicleGeometry v = test::default_truck();
  // ../shared/reference/models.md section 2: |kappa| < 1 / sqrt(L2^2 + L3^2 - M1^2), ~0.114 1/m.
  const double expected = 1.0 / std::sqrt(3.9 * 3.9 + 8.0 * 8.0 - 1.7 * 1.7);
  EXPECT_NEAR(equilibrium_existence_limit(v), expected, 1e-15);
  EXPECT_NEAR(expected, 0.1145, 5e-4);
  EXPECT_NEAR(equilibrium_curvature_limit(v), expected, 1e-12);
  // Well inside the truck's own steering limit, tan(45 deg) / 4.6 ~ 0.217 1/m.
  EXPECT_NEAR(v.max_curvature(), 0.2174, 1e-4);
}

TEST(Equilibrium, RatesVanishAtClosedForm) {
  const VehicleGeometry v = test::default_truck();
  const double limit = equilibrium_existence_limit(v);
  for (double f : {-0.999, -0.9, -0.5, -0.1, -1e-4, 0.0, 1e-4, 0.1, 0.5, 0.9, 0.999}) {
    expect_stationary(v, f * limit);
  }
  // Left turn: the dolly and trailer lag behind, so both joint angles are positive.
  const auto eq = circular_equilibrium(v, 0.05);
  EXPECT_GT(eq->joints[0], 0.0);
  EXPECT_GT(eq->joints[1], 0.0);
}

TEST(Equilibrium, RatesVanishForRandomGeneralNTrailers) {
  std::mt19937 rng(99);
  for (std::size_t n = 1; n <= 4; ++n) {
    for (int trial = 0; trial < 100; ++trial) {
      const VehicleGeometry v = test::random_vehicle(rng, n, false);
      const double limit = std::min(equilibrium_existence_limit(v), 2.0);
      expect_stationary(v, test::uniform(rng, -0.98, 0.98) * limit);
    }
  }
}

TEST(Equilibrium, NoneBeyondTheLimit) {
  const VehicleGeometry v = test::default_truck();
  const double limit = equilibrium_existence_limit(v);
  EXPECT_FALSE(circular_equilibrium(v, limit).has_value());
  EXPECT_FALSE(circular_equilibrium(v, -1.0001 * limit).has_value());
  EXPECT_FALSE(circular_equilibrium(v, 0.2).has_value());
  EXPECT_TRUE(circular_equilibrium(v, 0.9999 * limit).has_value());
}

TEST(Equilibrium, BicycleHasNoTrailerLimit) {
  VehicleGeometry bike;
  bike.truck = {2.7, 0.0, 0.6, 1.0};
  EXPECT_TRUE(std::isinf(equilibrium_existence_limit(bike)));
  EXPECT_TRUE(std::isinf(equilibrium_curvature_limit(bike)));
}

// A long off-axle hitch: beta2 reaches pi/2 before the equilibrium stops existing, so the usable
// limit (inside the domain of definition) is below the existence limit.
TEST(Equilibrium, DomainOfDefinitionCanLimitBeforeExistence) {
  VehicleGeometry v;
  v.truck = {4.0, 3.0, 0.7, 0.5};
  v.trailers = {{"dolly", 6.0, 0.0}, {"trailer", 1.0, 0.0}};
  const double existence = equilibrium_existence_limit(v);
  EXPECT_NEAR(existence, 1.0 / std::sqrt(28.0), 1e-15);
  const double usable = equilibrium_curvature_limit(v);
  EXPECT_LT(usable, 0.99 * existence);
  const auto below = circular_equilibrium(v, usable * (1 - 1e-9));
  const auto above = circular_equilibrium(v, usable * (1 + 1e-6));
  ASSERT_TRUE(below && above);
  EXPECT_TRUE(check_domain(v, below->joints, below->kappa).inside);
  EXPECT_FALSE(check_domain(v, above->joints, above->kappa).inside);
  EXPECT_NEAR(std::abs(below->joints[1]), M_PI / 2, 1e-6);  // beta2 at the boundary
}

}  // namespace
}  // namespace trailercert
