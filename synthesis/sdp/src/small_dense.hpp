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
// The four-lane SVD below reproduces the single one bit for bit only where the single one's
// arithmetic is what the lanes do: SSE2 double arithmetic with no wider vectors (AVX changes the
// order of Eigen's column sums) and no contraction into FMAs (which the lanes' intrinsics would
// not get).  That is the x86-64 baseline this project builds for; anywhere else the four SVDs are
// four separate calls.
#if defined(__SSE2__) && defined(__SSE2_MATH__) && !defined(__AVX__) && !defined(__FMA__) && \
    defined(__FLT_EVAL_METHOD__) && __FLT_EVAL_METHOD__ == 0
#define TRAILERCERT_SDP_SVD_LANES 1
#include <emmintrin.h>
#else
#define TRAILERCERT_SDP_SVD_LANES 0
#endif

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
// The sweeps of one_sided_jacobi_svd (and of its four-lane form) stop after this many.
inline constexpr int kJacobiSweeps = 40;

template <int N>
void one_sided_jacobi_svd(Eigen::Matrix<Real, N, N>& B, Eigen::Matrix<Real, N, N>& V,
                          Eigen::Matrix<Real, N, 1>& sigma) {
  V.setIdentity();
  for (int sweep = 0; sweep < kJacobiSweeps; ++sweep) {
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

// Four one_sided_jacobi_svd<N> at once, for the NT scaling of four blocks of the same order: the
// rotations of one block form a single chain of divisions and square roots (each pair's rotation
// needs the columns the previous one changed), so one SVD keeps the processor waiting; four
// independent ones in the two lanes of two SSE2 registers fill those waits (in isolation 1.8–2.1
// times faster per SVD for orders 4–8).  The results are bit for bit those of four separate calls
// (tests/sdp/test_small_dense.cpp): each lane does the same operations in the same order —
// the column sums in the order of Eigen's own SSE2 reduction of a fixed-size column (pairs of
// entries, the pairs summed by halves, an odd last entry added at the end) — and a lane whose
// pair is already orthogonal keeps its columns by a select, not by a rotation by 1 and 0.
// The lockstep runs until every lane has had a sweep without a rotation (a lane that has
// converged stays unchanged).  Elsewhere — long double, builds other than the SSE2 baseline
// (TRAILERCERT_SDP_SVD_LANES above) — four separate calls.  (A NaN's sign may differ: the
// compilers order the operands of commutative operations as they like; the solver never
// scales a block whose factors hold a NaN, small_cholesky rejects them first.)
namespace lanes {
#if TRAILERCERT_SDP_SVD_LANES
// Four doubles: lanes 0–1 in lo, 2–3 in hi.  A mask has all bits set in the lanes where it holds.
struct Four {
  __m128d lo, hi;
};
inline Four operator+(Four a, Four b) { return {_mm_add_pd(a.lo, b.lo), _mm_add_pd(a.hi, b.hi)}; }
inline Four operator-(Four a, Four b) { return {_mm_sub_pd(a.lo, b.lo), _mm_sub_pd(a.hi, b.hi)}; }
inline Four operator*(Four a, Four b) { return {_mm_mul_pd(a.lo, b.lo), _mm_mul_pd(a.hi, b.hi)}; }
inline Four operator/(Four a, Four b) { return {_mm_div_pd(a.lo, b.lo), _mm_div_pd(a.hi, b.hi)}; }
inline Four operator|(Four a, Four b) { return {_mm_or_pd(a.lo, b.lo), _mm_or_pd(a.hi, b.hi)}; }
inline Four all(double x) { return {_mm_set1_pd(x), _mm_set1_pd(x)}; }
inline Four sqrt(Four a) { return {_mm_sqrt_pd(a.lo), _mm_sqrt_pd(a.hi)}; }
inline Four abs(Four a) {
  const __m128d magnitude = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  return {_mm_and_pd(a.lo, magnitude), _mm_and_pd(a.hi, magnitude)};
}
inline Four greater(Four a, Four b) { return {_mm_cmpgt_pd(a.lo, b.lo), _mm_cmpgt_pd(a.hi, b.hi)}; }
inline Four greater_equal(Four a, Four b) { return {_mm_cmpge_pd(a.lo, b.lo), _mm_cmpge_pd(a.hi, b.hi)}; }
inline bool any(Four mask) { return _mm_movemask_pd(_mm_or_pd(mask.lo, mask.hi)) != 0; }
inline Four select(Four mask, Four a, Four b) {
  return {_mm_or_pd(_mm_and_pd(mask.lo, a.lo), _mm_andnot_pd(mask.lo, b.lo)),
          _mm_or_pd(_mm_and_pd(mask.hi, a.hi), _mm_andnot_pd(mask.hi, b.hi))};
}
inline double lane(Four a, int l) {
  double x[4];
  _mm_storeu_pd(x, a.lo);
  _mm_storeu_pd(x + 2, a.hi);
  return x[l];
}
// Σₖ a[k]·b[k] over the pairs (2s, 2s+1) … of [2·First, 2·(First + Pairs)): even and odd entries
// apart, each summed by halves — Eigen's packet reduction.
template <int First, int Pairs>
void pair_sums(const Four* a, const Four* b, Four& even, Four& odd) {
  if constexpr (Pairs == 1) {
    even = a[2 * First] * b[2 * First];
    odd = a[2 * First + 1] * b[2 * First + 1];
  } else {
    Four even1, odd1, even2, odd2;
    pair_sums<First, Pairs / 2>(a, b, even1, odd1);
    pair_sums<First + Pairs / 2, Pairs - Pairs / 2>(a, b, even2, odd2);
    even = even1 + even2;
    odd = odd1 + odd2;
  }
}
template <int N>
Four column_dot(const Four* a, const Four* b) {
  Four even, odd;
  pair_sums<0, N / 2>(a, b, even, odd);
  Four sum = even + odd;
  if constexpr (N % 2 == 1) sum = sum + a[N - 1] * b[N - 1];
  return sum;
}
#endif
}  // namespace lanes

template <int N>
void one_sided_jacobi_svd_x4(Eigen::Matrix<Real, N, N>* const (&B)[4], Eigen::Matrix<Real, N, N>* const (&V)[4],
                             Eigen::Matrix<Real, N, 1>* const (&sigma)[4]) {
#if TRAILERCERT_SDP_SVD_LANES
  if constexpr (std::is_same_v<Real, double> && N >= 2) {
    using lanes::Four;
    Four b[N][N], v[N][N];  // [column][row], one block per lane
    for (int p = 0; p < N; ++p)
      for (int i = 0; i < N; ++i) {
        b[p][i] = {_mm_set_pd((*B[1])(i, p), (*B[0])(i, p)), _mm_set_pd((*B[3])(i, p), (*B[2])(i, p))};
        v[p][i] = lanes::all(i == p ? 1.0 : 0.0);
      }
    const Four one = lanes::all(1.0), minus_one = lanes::all(-1.0), two = lanes::all(2.0), zero = lanes::all(0.0);
    const Four tolerance = lanes::all(kJacobiOrthogonality);
    for (int sweep = 0; sweep < kJacobiSweeps; ++sweep) {
      Four rotated = zero;
      for (int p = 0; p < N - 1; ++p)
        for (int q = p + 1; q < N; ++q) {
          const Four alpha = lanes::column_dot<N>(b[p], b[p]), beta = lanes::column_dot<N>(b[q], b[q]);
          const Four gamma = lanes::column_dot<N>(b[p], b[q]);
          const Four rotate = lanes::greater(lanes::abs(gamma), tolerance * lanes::sqrt(alpha * beta));
          if (!lanes::any(rotate)) continue;
          rotated = rotated | rotate;
          // The lanes that do not rotate may divide by γ = 0 here; their results are not used.
          const Four zeta = (beta - alpha) / (two * gamma);
          const Four t = lanes::select(lanes::greater_equal(zeta, zero), one, minus_one) /
                         (lanes::abs(zeta) + lanes::sqrt(one + zeta * zeta));
          const Four c = one / lanes::sqrt(one + t * t), s = c * t;
          for (int i = 0; i < N; ++i) {
            const Four bp = b[p][i], bq = b[q][i];
            b[p][i] = lanes::select(rotate, c * bp - s * bq, bp);
            b[q][i] = lanes::select(rotate, s * bp + c * bq, bq);
            const Four vp = v[p][i], vq = v[q][i];
            v[p][i] = lanes::select(rotate, c * vp - s * vq, vp);
            v[q][i] = lanes::select(rotate, s * vp + c * vq, vq);
          }
        }
      if (!lanes::any(rotated)) break;
    }
    for (int p = 0; p < N; ++p) {
      const Four norm = lanes::sqrt(lanes::column_dot<N>(b[p], b[p]));
      for (int l = 0; l < 4; ++l) {
        (*sigma[l])[p] = lanes::lane(norm, l);
        for (int i = 0; i < N; ++i) (*B[l])(i, p) = lanes::lane(b[p][i], l), (*V[l])(i, p) = lanes::lane(v[p][i], l);
      }
    }
    return;
  }
#endif
  for (int l = 0; l < 4; ++l) one_sided_jacobi_svd<N>(*B[l], *V[l], *sigma[l]);
}

TRAILERCERT_SDP_DETAIL_END
