// The extended-precision build's dense kernels (src/dense_eigen.cpp: dense_lapack.hpp on Eigen,
// in long double) against their contracts: one triangle read, the other left alone, outputs
// exactly symmetric where promised, failures reported.  Compiled with TRAILERCERT_SDP_EXTENDED,
// so that dense_lapack.hpp declares the extended build's functions (src/real.hpp).
#include <gtest/gtest.h>

#include <random>

#include "dense_lapack.hpp"

namespace trailercert::sdp::detail {
namespace {

static_assert(std::is_same_v<Real, long double>, "this test is compiled with TRAILERCERT_SDP_EXTENDED");

using Matrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
using Vector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;

Matrix random_matrix(std::mt19937& rng, Eigen::Index rows, Eigen::Index cols) {
  std::normal_distribution<double> normal;
  Matrix m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

Matrix spd(std::mt19937& rng, Eigen::Index n) {
  const Matrix a = random_matrix(rng, n, n);
  return a * a.transpose() + Real(n) * Matrix::Identity(n, n);
}

// Bounds far below double's rounding (2.2e-16) and a few hundred ulps of long double's
// (1.1e-19): a kernel that computed in double anywhere would fail them.
constexpr Real kTight = 1e-17L;

// The reference product by plain loops (not the Eigen product the kernels use).
Matrix product_by_loops(const Matrix& a, const Matrix& b) {
  Matrix out = Matrix::Zero(a.rows(), b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < b.cols(); ++j)
      for (Eigen::Index k = 0; k < a.cols(); ++k) out(i, j) += a(i, k) * b(k, j);
  return out;
}

TEST(DenseEigen, ProductsAndCongruencesMatchTheirDefinitions) {
  std::mt19937 rng(5);
  const Matrix a = random_matrix(rng, 9, 7), b = random_matrix(rng, 9, 6);
  Matrix out(7, 6);
  multiply(a, true, b, false, out);
  EXPECT_LE((out - product_by_loops(a.transpose(), b)).lpNorm<Eigen::Infinity>(), kTight);
  Matrix wrong(3, 3);
  EXPECT_THROW(multiply(a, false, b, false, wrong), std::invalid_argument);
  Matrix g(7, 7);
  gram(a, true, g);
  EXPECT_LE((g - product_by_loops(a.transpose(), a)).lpNorm<Eigen::Infinity>(), kTight);
  EXPECT_EQ(g, g.transpose());
  // Only X's lower triangle is read: garbage above the diagonal changes nothing.
  const Matrix x = spd(rng, 9);
  Matrix x_lower = x;
  x_lower.triangularView<Eigen::StrictlyUpper>().setConstant(1e30L);
  const Matrix r = random_matrix(rng, 9, 9);
  Matrix c(9, 9), ct(9, 9);
  congruence_transposed(r, x_lower, ct);
  congruence(r, x_lower, c);
  const Matrix rt = r.transpose();
  EXPECT_LE((ct - product_by_loops(product_by_loops(rt, x), r)).lpNorm<Eigen::Infinity>(), 1e2L * kTight);
  EXPECT_LE((c - product_by_loops(product_by_loops(r, x), rt)).lpNorm<Eigen::Infinity>(), 1e2L * kTight);
  EXPECT_EQ(c, c.transpose());
  EXPECT_EQ(ct, ct.transpose());
}

TEST(DenseEigen, CholeskyFactorsSolvesAndInvertsInPlace) {
  std::mt19937 rng(6);
  const Matrix m = spd(rng, 8);
  Matrix f = m;
  f.triangularView<Eigen::StrictlyUpper>().setConstant(7.0L);  // must survive untouched
  ASSERT_TRUE(cholesky(f));
  EXPECT_TRUE((f.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().array() ==
               Matrix(Matrix::Constant(8, 8, 7.0L).triangularView<Eigen::StrictlyUpper>()).array())
                  .all());
  const Matrix l = f.triangularView<Eigen::Lower>();
  EXPECT_LE((product_by_loops(l, l.transpose()) - m).lpNorm<Eigen::Infinity>(), kTight * m.lpNorm<Eigen::Infinity>());
  Vector b = random_matrix(rng, 8, 1), x = b;
  cholesky_solve(f, x);
  EXPECT_LE((product_by_loops(m, x) - b).lpNorm<Eigen::Infinity>(), 1e2L * kTight);
  Matrix inverse(8, 8);
  ASSERT_TRUE(cholesky_inverse(f, inverse));
  EXPECT_LE((product_by_loops(inverse, m) - Matrix::Identity(8, 8)).lpNorm<Eigen::Infinity>(), 1e2L * kTight);
  EXPECT_EQ(inverse, inverse.transpose());
  Matrix indefinite = -m;
  EXPECT_FALSE(cholesky(indefinite));
  Matrix singular = Matrix::Zero(3, 3), singular_inverse(3, 3);
  EXPECT_FALSE(cholesky_inverse(singular, singular_inverse));
  EXPECT_THROW(cholesky_inverse(f, singular_inverse), std::invalid_argument);
}

TEST(DenseEigen, TriangularProductsAndSymmetricKernels) {
  std::mt19937 rng(7);
  Matrix l = random_matrix(rng, 6, 6);
  l.diagonal().array() += 4.0L;
  const Matrix lower = l.triangularView<Eigen::Lower>();  // l's upper triangle is not read
  const Matrix b = random_matrix(rng, 6, 5);
  Matrix solved = b;
  lower_solve(l, solved);
  EXPECT_LE((product_by_loops(lower, solved) - b).lpNorm<Eigen::Infinity>(), 10 * kTight);
  Matrix times = b.transpose();
  times_lower(times, l);
  EXPECT_LE((times - product_by_loops(b.transpose(), lower)).lpNorm<Eigen::Infinity>(), kTight);
  const Matrix s = spd(rng, 6);
  Matrix s_upper = s;
  s_upper.triangularView<Eigen::StrictlyLower>().setConstant(1e30L);
  const Vector x = random_matrix(rng, 6, 1);
  Vector y;
  symmetric_multiply_upper(s_upper, x, y);
  EXPECT_LE((y - product_by_loops(s, x)).lpNorm<Eigen::Infinity>(), 10 * kTight);
  Vector values, only_values;
  Matrix vectors;
  Matrix s_lower = s;  // only the lower triangle is read
  s_lower.triangularView<Eigen::StrictlyUpper>().setConstant(1e30L);
  ASSERT_TRUE(symmetric_eigen(s_lower, values, vectors));
  ASSERT_TRUE(symmetric_eigenvalues(s_lower, only_values));
  EXPECT_LE((product_by_loops(s, vectors) - vectors * values.asDiagonal()).lpNorm<Eigen::Infinity>(), 1e2L * kTight);
  EXPECT_LE((only_values - values).lpNorm<Eigen::Infinity>(), 1e3L * kTight);
  for (Eigen::Index i = 1; i < values.size(); ++i) EXPECT_LE(values[i - 1], values[i]);  // ascending
}

}  // namespace
}  // namespace trailercert::sdp::detail
