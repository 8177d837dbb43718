// dense_lapack.hpp in the extended-precision build (real.hpp): BLAS and LAPACK have no long
// double, so these are Eigen's kernels and plain loops, with the contracts of the header.  The
// build's thresholds (kLapackOrder, kLapackSchurOrder) are never reached, so the solver does not
// call them; they are complete all the same, and tests/sdp/test_dense_eigen.cpp holds them to
// the header's contracts.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "block_kernels.hpp"  // symmetrize_in_place
#include "dense_lapack.hpp"

TRAILERCERT_SDP_DETAIL_BEGIN

namespace {
using Vector = RealVector;
using Matrix = RealMatrix;

// The LAPACK versions' checks of the shapes, with the same messages.
void require(bool shapes_match, const char* what) {
  if (!shapes_match) throw std::invalid_argument(std::string("sdp: ") + what + " with mismatched sizes");
}
}  // namespace

void multiply(ConstMatRef a, bool transpose_a, ConstMatRef b, bool transpose_b, MatRef out) {
  const Eigen::Index m = transpose_a ? a.cols() : a.rows(), k = transpose_a ? a.rows() : a.cols();
  const Eigen::Index n = transpose_b ? b.rows() : b.cols();
  require((transpose_b ? b.cols() : b.rows()) == k && out.rows() == m && out.cols() == n, "multiply");
  if (transpose_a && transpose_b) out.noalias() = a.transpose() * b.transpose();
  else if (transpose_a) out.noalias() = a.transpose() * b;
  else if (transpose_b) out.noalias() = a * b.transpose();
  else out.noalias() = a * b;
}

void gram(ConstMatRef a, bool transpose, MatRef out) {
  const Eigen::Index n = transpose ? a.cols() : a.rows();
  require(out.rows() == n && out.cols() == n, "gram");
  if (transpose) out.noalias() = a.transpose() * a;
  else out.noalias() = a * a.transpose();
  symmetrize_in_place(out);
}

void congruence_transposed(ConstMatRef r, ConstMatRef x, MatRef out) {
  require(x.rows() == x.cols() && r.rows() == x.rows() && out.rows() == r.cols() && out.cols() == r.cols(),
          "congruence");
  const Matrix xr = x.selfadjointView<Eigen::Lower>() * r;
  out.noalias() = r.transpose() * xr;
  symmetrize_in_place(out);
}

void congruence(ConstMatRef r, ConstMatRef x, MatRef out) {
  require(x.rows() == x.cols() && r.cols() == x.rows() && out.rows() == r.rows() && out.cols() == r.rows(),
          "congruence");
  const Matrix xrt = x.selfadjointView<Eigen::Lower>() * r.transpose();
  out.noalias() = r * xrt;
  symmetrize_in_place(out);
}

bool cholesky(MatRef a) {  // column by column in the lower triangle; the strict upper one untouched
  if (a.cols() != a.rows()) throw std::invalid_argument("sdp: cholesky of a non-square matrix");
  const Eigen::Index n = a.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    Real pivot = a(j, j);
    for (Eigen::Index k = 0; k < j; ++k) pivot -= a(j, k) * a(j, k);
    if (!(pivot > 0)) return false;
    const Real ljj = std::sqrt(pivot);
    a(j, j) = ljj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      Real s = a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= a(i, k) * a(j, k);
      a(i, j) = s / ljj;
    }
  }
  return true;
}

void cholesky_solve(ConstMatRef factor, Eigen::Ref<Vector> b) {
  require(factor.rows() == factor.cols() && b.size() == factor.rows(), "cholesky_solve");
  factor.triangularView<Eigen::Lower>().solveInPlace(b);
  factor.transpose().triangularView<Eigen::Upper>().solveInPlace(b);
}

void symmetric_multiply_upper(ConstMatRef a, const Vector& x, Vector& y) {
  require(a.cols() == a.rows() && x.size() == a.rows(), "symmetric_multiply_upper");
  y.noalias() = a.selfadjointView<Eigen::Upper>() * x;
}

void lower_solve(ConstMatRef l, MatRef b) {
  require(l.rows() == b.rows() && l.cols() == b.rows(), "lower_solve");
  l.triangularView<Eigen::Lower>().solveInPlace(b);
}

void times_lower(MatRef b, ConstMatRef l) {
  require(l.rows() == b.cols() && l.cols() == b.cols(), "times_lower");
  const Matrix product = b * l.triangularView<Eigen::Lower>();
  b = product;
}

bool cholesky_inverse(ConstMatRef l, MatRef out) {
  const Eigen::Index n = l.rows();
  require(l.cols() == n && out.rows() == n && out.cols() == n, "cholesky_inverse");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!(l(i, i) != 0)) return false;
  Matrix inverse = Matrix::Identity(n, n);  // L⁻¹, then L⁻ᵀ L⁻¹
  l.triangularView<Eigen::Lower>().solveInPlace(inverse);
  out.noalias() = inverse.transpose() * inverse;
  symmetrize_in_place(out);
  return true;
}

bool symmetric_eigen(ConstMatRef a, Vector& values, Matrix& vectors) {
  Eigen::SelfAdjointEigenSolver<Matrix> es(Matrix(a.selfadjointView<Eigen::Lower>()));
  if (es.info() != Eigen::Success) return false;
  values = es.eigenvalues();
  vectors = es.eigenvectors();
  return true;
}

bool symmetric_eigenvalues(ConstMatRef a, Vector& values) {
  Eigen::SelfAdjointEigenSolver<Matrix> es(Matrix(a.selfadjointView<Eigen::Lower>()), Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success) return false;
  values = es.eigenvalues();
  return true;
}

TRAILERCERT_SDP_DETAIL_END
