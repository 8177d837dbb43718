// The Schur complement system (src/schur.hpp) on its dense paths: Eigen's LLT below
// kLapackSchurOrder rows and, from there on, LAPACK's factor stored in the same matrix as M (its
// strict lower triangle, the diagonal shared with M and swapped in by whichever of the solve and
// the refinement's product runs).  Solves interleaved with those products must see M whole, and a
// new assembly must find M's storage as clear() left it, whatever the last factor() did.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "dense_lapack.hpp"
#include "schur.hpp"

namespace trailercert::sdp::detail {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

const int kThreshold = static_cast<int>(kLapackSchurOrder);

MatrixXd gaussian(std::mt19937& rng, int rows, int cols) {
  std::normal_distribution<double> normal;
  MatrixXd g(rows, cols);
  for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = normal(rng);
  return g;
}

// A symmetric positive definite matrix whose rows are scaled over eight decades, as the Schur
// complement's are near the optimum.
MatrixXd graded_spd(std::mt19937& rng, int m) {
  const MatrixXd g = gaussian(rng, m, m);
  VectorXd scale(m);
  for (int i = 0; i < m; ++i) scale[i] = std::pow(10.0, 8.0 * i / std::max(1, m - 1) - 4.0);
  const MatrixXd a = g * g.transpose() + MatrixXd::Identity(m, m);
  return scale.asDiagonal() * a * scale.asDiagonal();
}

void assemble(SchurSystem& s, const MatrixXd& a) {
  s.clear();
  s.dense().triangularView<Eigen::Upper>() = a.triangularView<Eigen::Upper>();  // as the solver: upper only
}

// Componentwise: |A x − b| ≤ tol (|A| |x| + |b|), so that the rows scaled by 1e-4 count as much
// as those scaled by 1e8.
bool solves(const MatrixXd& a, const VectorXd& x, const VectorXd& b, double tol) {
  const VectorXd error = (a * x - b).cwiseAbs(), bound = tol * (a.cwiseAbs() * x.cwiseAbs() + b.cwiseAbs());
  return (error.array() <= bound.array()).all();
}

// y = M x, entry by entry against |M| |x| (the graded rows cancel in M x).
bool multiplies(const SchurSystem& s, const MatrixXd& a, const VectorXd& x) {
  VectorXd y;
  s.multiply(x, y);
  const VectorXd error = (y - a * x).cwiseAbs(), bound = 1e-13 * (a.cwiseAbs() * x.cwiseAbs());
  return (error.array() <= bound.array()).all();
}

TEST(SchurSystem, DenseSolvesAreAccurateOnBothSidesOfTheLapackThreshold) {
  std::mt19937 rng(5);
  for (int m : {12, kThreshold - 1, kThreshold, kThreshold + 37}) {
    SchurSystem s(m, false, {});
    // Two iterations' worth: assembled, factored, several solves; then assembled afresh.
    for (int round = 0; round < 2; ++round) {
      const MatrixXd a = graded_spd(rng, m);
      assemble(s, a);
      ASSERT_TRUE(s.factor()) << m;
      EXPECT_EQ(s.regularization(), 0.0) << m;
      for (int k = 0; k < 3; ++k) {
        const VectorXd b = gaussian(rng, m, 1);
        VectorXd x = b;
        s.solve(x);
        EXPECT_TRUE(solves(a, x, b, 1e-13)) << m << " round " << round << " solve " << k;
        // Between solves the product is M's, diagonal included, whatever the storage holds.
        EXPECT_TRUE(multiplies(s, a, x)) << m << " round " << round << " solve " << k;
      }
    }
  }
}

// A factorization not followed by a solve leaves the factor's diagonal in the shared storage; the
// next assembly and factorization must not take it for M's.
TEST(SchurSystem, DenseReassemblyAfterAFactorizationWithoutSolves) {
  std::mt19937 rng(7);
  for (int m : {15, kThreshold + 3}) {
    SchurSystem s(m, false, {});
    assemble(s, graded_spd(rng, m));
    ASSERT_TRUE(s.factor()) << m;
    const MatrixXd a = graded_spd(rng, m);
    assemble(s, a);
    ASSERT_TRUE(s.factor()) << m;
    const VectorXd b = gaussian(rng, m, 1);
    VectorXd x = b;
    s.solve(x);
    EXPECT_TRUE(solves(a, x, b, 1e-13)) << m;
  }
}

// A matrix with a negative eigenvalue of 1e-10 relative (no Cholesky factorization in double
// can pass it) is factored with a diagonal shift, and the refinement against the unshifted M
// still solves a consistent system; a negative definite one is refused, after which the product
// is still M's, and the next assembly of a definite matrix factors as if nothing had happened.
TEST(SchurSystem, DenseRegularizesIndefiniteByRoundingAndRefusesNegativeDefinite) {
  std::mt19937 rng(9);
  for (int m : {20, kThreshold + 10}) {
    SchurSystem s(m, false, {});
    const MatrixXd g = gaussian(rng, m, m - 1);
    // v spans the orthogonal complement of g's columns: M v = −ε v.
    const MatrixXd q = Eigen::HouseholderQR<MatrixXd>(g).householderQ() * MatrixXd::Identity(m, m);
    const VectorXd v = q.col(m - 1);
    const MatrixXd psd = g * g.transpose();
    const MatrixXd slightly_indefinite = psd - 1e-10 * psd.lpNorm<Eigen::Infinity>() * v * v.transpose();
    assemble(s, slightly_indefinite);
    ASSERT_TRUE(s.factor()) << m;
    EXPECT_GT(s.regularization(), 0.0) << m;
    const VectorXd y = gaussian(rng, m, 1);
    const VectorXd b = slightly_indefinite * y;  // in the range of M
    VectorXd x = b;
    s.solve(x);
    EXPECT_LE((slightly_indefinite * x - b).lpNorm<Eigen::Infinity>(), 1e-6 * b.lpNorm<Eigen::Infinity>()) << m;

    const MatrixXd negative_definite = -graded_spd(rng, m);
    assemble(s, negative_definite);
    EXPECT_FALSE(s.factor()) << m;
    EXPECT_TRUE(multiplies(s, negative_definite, gaussian(rng, m, 1))) << m;

    const MatrixXd definite = graded_spd(rng, m);
    assemble(s, definite);
    ASSERT_TRUE(s.factor()) << m;
    EXPECT_EQ(s.regularization(), 0.0) << m;
    const VectorXd c = gaussian(rng, m, 1);
    VectorXd z = c;
    s.solve(z);
    EXPECT_TRUE(solves(definite, z, c, 1e-13)) << m;
  }
}

}  // namespace
}  // namespace trailercert::sdp::detail
