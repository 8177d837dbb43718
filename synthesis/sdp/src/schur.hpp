// Internal: the Schur complement system M dx = r of the interior-point method, factored densely
// (Eigen's LLT below kLapackSchurOrder rows; from there on LAPACK's dpotrf, solved by dtrsv and
// multiplied by dsymv, in M's own storage) or sparsely (CHOLMOD), with diagonal regularization
// when it is not numerically positive definite and iterative refinement against the
// unregularized matrix.  Not thread-safe: solve() and multiply() swap the shared diagonal.
#pragma once

#include "real.hpp"

#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Dense>

TRAILERCERT_SDP_DETAIL_BEGIN

// Variables from which the automatic choice considers the sparse Schur factorization (Settings;
// Solver::setup).
inline constexpr int kSparseSchurVariables = 200;

class SchurSystem {
 public:
  // `pattern`: the (i ≤ j) pairs that may be nonzero, used by the sparse path only.
  SchurSystem(int m, bool sparse, const std::vector<std::pair<int, int>>& pattern);
  ~SchurSystem();
  SchurSystem(const SchurSystem&) = delete;
  SchurSystem& operator=(const SchurSystem&) = delete;

  bool sparse() const { return sparse_; }
  int size() const { return m_; }

  // Entry storage: dense() for the dense path (upper triangle used), written only between clear()
  // and factor(), which from kLapackSchurOrder rows on puts the factor into the same matrix; for
  // the sparse path the position of (i ≤ j) in values().
  void clear();
  RealMatrix& dense() { return dense_; }
  Real* values() { return values_.data(); }
  int position(int i, int j) const;  // -1 when (i, j) is outside the pattern

  // Factors M; false when even the regularized matrix cannot be factored.
  bool factor();
  Real regularization() const { return regularization_; }
  // Solves M x = b with iterative refinement (in place).
  void solve(RealVector& b) const;
  // y = M x with the assembled, unregularized M (what the refinement measures residuals with).
  void multiply(const RealVector& x, RealVector& y) const;

 private:
  void solve_once(RealVector& b) const;
  bool positive_pivots() const;

  int m_;
  bool sparse_;
  Real regularization_ = 0.0;
  bool shared_storage_;  // dense, from kLapackSchurOrder rows on: M and its factor in dense_
  mutable RealMatrix dense_;  // mutable: solve() and multiply() swap in the diagonal they read
  RealVector equilibration_;  // D^{-1/2}
  Eigen::LLT<RealMatrix> llt_;  // dense, below kLapackSchurOrder
  // With shared storage (LAPACK), in dense_ itself: M in the strict upper triangle,
  // the factor L in the strict lower one, and the two share the diagonal, which holds M's or
  // L's (the other is kept in other_diagonal_); multiply() and solve_once() swap in the one they
  // read.  One m×m matrix instead of two (theta2, m = 498: 2 MB; m = 4000: 128 MB).
  void use_diagonal(bool of_factor) const;
  mutable RealVector other_diagonal_;
  mutable bool factor_diagonal_in_place_ = false;
  // sparse: upper-triangular CSC
  std::vector<int> colptr_, rowind_;
  std::vector<Real> values_;
  struct Cholmod;
  std::unique_ptr<Cholmod> cholmod_;
};

TRAILERCERT_SDP_DETAIL_END
