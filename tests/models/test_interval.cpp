#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <functional>
#include <random>

#include <gtest/gtest.h>

#include "test_support.hpp"
#include "trailercert/models/dual.hpp"
#include "trailercert/models/interval.hpp"

namespace trailercert {
namespace {

Interval random_interval(std::mt19937& rng, double center_range, double max_width) {
  const double c = test::uniform(rng, -center_range, center_range);
  const double w = test::uniform(rng, 0.0, max_width);
  return Interval(c - w / 2, c + w / 2);
}

double sample(std::mt19937& rng, const Interval& x) {
  return x.lo() == x.hi() ? x.lo() : test::uniform(rng, x.lo(), x.hi());
}

TEST(Interval, UlpStepsMatchNextafterEverywhere) {
  const double inf = std::numeric_limits<double>::infinity(), tiny = std::numeric_limits<double>::denorm_min();
  for (double x : {0.0, -0.0, tiny, -tiny, DBL_MIN, -DBL_MIN, 1.0, -1.0, DBL_MAX, -DBL_MAX, inf, -inf, 0.1, -3e-310}) {
    EXPECT_EQ(interval_detail::up(x), std::nextafter(x, inf)) << x;
    EXPECT_EQ(interval_detail::down(x), std::nextafter(x, -inf)) << x;
  }
  std::mt19937_64 rng(3);
  for (int i = 0; i < 100000; ++i) {
    const double x = std::bit_cast<double>(rng());
    if (std::isnan(x)) continue;
    ASSERT_EQ(interval_detail::up(x), std::nextafter(x, inf)) << x;
  }
}

TEST(Interval, ExactFastPathsAreExactAndUnderflowIsWidened) {
  const Interval x(-0.3, 2.5);
  EXPECT_EQ((Interval(0.0) + x).lo(), x.lo());
  EXPECT_EQ((x - Interval(0.0)).hi(), x.hi());
  EXPECT_EQ((Interval(0.0) - x).lo(), -x.hi());
  EXPECT_EQ((Interval(1.0) * x).hi(), x.hi());
  EXPECT_EQ((x * Interval(-1.0)).lo(), -x.hi());
  EXPECT_EQ((Interval(0.0) * Interval::entire()).hi(), 0.0);
  const Interval exact = Interval(1.5) * Interval(0.25);  // exact in binary
  EXPECT_EQ(exact.lo(), 0.375);
  EXPECT_EQ(exact.hi(), 0.375);
  const Interval rounded = Interval(0.1) * Interval(0.3);
  EXPECT_LT(rounded.lo(), rounded.hi());
  // Products that underflow are never taken as exact (the FMA residual is not exact there).
  for (const auto& [a, b] : {std::pair{0x1p-540, 0x1p-540}, std::pair{0x1p-1074, 1.25}, std::pair{0x1.8p-600, 0x1p-500},
                             std::pair{0x1.8p-530, 0x1.4p-500}}) {
    const Interval p = Interval(a) * Interval(b);
    EXPECT_LT(p.lo(), p.hi()) << a << " * " << b;
    // The exact product (exact in x87 long double for these short mantissas, and in range).
    const long double product = static_cast<long double>(a) * static_cast<long double>(b);
    EXPECT_LE(static_cast<long double>(p.lo()), product);
    EXPECT_GE(static_cast<long double>(p.hi()), product);
  }
}

TEST(Dual, SumsAndDifferencesAreExactOverIntervals) {
  using D = Dual<Interval>;
  const D a = D::variable(Interval(1.0, 2.0), 0, 2), b = D::variable(Interval(-1.0, 0.5), 1, 2);
  const D s = a + b, d = a - b, n = -a;
  EXPECT_EQ(s.derivative(0).lo(), 1.0);
  EXPECT_EQ(s.derivative(0).hi(), 1.0);  // not widened
  EXPECT_EQ(d.derivative(1).lo(), -1.0);
  EXPECT_EQ(d.derivative(1).hi(), -1.0);
  EXPECT_EQ(n.derivative(0).lo(), -1.0);
  const D c = a + D(3.0);  // a constant contributes no gradient
  EXPECT_EQ(c.derivative(0).lo(), 1.0);
  EXPECT_EQ(c.derivative(1).lo(), 0.0);
  EXPECT_EQ((D(3.0) - b).derivative(1).hi(), -1.0);
}

TEST(Interval, ArithmeticEnclosesPointResults) {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 10000; ++trial) {
    const Interval a = random_interval(rng, 10, 3), b = random_interval(rng, 10, 3);
    const double x = sample(rng, a), y = sample(rng, b);
    EXPECT_TRUE((a + b).contains(x + y));
    EXPECT_TRUE((a - b).contains(x - y));
    EXPECT_TRUE((a * b).contains(x * y));
    if (!b.contains(0.0)) {
      EXPECT_TRUE((a / b).contains(x / y));
    }
    EXPECT_TRUE(square(a).contains(x * x));
    EXPECT_TRUE(abs(a).contains(std::abs(x)));
  }
  EXPECT_FALSE(Interval(-1, 1).contains(Interval(-2, 0)));
  EXPECT_TRUE((Interval(1.0) / Interval(-1, 1)).contains(1e300));  // division through zero
  EXPECT_THROW(Interval(1.0, 0.0), std::invalid_argument);
}

// Outward rounding: 0.1 + 0.2 is not 0.3 in binary; the enclosure must still contain 3/10.
TEST(Interval, RoundsOutward) {
  const Interval s = Interval(0.1) + Interval(0.2);
  EXPECT_LT(s.lo(), s.hi());
  EXPECT_TRUE(s.contains(0.30000000000000004));
  EXPECT_TRUE(Interval::pi().contains(M_PI));
  EXPECT_GT(Interval::pi().hi(), M_PI);  // pi itself is above the double M_PI
}

TEST(Interval, ElementaryFunctionsEncloseAndStayTight) {
  std::mt19937 rng(2);
  using Fn = std::function<double(double)>;
  struct Case {
    const char* name;
    std::function<Interval(const Interval&)> fi;
    Fn fd;
    double range;
  };
  const std::vector<Case> cases = {
      {"sin", [](const Interval& x) { return sin(x); }, [](double x) { return std::sin(x); }, 20},
      {"cos", [](const Interval& x) { return cos(x); }, [](double x) { return std::cos(x); }, 20},
      {"tan", [](const Interval& x) { return tan(x); }, [](double x) { return std::tan(x); }, 1.5},
      {"atan", [](const Interval& x) { return atan(x); }, [](double x) { return std::atan(x); }, 50},
  };
  for (const auto& c : cases) {
    for (int trial = 0; trial < 10000; ++trial) {
      const Interval x = random_interval(rng, c.range, trial % 2 ? 4.0 : 1e-3);
      const Interval y = c.fi(x);
      for (int k = 0; k < 5; ++k) {
        const double p = sample(rng, x);
        ASSERT_TRUE(y.contains(c.fd(p))) << c.name << " of " << x << " = " << y << " misses " << p;
      }
    }
  }
  // Tight: narrow inputs give narrow outputs; extrema are found.
  const Interval s = sin(Interval(1.0, 1.0 + 1e-9));
  EXPECT_LT(s.width(), 2e-9);
  EXPECT_EQ(sin(Interval(1.5, 1.6)).hi(), 1.0);
  EXPECT_EQ(cos(Interval(3.1, 3.2)).lo(), -1.0);
  EXPECT_LT(cos(Interval(0.1, 0.2)).hi(), 1.0);
  EXPECT_FALSE(tan(Interval(1.5, 1.6)).is_finite());  // contains the pole pi/2
  EXPECT_TRUE(sqrt(Interval(2.0)).contains(std::sqrt(2.0)));
  EXPECT_THROW(sqrt(Interval(-2.0, -1.0)), std::domain_error);
}

// The templated models evaluated on a box enclose every point evaluation inside it.
TEST(Interval, ModelEvaluationEnclosesPointEvaluations) {
  std::mt19937 rng(3);
  const VehicleGeometry v = test::default_truck();
  int checked = 0;
  for (int box = 0; box < 100; ++box) {
    VectorX<Interval> xb(5);
    xb << random_interval(rng, 20, 1), random_interval(rng, 20, 1), random_interval(rng, 3, 0.3),
        random_interval(rng, 0.8, 0.2), random_interval(rng, 0.8, 0.2);
    const Interval kb = random_interval(rng, 0.1, 0.05);
    const int d = box % 2 ? 1 : -1;
    const VectorX<Interval> fb = n_trailer_spatial<Interval>(v, xb, d, kb);

    NominalPathPoint<Interval> nb;
    nb.kappa = random_interval(rng, 0.1, 0.02);
    nb.joints = {random_interval(rng, 0.5, 0.05), random_interval(rng, 0.5, 0.05)};
    nb.joint_slopes = {random_interval(rng, 0.02, 0.01), random_interval(rng, 0.02, 0.01)};
    VectorX<Interval> eb(4);
    eb << random_interval(rng, 0.5, 0.1), random_interval(rng, 0.2, 0.05),
        random_interval(rng, 0.1, 0.05), random_interval(rng, 0.1, 0.05);
    const Interval keb = random_interval(rng, 0.05, 0.02);
    const VectorX<Interval> gb = path_error_rates<Interval>(v, d, nb, eb, keb);

    for (int k = 0; k < 100; ++k, ++checked) {
      Eigen::VectorXd x(5);
      for (int i = 0; i < 5; ++i) x(i) = sample(rng, xb(i));
      const Eigen::VectorXd f = n_trailer_spatial<double>(v, x, d, sample(rng, kb));
      for (int i = 0; i < 5; ++i) ASSERT_TRUE(fb(i).contains(f(i))) << "state rate " << i;

      NominalPathPoint<double> np;
      np.kappa = sample(rng, nb.kappa);
      np.joints = {sample(rng, nb.joints[0]), sample(rng, nb.joints[1])};
      np.joint_slopes = {sample(rng, nb.joint_slopes[0]), sample(rng, nb.joint_slopes[1])};
      Eigen::VectorXd e(4);
      for (int i = 0; i < 4; ++i) e(i) = sample(rng, eb(i));
      const Eigen::VectorXd g = path_error_rates<double>(v, d, np, e, sample(rng, keb));
      for (int i = 0; i < 4; ++i) ASSERT_TRUE(gb(i).contains(g(i))) << "error rate " << i;
    }
  }
  EXPECT_EQ(checked, 10000);
}

}  // namespace
}  // namespace trailercert
