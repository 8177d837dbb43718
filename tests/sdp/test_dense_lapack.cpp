// The large blocks' BLAS and LAPACK kernels (src/dense_lapack.hpp) against Eigen, on shapes and
// strides the solver passes them (Maps of whole matrices, non-square products, every transpose).
#include <gtest/gtest.h>

#include <random>

#include "dense_lapack.hpp"

namespace trailercert::sdp::detail {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd random_matrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> normal;
  MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

TEST(DenseLapack, MultiplyMatchesEigenForEveryTranspose) {
  std::mt19937 rng(3);
  const MatrixXd a = random_matrix(rng, 70, 65), b = random_matrix(rng, 70, 66), c = random_matrix(rng, 66, 65);
  MatrixXd out(65, 66);
  multiply(a, true, b, false, out);  // 65×70 · 70×66
  EXPECT_LE((out - a.transpose() * b).lpNorm<Eigen::Infinity>(), 1e-12 * 70);
  MatrixXd out2(70, 66);
  multiply(a, false, c, true, out2);  // 70×65 · 65×66
  EXPECT_LE((out2 - a * c.transpose()).lpNorm<Eigen::Infinity>(), 1e-12 * 70);
  MatrixXd out3(70, 65);
  multiply(b, false, c, false, out3);  // 70×66 · 66×65
  EXPECT_LE((out3 - b * c).lpNorm<Eigen::Infinity>(), 1e-12 * 70);
  MatrixXd out4(66, 70);
  multiply(c, false, a, true, out4);  // 66×65 · 65×70
  EXPECT_LE((out4 - c * a.transpose()).lpNorm<Eigen::Infinity>(), 1e-12 * 70);
  MatrixXd out5(65, 65);
  multiply(c, true, c.transpose(), true, out5);  // both transposed
  EXPECT_LE((out5 - c.transpose() * c).lpNorm<Eigen::Infinity>(), 1e-12 * 70);
  MatrixXd wrong(3, 3);
  EXPECT_THROW(multiply(a, false, b, false, wrong), std::invalid_argument);
}

TEST(DenseLapack, GramMatchesEigenAndIsExactlySymmetric) {
  std::mt19937 rng(5);
  const MatrixXd a = random_matrix(rng, 70, 66);
  MatrixXd ata(66, 66), aat(70, 70);
  gram(a, true, ata);  // AᵀA
  gram(a, false, aat);  // A Aᵀ
  EXPECT_LE((ata - a.transpose() * a).lpNorm<Eigen::Infinity>(), 1e-12 * 70);
  EXPECT_LE((aat - a * a.transpose()).lpNorm<Eigen::Infinity>(), 1e-12 * 70);
  EXPECT_EQ(ata, ata.transpose());
  EXPECT_EQ(aat, aat.transpose());
  MatrixXd wrong(3, 3);
  EXPECT_THROW(gram(a, true, wrong), std::invalid_argument);
}

TEST(DenseLapack, CongruencesMatchEigenThroughMaps) {
  std::mt19937 rng(5);
  MatrixXd r = random_matrix(rng, 80, 80), x = random_matrix(rng, 80, 80), out(80, 80);
  x = 0.5 * (x + x.transpose()).eval();
  const Eigen::Map<const MatrixXd> rm(r.data(), 80, 80);
  Eigen::Map<MatrixXd> om(out.data(), 80, 80);
  congruence_transposed(rm, x, om);
  EXPECT_LE((out - r.transpose() * x * r).lpNorm<Eigen::Infinity>(), 1e-11 * 80 * 80);
  EXPECT_EQ(out, out.transpose());
  congruence(rm, x, om);
  EXPECT_LE((out - r * x * r.transpose()).lpNorm<Eigen::Infinity>(), 1e-11 * 80 * 80);
  EXPECT_EQ(out, out.transpose());
}

// The congruences read X's lower triangle only (dtrmm and dsyr2k): garbage above the diagonal
// changes nothing, a non-square R of the wrong size is rejected.
TEST(DenseLapack, CongruencesReadTheLowerTriangleAndCheckSizes) {
  std::mt19937 rng(9);
  const MatrixXd r = random_matrix(rng, 72, 72);
  MatrixXd x = random_matrix(rng, 72, 72);
  x = (x + x.transpose()).eval();
  MatrixXd spoiled = x;
  spoiled.triangularView<Eigen::StrictlyUpper>().setConstant(1e300);
  MatrixXd clean(72, 72), dirty(72, 72);
  congruence_transposed(r, x, clean);
  congruence_transposed(r, spoiled, dirty);
  EXPECT_EQ(clean, dirty);
  congruence(r, x, clean);
  congruence(r, spoiled, dirty);
  EXPECT_EQ(clean, dirty);
  // A non-square R and strided views (leading dimensions larger than the row counts).
  MatrixXd big_r = random_matrix(rng, 80, 80), big_out = MatrixXd::Zero(90, 90);
  const auto tall = big_r.block(2, 3, 72, 66);  // 72×66
  auto out66 = big_out.block(1, 1, 66, 66);
  congruence_transposed(tall, x, out66);
  const MatrixXd expect66 = tall.transpose() * x * tall;
  EXPECT_LE((out66 - expect66).lpNorm<Eigen::Infinity>(), 1e-13 * 72 * expect66.lpNorm<Eigen::Infinity>());
  EXPECT_EQ(MatrixXd(out66), MatrixXd(out66.transpose()));
  const auto wide = big_r.block(4, 1, 66, 72);  // 66×72
  congruence(wide, x, out66);
  const MatrixXd expect_wide = wide * x * wide.transpose();
  EXPECT_LE((out66 - expect_wide).lpNorm<Eigen::Infinity>(), 1e-13 * 72 * expect_wide.lpNorm<Eigen::Infinity>());
  EXPECT_EQ(big_out(0, 0), 0.0);  // outside the view: untouched
  EXPECT_EQ(big_out(67, 67), 0.0);
  MatrixXd wrong(3, 3);
  EXPECT_THROW(congruence(r, x, wrong), std::invalid_argument);
  EXPECT_THROW(congruence_transposed(r, x, wrong), std::invalid_argument);
  EXPECT_THROW(congruence(random_matrix(rng, 72, 70), x, clean), std::invalid_argument);
}

TEST(DenseLapack, SymmetricEigenDecomposes) {
  std::mt19937 rng(7);
  for (Eigen::Index n : {0, 1, 64, 100}) {
    MatrixXd g = random_matrix(rng, n, n);
    const MatrixXd a = g * g.transpose();
    VectorXd values;
    MatrixXd vectors;
    ASSERT_TRUE(symmetric_eigen(a, values, vectors)) << n;
    ASSERT_EQ(values.size(), n);
    if (n == 0) continue;
    for (Eigen::Index i = 1; i < n; ++i) EXPECT_LE(values[i - 1], values[i]);  // ascending
    const double scale = a.lpNorm<Eigen::Infinity>(), order = static_cast<double>(n);
    EXPECT_LE((a * vectors - vectors * values.asDiagonal()).lpNorm<Eigen::Infinity>(), 1e-12 * order * scale);
    EXPECT_LE((vectors.transpose() * vectors - MatrixXd::Identity(n, n)).lpNorm<Eigen::Infinity>(), 1e-12 * order);
    const VectorXd eigen_values = Eigen::SelfAdjointEigenSolver<MatrixXd>(a, Eigen::EigenvaluesOnly).eigenvalues();
    EXPECT_LE((values - eigen_values).lpNorm<Eigen::Infinity>(), 1e-12 * order * scale);
    // The eigenvalues alone (the DIMACS errors' λmin), from the lower triangle only.
    MatrixXd lower_only = a;
    lower_only.triangularView<Eigen::StrictlyUpper>().setConstant(3.0);
    VectorXd alone;
    ASSERT_TRUE(symmetric_eigenvalues(lower_only, alone)) << n;
    ASSERT_EQ(alone.size(), n);
    EXPECT_LE((alone - eigen_values).lpNorm<Eigen::Infinity>(), 1e-12 * order * scale) << n;
  }
  VectorXd none;
  EXPECT_TRUE(symmetric_eigenvalues(MatrixXd(0, 0), none));
  EXPECT_EQ(none.size(), 0);
}

// The dense Schur complement's factorization from kLapackSchurOrder rows on: the factor in the
// lower triangle (the strict upper one untouched), solves against Eigen's, and false — not a
// crash — for a matrix that is not positive definite.
TEST(DenseLapack, CholeskyFactorsSolvesAndRejectsIndefiniteMatrices) {
  std::mt19937 rng(11);
  for (Eigen::Index n : {0, 1, 7, 230}) {
    const MatrixXd g = random_matrix(rng, n, n);
    const MatrixXd a = g * g.transpose() + MatrixXd::Identity(n, n);
    MatrixXd factor = a;
    factor.triangularView<Eigen::StrictlyUpper>().setConstant(42.0);
    ASSERT_TRUE(cholesky(factor)) << n;
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < j; ++i) ASSERT_EQ(factor(i, j), 42.0) << n << ": (" << i << ", " << j << ")";
    const MatrixXd l = factor.triangularView<Eigen::Lower>();
    const double scale = 1 + a.lpNorm<Eigen::Infinity>(), order = 1 + static_cast<double>(n);
    EXPECT_LE((l * l.transpose() - a).lpNorm<Eigen::Infinity>(), 1e-13 * order * scale) << n;
    VectorXd b = random_matrix(rng, n, 1), x = b;
    cholesky_solve(factor, x);
    EXPECT_LE((a * x - b).lpNorm<Eigen::Infinity>(), 1e-12 * order * scale * (1 + x.lpNorm<Eigen::Infinity>())) << n;
    if (n > 0) {
      EXPECT_LE((x - a.llt().solve(b)).lpNorm<Eigen::Infinity>(), 1e-10 * (1 + x.lpNorm<Eigen::Infinity>()));
    }
  }
  MatrixXd indefinite = MatrixXd::Identity(70, 70);
  indefinite(40, 40) = -1e-3;
  EXPECT_FALSE(cholesky(indefinite));
  MatrixXd wrong(3, 4);
  EXPECT_THROW(cholesky(wrong), std::invalid_argument);
}

// The triangular kernels of the HKM direction: L⁻¹B, B L and (L Lᵀ)⁻¹, reading L's lower
// triangle only, against Eigen (lower_solve's B a map with a leading dimension larger than its
// rows).
TEST(DenseLapack, TriangularSolveProductAndInverseReadTheLowerTriangle) {
  std::mt19937 rng(17);
  for (Eigen::Index n : {0, 1, 9, 70}) {
    const MatrixXd g = random_matrix(rng, n, n);
    const MatrixXd a = g * g.transpose() + MatrixXd::Identity(n, n);
    MatrixXd factor = a.llt().matrixL();
    const MatrixXd l = factor;
    factor.triangularView<Eigen::StrictlyUpper>().setConstant(42.0);  // must not be read
    const double order = 1 + static_cast<double>(n);
    MatrixXd storage = random_matrix(rng, n + 3, 5);
    Eigen::Map<MatrixXd, 0, Eigen::OuterStride<>> b(storage.data(), n, 5, Eigen::OuterStride<>(n + 3));
    const MatrixXd b0 = b;
    lower_solve(factor, b);
    EXPECT_LE((l * b - b0).lpNorm<Eigen::Infinity>(), 1e-12 * order * (1 + b0.lpNorm<Eigen::Infinity>())) << n;
    MatrixXd c = random_matrix(rng, 4, n);
    const MatrixXd expected = c * l;
    times_lower(c, factor);
    EXPECT_LE((c - expected).lpNorm<Eigen::Infinity>(), 1e-13 * order * (1 + expected.lpNorm<Eigen::Infinity>())) << n;
    MatrixXd inverse(n, n);
    ASSERT_TRUE(cholesky_inverse(factor, inverse)) << n;
    EXPECT_EQ(inverse, inverse.transpose()) << n;
    EXPECT_LE((inverse * a - MatrixXd::Identity(n, n)).lpNorm<Eigen::Infinity>(), 1e-11 * order) << n;
  }
  MatrixXd singular = MatrixXd::Identity(3, 3), out(3, 3);
  singular(1, 1) = 0.0;
  EXPECT_FALSE(cholesky_inverse(singular, out));
  MatrixXd wrong(3, 4);
  EXPECT_THROW(lower_solve(MatrixXd::Identity(4, 4), wrong), std::invalid_argument);
  EXPECT_THROW(times_lower(wrong, MatrixXd::Identity(3, 3)), std::invalid_argument);
}

// y = A x from A's upper triangle alone (the lower one holds the Schur complement's factor).
TEST(DenseLapack, SymmetricMultiplyReadsTheUpperTriangle) {
  std::mt19937 rng(13);
  for (Eigen::Index n : {0, 1, 9, 230}) {
    const MatrixXd g = random_matrix(rng, n, n);
    const MatrixXd a = g + g.transpose();
    MatrixXd stored = a;
    stored.triangularView<Eigen::StrictlyLower>().setConstant(-7.0);
    const VectorXd x = random_matrix(rng, n, 1);
    VectorXd y;
    symmetric_multiply_upper(stored, x, y);
    ASSERT_EQ(y.size(), n);
    if (n > 0) {
      EXPECT_LE((y - a * x).lpNorm<Eigen::Infinity>(), 1e-12 * (1 + (a * x).lpNorm<Eigen::Infinity>())) << n;
    }
  }
  VectorXd y;
  EXPECT_THROW(symmetric_multiply_upper(MatrixXd(3, 3), VectorXd(4), y), std::invalid_argument);
}

}  // namespace
}  // namespace trailercert::sdp::detail
