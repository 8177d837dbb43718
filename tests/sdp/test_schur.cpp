// The Schur complement system (src/schur.hpp) on its dense paths: Eigen's LLT below
// kLapackSchurOrder rows and, from there on, LAPACK's factor stored in the same matrix as M (its
// strict lower triangle, the diagonal shared with M and swapped in by whichever of the solve and
// the refinement's product runs).  Solves interleaved with those products must see M whole.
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

// A symmetric positive semidefinite matrix of rank `rank` (full rank: definite) whose rows are
// scaled over eight decades, as the Schur complement's are near the optimum.
MatrixXd graded_spd(std::mt19937& rng, int m, int rank) {
  std::normal_distribution<double> normal;
  MatrixXd g(m, rank);
  for (Eigen::Index i = 0; i < g.size(); ++i) g.data()[i] = normal(rng);
  VectorXd scale(m);
  for (int i = 0; i < m; ++i) scale[i] = std::pow(10.0, 8.0 * i / std::max(1, m - 1) - 4.0);
  MatrixXd a = g * g.transpose();
  if (rank == m) a += MatrixXd::Identity(m, m);
  return scale.asDiagonal() * a * scale.asDiagonal();
}

void assemble(SchurSystem& s, const MatrixXd& a) {
  s.clear();
  s.dense().triangularView<Eigen::Upper>() = a.triangularView<Eigen::Upper>();  // as the solver: upper only
}

double relative_residual(const MatrixXd& a, const VectorXd& x, const VectorXd& b) {
  return (a * x - b).lpNorm<Eigen::Infinity>() / (a.lpNorm<Eigen::Infinity>() * x.lpNorm<Eigen::Infinity>());
}

TEST(SchurSystem, DenseSolvesAreAccurateOnBothSidesOfTheLapackThreshold) {
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  for (int m : {12, static_cast<int>(kLapackSchurOrder) + 37}) {
    SchurSystem s(m, false, {});
    // Two iterations' worth: assembled, factored, several solves; then assembled afresh.
    for (int round = 0; round < 2; ++round) {
      const MatrixXd a = graded_spd(rng, m, m);
      assemble(s, a);
      ASSERT_TRUE(s.factor()) << m;
      EXPECT_EQ(s.regularization(), 0.0) << m;
      for (int k = 0; k < 3; ++k) {
        VectorXd b(m);
        for (int i = 0; i < m; ++i) b[i] = normal(rng);
        VectorXd x = b;
        s.solve(x);
        EXPECT_LE(relative_residual(a, x, b), 1e-14) << m << " round " << round << " solve " << k;
        // Between solves the product is M's, diagonal included, whatever the storage holds.
        VectorXd y;
        s.multiply(x, y);
        // (Entrywise against |M| |x|: the graded rows cancel in M x.)
        const VectorXd error = (y - a * x).cwiseAbs(), bound = 1e-13 * (a.cwiseAbs() * x.cwiseAbs());
        EXPECT_TRUE((error.array() <= bound.array()).all()) << m << ": " << (error - bound).maxCoeff();
      }
    }
  }
}

// A singular M (rank m − 3) is factored with a diagonal shift, and the refinement against the
// unshifted M still solves a consistent system; a negative definite one is refused, and the next
// assembly of a definite matrix factors as if nothing had happened.
TEST(SchurSystem, DenseRegularizesSingularAndRefusesIndefiniteMatrices) {
  std::mt19937 rng(9);
  std::normal_distribution<double> normal;
  for (int m : {20, static_cast<int>(kLapackSchurOrder) + 10}) {
    SchurSystem s(m, false, {});
    const MatrixXd singular = graded_spd(rng, m, m - 3);
    assemble(s, singular);
    ASSERT_TRUE(s.factor()) << m;
    EXPECT_GT(s.regularization(), 0.0) << m;
    VectorXd y(m);
    for (int i = 0; i < m; ++i) y[i] = normal(rng);
    const VectorXd b = singular * y;  // in the range of M
    VectorXd x = b;
    s.solve(x);
    EXPECT_LE((singular * x - b).lpNorm<Eigen::Infinity>(), 1e-6 * b.lpNorm<Eigen::Infinity>()) << m;

    // (One negative pivot of a graded matrix is small against the largest diagonal entry, and the
    // shift rescues it; a negative definite matrix no shift up to 1e-3 can.)
    const MatrixXd indefinite = -graded_spd(rng, m, m);
    assemble(s, indefinite);
    EXPECT_FALSE(s.factor()) << m;

    const MatrixXd definite = graded_spd(rng, m, m);
    assemble(s, definite);
    ASSERT_TRUE(s.factor()) << m;
    EXPECT_EQ(s.regularization(), 0.0) << m;
    VectorXd c(m);
    for (int i = 0; i < m; ++i) c[i] = normal(rng);
    VectorXd z = c;
    s.solve(z);
    EXPECT_LE(relative_residual(definite, z, c), 1e-14) << m;
  }
}

}  // namespace
}  // namespace trailercert::sdp::detail
