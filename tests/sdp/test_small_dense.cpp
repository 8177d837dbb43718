// The small blocks' own kernels (src/small_dense.hpp) against Eigen's LLT, SelfAdjointEigenSolver
// and JacobiSVD, for every fixed size the solver instantiates them at.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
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

// f.template operator()<N>() for N = First..Last, in that order.
template <int First, int Last, class F>
void for_orders(F&& f) {
  if constexpr (First <= Last) {
    f.template operator()<First>();
    for_orders<First + 1, Last>(f);
  }
}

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
  for_orders<3, 8>([&]<int N>() { check_size<N>(rng); });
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
  for_orders<2, 8>([&]<int N>() { check_svd<N>(rng); });
  Fixed<3> zero = Fixed<3>::Zero(), v;  // a zero matrix: no rotation, V = I, Σ = 0
  Eigen::Matrix<double, 3, 1> sigma;
  one_sided_jacobi_svd<3>(zero, v, sigma);
  EXPECT_EQ(v, Fixed<3>::Identity());
  EXPECT_EQ(sigma.norm(), 0.0);
}

// Four SVDs at once (the NT scaling's batches) are four separate SVDs, bit for bit (a NaN as any
// NaN): the solver's results must not depend on how its blocks were grouped.  Each batch mixes
// inputs that take different numbers of sweeps (random, graded over 16 decades, rank-deficient,
// the identity, zero, a NaN or an infinite entry, and entries of 1e-160, whose αβ underflows, so
// that every pair rotates until the 40-sweep cap), and the idle lanes of a short batch hold the
// identity.
// Equal bit for bit, a NaN as any NaN.
bool same_bits(const double* a, const double* b, Eigen::Index size) {
  for (Eigen::Index k = 0; k < size; ++k) {
    if (std::isnan(a[k]) && std::isnan(b[k])) continue;
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
  }
  return true;
}

template <int N>
void check_svd_x4(std::mt19937& rng) {
  SCOPED_TRACE(::testing::Message() << "N = " << N);
  using Vector = Eigen::Matrix<double, N, 1>;
  auto input = [&](int kind) -> Fixed<N> {
    switch (kind % 9) {
      case 0: return random_fixed<N>(rng, 0.0);
      case 1: return random_fixed<N>(rng, 1.0);
      case 2: {
        Eigen::Matrix<double, N, 1> d;
        for (int i = 0; i < N; ++i) d[i] = std::pow(10.0, -16.0 * i / (N - 1));
        return random_fixed<N>(rng, 0.0) * d.asDiagonal();
      }
      case 3: {
        Fixed<N> m = random_fixed<N>(rng, 0.0);
        m.col(N / 2).setZero();
        m.col(0) = m.col(N - 1);  // two equal columns as well
        return m;
      }
      case 4: return Fixed<N>::Identity();
      case 5: return Fixed<N>::Zero();
      case 6: return 1e-160 * random_fixed<N>(rng, 0.0);
      case 7: {
        Fixed<N> m = random_fixed<N>(rng, 0.0);
        m(0, N - 1) = -std::numeric_limits<double>::infinity();
        return m;
      }
      default: {
        Fixed<N> m = random_fixed<N>(rng, 0.0);
        m(N - 1, 0) = std::numeric_limits<double>::quiet_NaN();
        return m;
      }
    }
  };
  for (int trial = 0; trial < 200; ++trial) {
    Fixed<N> b[4], v[4], b1[4], v1[4];
    Vector sigma[4], sigma1[4];
    const int used = 1 + trial % 4;
    for (int l = 0; l < 4; ++l) {
      b[l] = l < used ? input(static_cast<int>(rng() % 9)) : Fixed<N>::Identity();
      b1[l] = b[l];
      one_sided_jacobi_svd<N>(b1[l], v1[l], sigma1[l]);
    }
    Fixed<N>* const bp[4] = {&b[0], &b[1], &b[2], &b[3]};
    Fixed<N>* const vp[4] = {&v[0], &v[1], &v[2], &v[3]};
    Vector* const sp[4] = {&sigma[0], &sigma[1], &sigma[2], &sigma[3]};
    one_sided_jacobi_svd_x4<N>(bp, vp, sp);
    for (int l = 0; l < 4; ++l) {
      SCOPED_TRACE(::testing::Message() << "trial " << trial << ", lane " << l);
      ASSERT_TRUE(same_bits(b[l].data(), b1[l].data(), N * N));
      ASSERT_TRUE(same_bits(v[l].data(), v1[l].data(), N * N));
      ASSERT_TRUE(same_bits(sigma[l].data(), sigma1[l].data(), N));
    }
  }
}

TEST(SmallDense, FourSvdsAtOnceAreBitForBitFourSeparateOnes) {
  std::mt19937 rng(29);
  for_orders<2, 8>([&]<int N>() { check_svd_x4<N>(rng); });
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
