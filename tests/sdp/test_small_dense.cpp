// The small blocks' own kernels (src/small_dense.hpp) against Eigen's LLT and
// SelfAdjointEigenSolver, for every fixed size the solver instantiates them at (3..8).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "small_dense.hpp"

namespace trailercert::sdp::detail {
namespace {

template <int N>
using Fixed = Eigen::Matrix<double, N, N>;

template <int N>
Fixed<N> random_fixed(std::mt19937& rng, double spread) {
  std::normal_distribution<double> normal;
  Fixed<N> m;
  for (int i = 0; i < N * N; ++i) m.data()[i] = normal(rng) * std::pow(10.0, spread * normal(rng));
  return m;
}

template <int N>
void check_size(std::mt19937& rng) {
  SCOPED_TRACE(::testing::Message() << "N = " << N);
  for (int trial = 0; trial < 500; ++trial) {
    const Fixed<N> b = random_fixed<N>(rng, trial % 2 == 0 ? 0.0 : 2.0);
    // Indefinite symmetric: λmin to a few ulps of ‖A‖; Cholesky must fail as Eigen's does.
    const Fixed<N> sym = b + b.transpose();
    Eigen::SelfAdjointEigenSolver<Fixed<N>> es(sym, Eigen::EigenvaluesOnly);
    ASSERT_LE(std::fabs(jacobi_min_eigenvalue<N>(sym) - es.eigenvalues()[0]), 1e-13 * sym.norm());
    Fixed<N> factor;
    ASSERT_EQ(small_cholesky<N>(sym, factor), Eigen::LLT<Fixed<N>>(sym).info() == Eigen::Success);
    // Positive definite, condition up to ~1e8: the factor reproduces A, its upper triangle is zero,
    // and λmin is found to relative accuracy of ‖A‖.
    const Fixed<N> spd = b * b.transpose() + 1e-8 * b.squaredNorm() * Fixed<N>::Identity();
    ASSERT_TRUE(small_cholesky<N>(spd, factor));
    ASSERT_LE((factor * factor.transpose() - spd).norm(), 1e-14 * spd.norm());
    ASSERT_EQ(Fixed<N>(factor.template triangularView<Eigen::StrictlyUpper>()).norm(), 0.0);
    Eigen::SelfAdjointEigenSolver<Fixed<N>> es_spd(spd, Eigen::EigenvaluesOnly);
    ASSERT_LE(std::fabs(jacobi_min_eigenvalue<N>(spd) - es_spd.eigenvalues()[0]), 1e-13 * spd.norm());
  }
}

TEST(SmallDense, MatchEigenForEverySizeTheSolverUses) {
  std::mt19937 rng(11);
  check_size<3>(rng);
  check_size<4>(rng);
  check_size<5>(rng);
  check_size<6>(rng);
  check_size<7>(rng);
  check_size<8>(rng);
}

TEST(SmallDense, CholeskyReadsTheLowerTriangleOnly) {
  Fixed<4> a = 4.0 * Fixed<4>::Identity();
  a(1, 0) = 1.0;
  a(0, 1) = std::numeric_limits<double>::quiet_NaN();  // upper triangle: never read
  a(3, 0) = -1.0;
  Fixed<4> factor;
  ASSERT_TRUE(small_cholesky<4>(a, factor));
  const Fixed<4> lower = a.selfadjointView<Eigen::Lower>();
  EXPECT_LE((factor * factor.transpose() - lower).norm(), 1e-14);
}

TEST(SmallDense, NanAndSingularInputsFail) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Fixed<3> a = Fixed<3>::Identity();
  a(2, 2) = nan;
  Fixed<3> factor;
  EXPECT_FALSE(small_cholesky<3>(a, factor));  // a NaN pivot fails (Eigen::LLT would pass it)
  EXPECT_TRUE(std::isnan(jacobi_min_eigenvalue<3>(a)));
  a(2, 2) = 0.0;
  EXPECT_FALSE(small_cholesky<3>(a, factor));  // positive semidefinite is not enough
  EXPECT_EQ(jacobi_min_eigenvalue<3>(a), 0.0);
  Fixed<3> off = Fixed<3>::Zero();
  off(1, 0) = off(0, 1) = nan;  // a NaN off the diagonal: the sweeps are bounded, the result NaN
  EXPECT_TRUE(std::isnan(jacobi_min_eigenvalue<3>(off)));
  EXPECT_EQ(jacobi_min_eigenvalue<5>(Fixed<5>::Zero()), 0.0);
}

}  // namespace
}  // namespace trailercert::sdp::detail
