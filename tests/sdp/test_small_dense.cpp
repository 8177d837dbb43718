// The small blocks' own kernels (src/small_dense.hpp) against Eigen's LLT, SelfAdjointEigenSolver
// and JacobiSVD, for every fixed size the solver instantiates them at.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "small_dense.hpp"

namespace trailercert::sdp::detail {
namespace {

template <int N>
using Fixed = Eigen::Matrix<double, N, N>;
// The references are computed in dynamic size: instantiated for seven fixed sizes, Eigen's
// decompositions and products made this the slowest file of the sanitizer build (72 s).
using Dynamic = Eigen::MatrixXd;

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
    const Dynamic bd = b;
    const Fixed<N> sym = b + b.transpose();
    const Dynamic sym_d = sym;
    Eigen::SelfAdjointEigenSolver<Dynamic> es(sym_d, Eigen::EigenvaluesOnly);
    ASSERT_LE(std::fabs(jacobi_min_eigenvalue<N>(sym) - es.eigenvalues()[0]), 1e-13 * sym_d.norm());
    Fixed<N> factor;
    ASSERT_EQ(small_cholesky<N>(sym, factor), Eigen::LLT<Dynamic>(sym_d).info() == Eigen::Success);
    // Positive definite, condition up to ~1e8: the factor reproduces A, its upper triangle is zero,
    // and λmin is found to relative accuracy of ‖A‖.
    const Dynamic spd_d = bd * bd.transpose() + 1e-8 * bd.squaredNorm() * Dynamic::Identity(N, N);
    const Fixed<N> spd = spd_d;
    ASSERT_TRUE(small_cholesky<N>(spd, factor));
    const Dynamic factor_d = factor;
    ASSERT_LE((factor_d * factor_d.transpose() - spd_d).norm(), 1e-14 * spd_d.norm());
    ASSERT_EQ(Dynamic(factor_d.triangularView<Eigen::StrictlyUpper>()).norm(), 0.0);
    Eigen::SelfAdjointEigenSolver<Dynamic> es_spd(spd_d, Eigen::EigenvaluesOnly);
    ASSERT_LE(std::fabs(jacobi_min_eigenvalue<N>(spd) - es_spd.eigenvalues()[0]), 1e-13 * spd_d.norm());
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

// The SVD's contract: B V = U Σ with V orthogonal and the columns of U Σ orthogonal, the singular
// values Eigen's; and, for B = C D with C well conditioned and D a diagonal spread over many
// decades (the NT scaling near the boundary), the small ones to relative accuracy: the product
// of the singular values is |det C| · Π dᵢ to a few ulps although σmin/σmax is far below ε.
template <int N>
void check_svd(std::mt19937& rng) {
  SCOPED_TRACE(::testing::Message() << "N = " << N);
  using Vector = Eigen::Matrix<double, N, 1>;
  for (int trial = 0; trial < 300; ++trial) {
    const Fixed<N> b = random_fixed<N>(rng, trial % 2 == 0 ? 0.0 : 1.0);
    Fixed<N> us = b, v;
    Vector sigma;
    one_sided_jacobi_svd<N>(us, v, sigma);
    const Dynamic bd = b, ud = us, vd = v;
    ASSERT_LE((vd.transpose() * vd - Dynamic::Identity(N, N)).norm(), 1e-14 * N);
    ASSERT_LE((bd * vd - ud).norm(), 1e-14 * N * bd.norm());
    const Dynamic gram = ud.transpose() * ud;
    ASSERT_LE(Dynamic(gram - Dynamic(gram.diagonal().asDiagonal())).norm(), 1e-14 * N * bd.squaredNorm());
    Eigen::VectorXd sorted = sigma;
    std::sort(sorted.data(), sorted.data() + N, std::greater<double>());
    const Eigen::JacobiSVD<Dynamic> reference(bd);
    ASSERT_LE((sorted - reference.singularValues()).norm(), 1e-14 * N * bd.norm());

    const Dynamic c = Dynamic(random_fixed<N>(rng, 0.0)) + 2.0 * std::sqrt(double(N)) * Dynamic::Identity(N, N);
    Eigen::VectorXd d(N);
    for (int i = 0; i < N; ++i) d[i] = std::pow(10.0, -16.0 * i / std::max(1, N - 1));  // 1 .. 1e-16
    Fixed<N> graded = c * d.asDiagonal(), ignored;
    one_sided_jacobi_svd<N>(graded, ignored, sigma);
    double log_product = 0, log_expected = std::log(std::fabs(Eigen::PartialPivLU<Dynamic>(c).determinant()));
    for (int i = 0; i < N; ++i) log_product += std::log(sigma[i]), log_expected += std::log(d[i]);
    ASSERT_NEAR(log_product, log_expected, 1e-12 * N);
  }
}

TEST(SmallDense, SvdMatchesEigenAndKeepsSmallSingularValues) {
  std::mt19937 rng(12);
  check_svd<2>(rng);
  check_svd<3>(rng);
  check_svd<4>(rng);
  check_svd<5>(rng);
  check_svd<6>(rng);
  check_svd<7>(rng);
  check_svd<8>(rng);
  Fixed<3> zero = Fixed<3>::Zero(), v;  // a zero matrix: no rotation, V = I, Σ = 0
  Eigen::Matrix<double, 3, 1> sigma;
  one_sided_jacobi_svd<3>(zero, v, sigma);
  EXPECT_EQ(v, Fixed<3>::Identity());
  EXPECT_EQ(sigma.norm(), 0.0);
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
