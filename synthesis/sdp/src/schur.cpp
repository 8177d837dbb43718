#include "schur.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#ifndef TRAILERCERT_SDP_EXTENDED
#include <cholmod.h>
#endif

#include "dense_lapack.hpp"

TRAILERCERT_SDP_DETAIL_BEGIN

// CHOLMOD is double only: the extended-precision build (real.hpp) factors every Schur
// complement densely, and its SchurSystem has no sparse path.
#ifdef TRAILERCERT_SDP_EXTENDED
struct SchurSystem::Cholmod {};
#else
struct SchurSystem::Cholmod {
  cholmod_common common{};
  cholmod_sparse* matrix = nullptr;
  cholmod_factor* factor = nullptr;
  Cholmod() {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;
    common.quick_return_if_not_posdef = 1;
  }
  ~Cholmod() {
    if (factor) cholmod_free_factor(&factor, &common);
    if (matrix) cholmod_free_sparse(&matrix, &common);
    cholmod_finish(&common);
  }
};
#endif

SchurSystem::SchurSystem(int m, bool sparse, const std::vector<std::pair<int, int>>& pattern)
    : m_(m), sparse_(kSystemLibraries && sparse && m > 0), shared_storage_(!sparse_ && m >= kLapackSchurOrder) {
  if (!sparse_) {
    dense_ = RealMatrix::Zero(m, m);
    return;
  }
  // Column-major upper triangle with every diagonal entry present (for regularization).
  std::vector<std::pair<int, int>> cols;  // (col, row)
  cols.reserve(pattern.size() + static_cast<std::size_t>(m));
  for (auto [i, j] : pattern) cols.emplace_back(std::max(i, j), std::min(i, j));
  for (int i = 0; i < m; ++i) cols.emplace_back(i, i);
  std::sort(cols.begin(), cols.end());
  cols.erase(std::unique(cols.begin(), cols.end()), cols.end());
  colptr_.assign(static_cast<std::size_t>(m) + 1, 0);
  rowind_.reserve(cols.size());
  for (auto [j, i] : cols) {
    ++colptr_[static_cast<std::size_t>(j) + 1];
    rowind_.push_back(i);
  }
  for (int j = 0; j < m; ++j) colptr_[j + 1] += colptr_[j];
  values_.assign(rowind_.size(), 0.0);
#ifndef TRAILERCERT_SDP_EXTENDED
  cholmod_ = std::make_unique<Cholmod>();
  auto& c = cholmod_->common;
  cholmod_->matrix = cholmod_allocate_sparse(m, m, rowind_.size(), 1, 1, 1, CHOLMOD_REAL, &c);
  if (!cholmod_->matrix) throw std::bad_alloc();
  std::memcpy(cholmod_->matrix->p, colptr_.data(), colptr_.size() * sizeof(int));
  std::memcpy(cholmod_->matrix->i, rowind_.data(), rowind_.size() * sizeof(int));
  cholmod_->factor = cholmod_analyze(cholmod_->matrix, &c);
  if (!cholmod_->factor) throw std::runtime_error("CHOLMOD could not analyze the Schur complement pattern");
#endif
}

SchurSystem::~SchurSystem() = default;

void SchurSystem::clear() {
  if (sparse_) {
    std::fill(values_.begin(), values_.end(), 0.0);
  } else {
    dense_.setZero();
    factor_diagonal_in_place_ = false;
  }
}

int SchurSystem::position(int i, int j) const {
  if (i > j) std::swap(i, j);
  auto begin = rowind_.begin() + colptr_[static_cast<std::size_t>(j)];
  auto end = rowind_.begin() + colptr_[static_cast<std::size_t>(j) + 1];
  auto it = std::lower_bound(begin, end, i);
  return (it != end && *it == i) ? static_cast<int>(it - rowind_.begin()) : -1;
}

bool SchurSystem::factor() {
  regularization_ = 0.0;
  use_diagonal(false);  // M's own diagonal (after clear() and the assembly it is there already)
  if (m_ == 0) return true;
  // Symmetric diagonal equilibration: factor D^{-1/2} M D^{-1/2}, whose unit diagonal removes
  // the ill-conditioning that comes only from the scale of the rows (large near the optimum).
  RealVector diag(m_);
  if (!sparse_) {
    // Eigen's LLT reads M whole; with shared storage the lower triangle is the factor's.
    if (!shared_storage_)
      dense_.triangularView<Eigen::StrictlyLower>() = dense_.transpose().triangularView<Eigen::StrictlyLower>();
    diag = dense_.diagonal();
  } else {
    for (int j = 0; j < m_; ++j) diag[j] = values_[static_cast<std::size_t>(colptr_[j + 1] - 1)];
  }
  if (!diag.allFinite()) return false;
  if (shared_storage_) {  // M's diagonal aside: each try below writes the factor's over it
    other_diagonal_ = diag;
    factor_diagonal_in_place_ = true;
  }
  const Real largest = diag.cwiseAbs().maxCoeff();
  for (int i = 0; i < m_; ++i) diag[i] = diag[i] > 1e-300 * std::max<Real>(largest, 1e-300) ? diag[i] : std::max<Real>(largest, 1.0);
  equilibration_ = diag.cwiseSqrt().cwiseInverse();
  const auto d = equilibration_.asDiagonal();
  // Try unregularized first, then δ = 1e-15, 1e-13, ... (relative to the unit diagonal; from
  // 1e-15·kRoundingScale in extended precision).
  for (Real delta = 0.0; delta <= 1e-3; delta = (delta == 0.0 ? 1e-15 * kRoundingScale : delta * 100.0)) {
    regularization_ = delta;
    if (shared_storage_) {
      // The equilibrated lower triangle, formed from M's upper one for each δ (dpotrf
      // overwrites the lower triangle and the diagonal, never the strict upper triangle).
      const RealVector& e = equilibration_;
      for (int j = 0; j < m_; ++j) {
        dense_(j, j) = e[j] * other_diagonal_[j] * e[j] + delta;
        for (int i = j + 1; i < m_; ++i) dense_(i, j) = e[i] * dense_(j, i) * e[j];
      }
      if (cholesky(dense_)) return true;
    } else if (!sparse_) {
      llt_.compute(d * dense_ * d + delta * RealMatrix::Identity(m_, m_));
      if (llt_.info() == Eigen::Success) return true;
    }
#ifndef TRAILERCERT_SDP_EXTENDED
    else {
      auto* x = static_cast<double*>(cholmod_->matrix->x);
      for (int j = 0; j < m_; ++j)
        for (int k = colptr_[j]; k < colptr_[j + 1]; ++k) {
          const int i = rowind_[static_cast<std::size_t>(k)];
          x[k] = values_[static_cast<std::size_t>(k)] * equilibration_[i] * equilibration_[j];
        }
      for (int j = 0; j < m_; ++j) x[colptr_[j + 1] - 1] += delta;
      cholmod_factorize(cholmod_->matrix, cholmod_->factor, &cholmod_->common);
      if (cholmod_->common.status == CHOLMOD_OK && cholmod_->factor->minor == static_cast<std::size_t>(m_) &&
          positive_pivots())
        return true;
    }
#endif
  }
  return false;  // (with shared storage M's diagonal is in other_diagonal_, as after a success)
}

void SchurSystem::use_diagonal(bool of_factor) const {
  if (factor_diagonal_in_place_ == of_factor || other_diagonal_.size() != m_) return;
  auto diagonal = dense_.diagonal();
  diagonal.swap(other_diagonal_);
  factor_diagonal_in_place_ = of_factor;
}

// A simplicial LDLᵀ factorization (CHOLMOD's choice for very sparse factors) accepts negative
// pivots without complaint; M must be positive definite, so D is checked here.
bool SchurSystem::positive_pivots() const {
#ifdef TRAILERCERT_SDP_EXTENDED
  return true;  // no sparse path
#else
  const cholmod_factor* f = cholmod_->factor;
  if (f->is_super || f->is_ll) return true;  // LLᵀ: a non-positive pivot already set `minor`
  const auto* p = static_cast<const int*>(f->p);
  const auto* x = static_cast<const double*>(f->x);
  for (int j = 0; j < m_; ++j)
    if (!(x[p[j]] > 0.0)) return false;  // the diagonal is stored first in each column
  return true;
#endif
}

void SchurSystem::multiply(const RealVector& x, RealVector& y) const {
  if (!sparse_) {
    if (shared_storage_) {  // on the BLAS as the factor: dsymv 7.8 µs against Eigen's 20 µs (m = 229)
      use_diagonal(false);
      symmetric_multiply_upper(dense_, x, y);
    } else {
      y.noalias() = dense_.selfadjointView<Eigen::Upper>() * x;
    }
    return;
  }
  y.setZero(m_);
  for (int j = 0; j < m_; ++j)
    for (int k = colptr_[j]; k < colptr_[j + 1]; ++k) {
      const int i = rowind_[static_cast<std::size_t>(k)];
      const Real v = values_[static_cast<std::size_t>(k)];
      y[j] += v * x[i];
      if (i != j) y[i] += v * x[j];
    }
}

void SchurSystem::solve_once(RealVector& b) const {
  b = b.cwiseProduct(equilibration_);
  if (!sparse_) {
    if (shared_storage_) {
      use_diagonal(true);
      cholesky_solve(dense_, b);
    } else {
      llt_.solveInPlace(b);
    }
    b = b.cwiseProduct(equilibration_);
    return;
  }
#ifndef TRAILERCERT_SDP_EXTENDED
  auto& c = cholmod_->common;
  cholmod_dense* rhs = cholmod_allocate_dense(m_, 1, m_, CHOLMOD_REAL, &c);
  std::copy(b.data(), b.data() + m_, static_cast<double*>(rhs->x));
  cholmod_dense* sol = cholmod_solve(CHOLMOD_A, cholmod_->factor, rhs, &c);
  if (sol) std::copy(static_cast<double*>(sol->x), static_cast<double*>(sol->x) + m_, b.data());
  else b.setConstant(std::numeric_limits<Real>::quiet_NaN());
  b = b.cwiseProduct(equilibration_);
  cholmod_free_dense(&rhs, &c);
  if (sol) cholmod_free_dense(&sol, &c);
#endif
}

void SchurSystem::solve(RealVector& b) const {
  if (m_ == 0) return;
  const RealVector rhs = b;
  solve_once(b);
  // Iterative refinement against the unregularized matrix; a correction is kept only when it
  // reduces the residual.
  RealVector product(m_), candidate(m_);
  multiply(b, product);
  RealVector residual = rhs - product;
  Real norm = residual.lpNorm<Eigen::Infinity>();
  const Real floor = 1e-16 * kRoundingScale * rhs.lpNorm<Eigen::Infinity>();
  for (int k = 0; k < 8 && norm > floor; ++k) {
    solve_once(residual);
    if (!residual.allFinite()) break;
    candidate = b + residual;
    multiply(candidate, product);
    RealVector next = rhs - product;
    const Real next_norm = next.lpNorm<Eigen::Infinity>();
    if (!(next_norm < norm)) break;
    b = candidate;
    residual = std::move(next);
    norm = next_norm;
  }
}

TRAILERCERT_SDP_DETAIL_END
