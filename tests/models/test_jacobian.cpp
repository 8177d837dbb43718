#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "test_support.hpp"

namespace trailercert {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

NominalPathPoint<double> random_nominal(std::mt19937& rng, std::size_t n) {
  NominalPathPoint<double> p;
  p.kappa = test::uniform(rng, -0.15, 0.15);
  for (std::size_t k = 0; k < n; ++k) {
    p.joints.push_back(test::uniform(rng, -0.6, 0.6));
    p.joint_slopes.push_back(test::uniform(rng, -0.05, 0.05));
  }
  return p;
}

// Central differences of path_error_rates at x~ = 0, kappa~ = 0.
void finite_difference(const VehicleGeometry& v, int d, const NominalPathPoint<double>& p,
                       MatrixXd& a, MatrixXd& b) {
  const Eigen::Index nx = static_cast<Eigen::Index>(v.num_trailers()) + 2;
  const double h = 1e-6;
  a.resize(nx, nx);
  b.resize(nx, 1);
  for (Eigen::Index j = 0; j < nx; ++j) {
    VectorXd e = VectorXd::Zero(nx);
    e(j) = h;
    a.col(j) = (path_error_rates<double>(v, d, p, e, 0.0) - path_error_rates<double>(v, d, p, -e, 0.0)) / (2 * h);
  }
  const VectorXd zero = VectorXd::Zero(nx);
  b.col(0) = (path_error_rates<double>(v, d, p, zero, h) - path_error_rates<double>(v, d, p, zero, -h)) / (2 * h);
}

TEST(Jacobian, MatchesCentralDifferences) {
  std::mt19937 rng(4242);
  double worst = 0.0;
  for (std::size_t n = 0; n <= 3; ++n) {
    for (int trial = 0; trial < 100; ++trial) {
      const VehicleGeometry v = (n == 2 && trial == 0) ? test::default_truck() : test::random_vehicle(rng, n, false);
      const int d = trial % 2 ? 1 : -1;
      const NominalPathPoint<double> p = random_nominal(rng, n);
      const Linearization lin = linearize_path_error(v, d, p);
      MatrixXd a, b;
      finite_difference(v, d, p, a, b);
      for (Eigen::Index i = 0; i < a.size(); ++i) {
        worst = std::max(worst, std::abs(lin.A(i) - a(i)) / std::max(1.0, std::abs(a(i))));
      }
      for (Eigen::Index i = 0; i < b.size(); ++i) {
        worst = std::max(worst, std::abs(lin.B(i) - b(i)) / std::max(1.0, std::abs(b(i))));
      }
    }
  }
  EXPECT_LE(worst, 1e-7);
}

// ../shared/reference/models.md section 3: about a straight path, x~' = d (A0 x~ + B0 kappa~).
TEST(Jacobian, StraightPathIsDirectionTimesA0B0) {
  const VehicleGeometry v = test::default_truck();
  const double l2 = 3.9, l3 = 8.0, m1 = 1.7;
  MatrixXd a0(4, 4);
  a0 << 0, 1, 0, 0,
        0, 0, 1 / l3, 0,
        0, 0, -1 / l3, 1 / l2,
        0, 0, 0, -1 / l2;
  VectorXd b0(4);
  b0 << 0, 0, -m1 / l2, (l2 + m1) / l2;
  const NominalPathPoint<double> straight = as_nominal(*circular_equilibrium(v, 0.0));
  for (int d : {1, -1}) {
    const Linearization lin = linearize_path_error(v, d, straight);
    EXPECT_LE((lin.A - d * a0).lpNorm<Eigen::Infinity>(), 1e-15) << "d = " << d;
    EXPECT_LE((lin.B - d * b0).lpNorm<Eigen::Infinity>(), 1e-15) << "d = " << d;
    EXPECT_LE(lin.value.lpNorm<Eigen::Infinity>(), 1e-15);  // the origin is an equilibrium
  }
}

// Open loop about the straight path: the joint modes -1/L3, -1/L2 are stable forward and
// unstable backward (the reason reversing needs feedback).
TEST(Jacobian, OpenLoopForwardStableBackwardUnstable) {
  const VehicleGeometry v = test::default_truck();
  const NominalPathPoint<double> straight = as_nominal(*circular_equilibrium(v, 0.0));
  for (int d : {1, -1}) {
    const Eigen::VectorXcd ev = linearize_path_error(v, d, straight).A.eigenvalues();
    std::vector<double> re;
    for (Eigen::Index i = 0; i < ev.size(); ++i) re.push_back(ev(i).real());
    std::sort(re.begin(), re.end());
    if (d == 1) {
      EXPECT_NEAR(re[0], -1 / 3.9, 1e-12);
      EXPECT_NEAR(re[1], -1 / 8.0, 1e-12);
    } else {
      EXPECT_NEAR(re[3], 1 / 3.9, 1e-12);
      EXPECT_NEAR(re[2], 1 / 8.0, 1e-12);
    }
  }
}

// The bicycle's (4.41) linearizes to (4.44): A = [0 1; -kappa0^2 0], B = [0; 1] at v1 = 1.
TEST(Jacobian, BicycleErrorModelLinearizesTo444) {
  for (double kappa0 : {-0.3, -0.1, 0.0, 0.2, 0.3}) {
    auto f = [kappa0](const VectorX<AutoDiff>& x, const VectorX<AutoDiff>& u) {
      return bicycle_path_error_rates<AutoDiff>(x, AutoDiff(1.0), AutoDiff(kappa0) + u(0), AutoDiff(kappa0));
    };
    const Linearization lin = linearize(f, VectorXd::Zero(2), VectorXd::Zero(1));
    MatrixXd a(2, 2);
    a << 0, 1, -kappa0 * kappa0, 0;
    EXPECT_LE((lin.A - a).lpNorm<Eigen::Infinity>(), 1e-15);
    EXPECT_NEAR(lin.B(0), 0.0, 1e-15);
    EXPECT_NEAR(lin.B(1), 1.0, 1e-15);
  }
}

// The general model with no trailers is (4.41) in spatial form.
TEST(Jacobian, GeneralModelWithoutTrailersIsEquation441) {
  std::mt19937 rng(5);
  VehicleGeometry bike;
  bike.truck = {2.7, 0.0, 0.6, 1.0};
  for (int trial = 0; trial < 500; ++trial) {
    NominalPathPoint<double> p;
    p.kappa = test::uniform(rng, -0.2, 0.2);
    VectorXd e(2);
    e << test::uniform(rng, -1, 1), test::uniform(rng, -1, 1);
    const double kt = test::uniform(rng, -0.1, 0.1);
    for (int d : {1, -1}) {
      const VectorXd general = path_error_rates<double>(bike, d, p, e, kt);
      const VectorXd explicit_form = bicycle_path_error_rates<double>(e, d, p.kappa + kt, p.kappa);
      EXPECT_LE((general - explicit_form).lpNorm<Eigen::Infinity>(), 1e-12);
    }
  }
}

// (4.25) linearizes to (4.26) about any nominal (v10, kappa10).
TEST(Jacobian, TrackingErrorLinearizesTo426) {
  for (double v10 : {0.5, 1.0, 1.5}) {
    for (double k10 : {-0.1, 0.0, 0.07}) {
      VectorXd nominal(2);
      nominal << v10, k10;
      auto f = [&](const VectorX<AutoDiff>& x, const VectorX<AutoDiff>& u) {
        const VectorX<AutoDiff> nom = nominal.cast<AutoDiff>();
        return tracking_error_rates<AutoDiff>(x, u, nom);
      };
      const Linearization lin = linearize(f, VectorXd::Zero(3), nominal);
      MatrixXd a(3, 3), b(3, 2);
      a << 0, v10 * k10, 0, -v10 * k10, 0, v10, 0, 0, 0;
      b << 1, 0, 0, 0, k10, v10;
      EXPECT_LE((lin.A - a).lpNorm<Eigen::Infinity>(), 1e-15);
      EXPECT_LE((lin.B - b).lpNorm<Eigen::Infinity>(), 1e-15);
      EXPECT_LE(lin.value.lpNorm<Eigen::Infinity>(), 1e-15);
    }
  }
}

}  // namespace
}  // namespace trailercert
