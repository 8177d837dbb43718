#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace trailercert {
namespace {

using Eigen::VectorXd;

VectorXd random_state(std::mt19937& rng, std::size_t n) {
  VectorXd x(n + 3);
  x(0) = test::uniform(rng, -50, 50);
  x(1) = test::uniform(rng, -50, 50);
  x(2) = test::uniform(rng, -3.1, 3.1);
  for (std::size_t k = 0; k < n; ++k) x(3 + k) = test::uniform(rng, -1.3, 1.3);
  return x;
}

// The recursion (2.14) for n = 2 with M2 = 0 must give (2.20) exactly.
TEST(Kinematics, RecursionReproducesTruckDollyTrailer) {
  std::mt19937 rng(20261212);
  double worst = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const VehicleGeometry v = trial == 0 ? test::default_truck() : test::random_vehicle(rng, 2, true);
    const VectorXd x = random_state(rng, 2);
    const double v1 = test::uniform(rng, -3, 3);
    const double kappa = test::uniform(rng, -v.max_curvature(), v.max_curvature());
    const VectorXd a = n_trailer_rates(v, x, v1, kappa);
    const VectorXd b = truck_dolly_trailer_rates(v, x, v1, kappa);
    for (int i = 0; i < 5; ++i) {
      worst = std::max(worst, std::abs(a(i) - b(i)) / (1.0 + std::abs(b(i))));
    }
  }
  EXPECT_LE(worst, 1e-12);
}

// With every M_i = 0 the general n-trailer is the standard n-trailer (Sordalen 1993):
// theta_i' = v1 sin(beta_i) prod_{j<i} cos(beta_j) / L_i, v_{n+1} = v1 prod cos(beta_j).
TEST(Kinematics, OnAxleHitchesGiveStandardNTrailer) {
  std::mt19937 rng(7);
  for (std::size_t n = 1; n <= 5; ++n) {
    for (int trial = 0; trial < 200; ++trial) {
      VehicleGeometry v = test::random_vehicle(rng, n, true);
      v.truck.hitch_offset = 0.0;
      const VectorXd x = random_state(rng, n);
      const double v1 = test::uniform(rng, -2, 2), kappa = test::uniform(rng, -0.3, 0.3);
      const VectorXd dx = n_trailer_rates(v, x, v1, kappa);
      std::vector<double> yaw(n + 1);
      yaw[0] = v1 * kappa;
      double speed = v1;
      for (std::size_t i = 2; i <= n + 1; ++i) {
        const double beta = x(3 + joint_slot(n, i));
        yaw[i - 1] = speed * std::sin(beta) / v.length(i);
        speed *= std::cos(beta);
      }
      EXPECT_NEAR(dx(0), speed * std::cos(x(2)), 1e-12);
      EXPECT_NEAR(dx(1), speed * std::sin(x(2)), 1e-12);
      EXPECT_NEAR(dx(2), yaw[n], 1e-12);
      for (std::size_t i = 2; i <= n + 1; ++i) {
        EXPECT_NEAR(dx(3 + joint_slot(n, i)), yaw[i - 2] - yaw[i - 1], 1e-12) << "n=" << n << " i=" << i;
      }
    }
  }
}

// The model is driftless and linear in v1 (2.17): time form at speed v = |v| * spatial form.
TEST(Kinematics, TimeAndSpatialFormsAgreeAfterScaling) {
  std::mt19937 rng(11);
  for (std::size_t n = 0; n <= 3; ++n) {
    for (int trial = 0; trial < 300; ++trial) {
      const VehicleGeometry v = test::random_vehicle(rng, n, false);
      const VectorXd x = random_state(rng, n);
      const double speed = test::uniform(rng, -4, 4), kappa = test::uniform(rng, -0.2, 0.2);
      const VectorXd time_form = n_trailer_rates(v, x, speed, kappa);
      const VectorXd spatial = n_trailer_spatial(v, x, speed >= 0 ? 1 : -1, kappa);
      EXPECT_LE((time_form - std::abs(speed) * spatial).lpNorm<Eigen::Infinity>(), 1e-12 * (1 + time_form.norm()));
    }
  }
}

// n = 0 is the kinematic bicycle (2.11) with kappa = tan(alpha) / L1 (2.12).
TEST(Kinematics, ZeroTrailersIsTheBicycle) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 500; ++trial) {
    const VehicleGeometry v = test::random_vehicle(rng, 0, false);
    const VectorXd x = random_state(rng, 0);
    const double v1 = test::uniform(rng, -3, 3), alpha = test::uniform(rng, -1.0, 1.0);
    const VectorXd a = n_trailer_rates(v, x, v1, std::tan(alpha) / v.truck.wheelbase);
    const VectorXd b = bicycle_rates(v.truck.wheelbase, x, v1, alpha);
    EXPECT_LE((a - b).lpNorm<Eigen::Infinity>(), 1e-12);
  }
}

TEST(Kinematics, DomainOfDefinitionMatchesInequality221) {
  const VehicleGeometry v = test::default_truck();
  const double kmax = v.max_curvature();
  // (2.21): 1 + M1 tan(beta2) kappa > 0.  At kappa = kappa_max it fails for beta2 below
  // -atan(1 / (M1 kappa_max)), about -69.7 deg for the default truck (thesis: |beta2| <= 70 deg).
  const double bound = std::atan(1.0 / (v.hitch_offset(1) * kmax));
  EXPECT_NEAR(bound * 180.0 / M_PI, 69.7, 0.05);
  EXPECT_TRUE(check_domain(v, {0.0, -bound + 1e-6}, kmax).inside);
  const DomainCheck out = check_domain(v, {0.0, -bound - 1e-6}, kmax);
  EXPECT_FALSE(out.inside);
  EXPECT_NE(out.violated.find("C1"), std::string::npos);
  const DomainCheck jack = check_domain(v, {1.6, 0.0}, 0.0);
  EXPECT_FALSE(jack.inside);
  EXPECT_NE(jack.violated.find("beta3"), std::string::npos);
  EXPECT_TRUE(check_domain(v, {1.5, -1.5}, 0.0).inside);
}

}  // namespace
}  // namespace trailercert
