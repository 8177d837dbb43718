// Kernels of the small fixed-size PSD blocks (n ≤ 8) that Eigen has too, written out: compiled
// for eight sizes, Eigen::LLT and Eigen::SelfAdjointEigenSolver were most of the time GCC took to
// compile solver.cpp (its front end, in their instantiations).  These are plain loops.
// The NT scaling's SVD is here for a second reason: Eigen's two-sided JacobiSVD costs several
// times more on these sizes.
#pragma once

#include "real.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <type_traits>

TRAILERCERT_SDP_DETAIL_BEGIN

// The lower Cholesky factor L (upper triangle zero) of a small symmetric A, its lower triangle
// read: false unless every pivot is positive, so a NaN fails (Eigen::LLT tests pivot <= 0 and
// lets a NaN through).
template <int N, class AM>
bool small_cholesky(const AM& A, Eigen::Matrix<Real, N, N>& L) {
  L.setZero();
  for (int j = 0; j < N; ++j) {
    Real pivot = A(j, j);
    for (int k = 0; k < j; ++k) pivot -= L(j, k) * L(j, k);
    if (!(pivot > 0)) return false;
    const Real ljj = std::sqrt(pivot);
    L(j, j) = ljj;
    for (int i = j + 1; i < N; ++i) {
      Real s = A(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s / ljj;
    }
  }
  return true;
}

// The smallest eigenvalue of a small symmetric A by cyclic Jacobi rotations, eigenvalues only
// (accurate to a few ulps of ‖A‖, as the QR algorithm; plain loops, cheap to compile for each size).
template <int N>
Real jacobi_min_eigenvalue(Eigen::Matrix<Real, N, N> A) {
  for (int sweep = 0; sweep < 50; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < N - 1; ++p)
      for (int q = p + 1; q < N; ++q) {
        // Skip a pair whose off-diagonal entry no longer changes either diagonal entry in
        // floating point (the Numerical Recipes test): the sweeps stop once every pair is skipped.
        const Real apq = A(p, q), g = 100.0 * std::fabs(apq);
        const Real app = std::fabs(A(p, p)), aqq = std::fabs(A(q, q));
        if (apq == 0.0 || (app + g == app && aqq + g == aqq)) continue;
        rotated = true;
        const Real theta = (A(q, q) - A(p, p)) / (2.0 * apq);
        const Real t = (theta >= 0 ? 1.0 : -1.0) / (std::fabs(theta) + std::sqrt(theta * theta + 1.0));
        const Real c = 1.0 / std::sqrt(t * t + 1.0), s = t * c;
        for (int k = 0; k < N; ++k) {  // A J
          const Real akp = A(k, p), akq = A(k, q);
          A(k, p) = c * akp - s * akq;
          A(k, q) = s * akp + c * akq;
        }
        for (int k = 0; k < N; ++k) {  // Jᵀ (A J)
          const Real apk = A(p, k), aqk = A(q, k);
          A(p, k) = c * apk - s * aqk;
          A(q, k) = s * apk + c * aqk;
        }
        A(p, q) = A(q, p) = 0.0;
      }
    if (!rotated) break;
  }
  return A.diagonal().template minCoeff<Eigen::PropagateNaN>();
}

// One-sided (Hestenes) Jacobi SVD of a small fixed-size B: on return B holds B V = U Σ, V the
// right singular vectors and sigma the singular values (unsorted).  Rotations act on columns
// only, which keeps the small singular values to high relative accuracy (Demmel–Veselić) at a
// fraction of the two-sided JacobiSVD's cost for 2×2..8×8 — the NT scaling of every small block.
// The rotation test of one_sided_jacobi_svd: a pair of columns counts as orthogonal once
// |γ| ≤ tol·√(αβ).  1e-15 in double (4.5 of its ulps).  In extended precision 1.25e-16, not 4.5
// of its own ulps: x87 rotations of the ill-conditioned hinf blocks do not get there, and the
// sweeps ran to their cap of 40 (about 100 000 instructions per 5×5 SVD against 14 000 with
// 1.25e-16; tdt-backward-box-1024 in extended precision 1.28 → 0.79 s), while 1.25e-16 is still
// below double's own rounding level.
inline constexpr Real kJacobiOrthogonality = std::is_same_v<Real, double> ? Real(1e-15) : Real(1.25e-16);

template <int N>
void one_sided_jacobi_svd(Eigen::Matrix<Real, N, N>& B, Eigen::Matrix<Real, N, N>& V,
                          Eigen::Matrix<Real, N, 1>& sigma) {
  V.setIdentity();
  for (int sweep = 0; sweep < 40; ++sweep) {
    bool rotated = false;
    for (int p = 0; p < N - 1; ++p)
      for (int q = p + 1; q < N; ++q) {
        const Real alpha = B.col(p).squaredNorm(), beta = B.col(q).squaredNorm();
        const Real gamma = B.col(p).dot(B.col(q));
        if (!(std::fabs(gamma) > kJacobiOrthogonality * std::sqrt(alpha * beta))) continue;
        rotated = true;
        const Real zeta = (beta - alpha) / (2.0 * gamma);
        const Real t = (zeta >= 0 ? 1.0 : -1.0) / (std::fabs(zeta) + std::sqrt(1.0 + zeta * zeta));
        const Real c = 1.0 / std::sqrt(1.0 + t * t), s = c * t;
        for (int i = 0; i < N; ++i) {
          const Real bp = B(i, p), bq = B(i, q);
          B(i, p) = c * bp - s * bq;
          B(i, q) = s * bp + c * bq;
          const Real vp = V(i, p), vq = V(i, q);
          V(i, p) = c * vp - s * vq;
          V(i, q) = s * vp + c * vq;
        }
      }
    if (!rotated) break;
  }
  sigma = B.colwise().norm().transpose();
}

TRAILERCERT_SDP_DETAIL_END
