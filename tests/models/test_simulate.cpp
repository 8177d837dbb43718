#include <cmath>

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace trailercert {
namespace {

using Eigen::VectorXd;

// x'' = -x: exact solution (cos s, -sin s).
const OdeRhs kOscillator = [](double, const VectorXd& x) {
  VectorXd d(2);
  d << x(1), -x(0);
  return d;
};

double oscillator_error(const IntegrationSettings& st, double s1) {
  VectorXd x0(2);
  x0 << 1.0, 0.0;
  const Trajectory t = integrate(kOscillator, 0.0, s1, x0, st);
  EXPECT_EQ(t.status, IntegrationStatus::kCompleted);
  EXPECT_DOUBLE_EQ(t.s.back(), s1);
  return std::hypot(t.x.back()(0) - std::cos(s1), t.x.back()(1) + std::sin(s1));
}

TEST(Simulate, Rk4IsFourthOrder) {
  IntegrationSettings st;
  st.method = IntegrationMethod::kRk4;
  st.step = 0.02;
  const double e1 = oscillator_error(st, 10.0);
  st.step = 0.01;
  const double e2 = oscillator_error(st, 10.0);
  EXPECT_NEAR(e1 / e2, 16.0, 1.0);
  EXPECT_LT(e2, 1e-8);
}

TEST(Simulate, DormandPrinceMeetsTolerance) {
  IntegrationSettings st;
  st.relative_tolerance = 1e-10;
  st.absolute_tolerance = 1e-12;
  EXPECT_LT(oscillator_error(st, 20.0), 1e-8);
  st.relative_tolerance = 1e-5;
  st.absolute_tolerance = 1e-7;
  const double loose = oscillator_error(st, 20.0);
  EXPECT_LT(loose, 1e-3);
  EXPECT_GT(loose, 1e-10);  // a loose tolerance really is looser
  // Backwards in s: from s = 0 to -10 gives (cos 10, sin 10).
  VectorXd x0(2);
  x0 << 1.0, 0.0;
  const Trajectory back = integrate(kOscillator, 0.0, -10.0, x0, {});
  EXPECT_NEAR(back.x.back()(0), std::cos(10.0), 1e-7);
  EXPECT_NEAR(back.x.back()(1), std::sin(10.0), 1e-7);
}

TEST(Simulate, EventStopsWhereTheMarginVanishes) {
  const OdeRhs unit = [](double, const VectorXd&) { return VectorXd::Ones(1); };
  const EventMargin below_one = [](double, const VectorXd& x) { return 1.0 - x(0); };
  for (auto method : {IntegrationMethod::kRk4, IntegrationMethod::kDormandPrince54}) {
    IntegrationSettings st;
    st.method = method;
    st.step = 0.3;
    const Trajectory t = integrate(unit, 0.0, 5.0, VectorXd::Zero(1), st, below_one);
    EXPECT_EQ(t.status, IntegrationStatus::kEvent);
    EXPECT_NEAR(t.s.back(), 1.0, 1e-9);
    EXPECT_LT(t.x.back()(0), 1.0);
  }
  IntegrationSettings bad;
  bad.step = -1.0;
  EXPECT_FALSE(bad.IsValid().empty());
  EXPECT_THROW(integrate(unit, 0.0, 1.0, VectorXd::Zero(1), bad), std::invalid_argument);
}

// Open loop on the straight path (kappa = 0): the trailer straightens out driving forward and
// jackknifes, leaving the domain of definition (2.21), driving backward.
TEST(Simulate, OpenLoopForwardConvergesBackwardDiverges) {
  const VehicleGeometry v = test::default_truck();
  VectorXd x0(5);
  x0 << 0, 0, 0, 0.1, -0.05;
  const EventMargin domain = [&](double, const VectorXd& x) {
    return check_domain(v, {x(3), x(4)}, 0.0).margin;
  };
  for (int d : {1, -1}) {
    const OdeRhs rhs = [&v, d](double, const VectorXd& x) { return n_trailer_spatial<double>(v, x, d, 0.0); };
    const Trajectory t = integrate(rhs, 0.0, 150.0, x0, {}, domain);
    if (d == 1) {
      EXPECT_EQ(t.status, IntegrationStatus::kCompleted);
      EXPECT_LT(std::abs(t.x.back()(3)) + std::abs(t.x.back()(4)), 1e-4);
    } else {
      EXPECT_EQ(t.status, IntegrationStatus::kEvent);
      EXPECT_LT(t.s.back(), 150.0);
      EXPECT_NEAR(std::max(std::abs(t.x.back()(3)), std::abs(t.x.back()(4))), M_PI / 2, 1e-6);
    }
  }
}

}  // namespace
}  // namespace trailercert
