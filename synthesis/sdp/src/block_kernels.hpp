// Products and size dispatch of the per-block kernels, shared by the solver (solver.cpp) and the
// Schur assembly (block_terms.cpp).
#pragma once

#include "real.hpp"

#include <Eigen/Dense>
#include <type_traits>

#include "dense_lapack.hpp"

TRAILERCERT_SDP_DETAIL_BEGIN

using Mat = RealMatrix;
using Vec = RealVector;

// Small blocks dominate the LMIs synthesis writes (1,024 blocks of 4×4 is typical): the
// per-block kernels are instantiated for fixed sizes 1..8, where Eigen unrolls and allocates
// nothing, and for dynamic sizes above.
template <int N>
using Fixed = Eigen::Matrix<Real, N, N>;
template <int N>
auto view(Mat& M) {
  if constexpr (N == Eigen::Dynamic) return Eigen::Map<Mat>(M.data(), M.rows(), M.cols());
  else return Eigen::Map<Fixed<N>>(M.data());
}
template <int N>
auto view(const Mat& M) {
  if constexpr (N == Eigen::Dynamic) return Eigen::Map<const Mat>(M.data(), M.rows(), M.cols());
  else return Eigen::Map<const Fixed<N>>(M.data());
}
// An uninitialized n×n matrix of type M (fixed or dynamic size).
template <class M>
M square(Eigen::Index n) {
  if constexpr (M::SizeAtCompileTime == Eigen::Dynamic) return M(n, n);
  else return M();
}

// A B as an Eigen expression.  Fixed sizes use lazyProduct, the coefficient-wise product: Eigen's
// default for a fixed-size product switches to its blocked GEMM kernel (packing included) for
// 8×8, which costs more than the arithmetic of an 8×8 product (10 % of all instructions of the
// 64-block 8×8 benchmark); up to 7×7 the default already is the coefficient-wise product.
template <int N, class AM, class BM>
auto small_product(const AM& A, const BM& B) {
  if constexpr (N == Eigen::Dynamic) return A * B;
  else return A.lazyProduct(B);
}
// Rᵀ X R and R X Rᵀ into out: Eigen's products (fixed-size for small blocks), BLAS for large ones
// (dense_lapack.hpp).
template <int N, class RM, class XM, class OM>
void rt_x_r(const RM& R, const XM& X, OM&& out) {
  if constexpr (N == Eigen::Dynamic)
    if (R.rows() >= kLapackOrder) return congruence_transposed(R, X, out);
  using M = std::conditional_t<N == Eigen::Dynamic, Mat, Fixed<N>>;
  M rtx = small_product<N>(R.transpose(), X);  // (Rᵀ X) R: Eigen's own order, and so its rounding
  out.noalias() = small_product<N>(rtx, R);
}
template <int N, class RM, class XM, class OM>
void r_x_rt(const RM& R, const XM& X, OM&& out) {
  if constexpr (N == Eigen::Dynamic)
    if (R.rows() >= kLapackOrder) return congruence(R, X, out);
  using M = std::conditional_t<N == Eigen::Dynamic, Mat, Fixed<N>>;
  M rx = small_product<N>(R, X);
  out.noalias() = small_product<N>(rx, R.transpose());
}
// out ← ½(out + outᵀ), in place (a temporary would be n² per call).
template <class OM>
void symmetrize_in_place(OM&& out) {
  for (Eigen::Index j = 0; j < out.cols(); ++j)
    for (Eigen::Index i = j + 1; i < out.rows(); ++i) out(i, j) = out(j, i) = 0.5 * (out(i, j) + out(j, i));
}
// R Rᵀ into out, exactly symmetric (the Schur routes read one triangle of it): dsyrk for large
// blocks (half a product's arithmetic), Eigen's product with its two triangles averaged.
template <int N, class RM, class OM>
void r_rt(const RM& R, OM&& out) {
  if constexpr (N == Eigen::Dynamic)
    if (R.rows() >= kLapackOrder) return gram(R, false, out);
  out.noalias() = small_product<N>(R, R.transpose());
  symmetrize_in_place(out);
}
// op(A) op(B) into out, likewise.
// The transposes are template parameters so that each call compiles one Eigen product, not four.
template <int N, bool TA, bool TB, class AM, class BM, class OM>
void product(const AM& A, const BM& B, OM&& out) {
  if constexpr (N == Eigen::Dynamic)
    if (A.rows() >= kLapackOrder) return multiply(A, TA, B, TB, out);
  if constexpr (TA && TB) out.noalias() = small_product<N>(A.transpose(), B.transpose());
  else if constexpr (TA) out.noalias() = small_product<N>(A.transpose(), B);
  else if constexpr (TB) out.noalias() = small_product<N>(A, B.transpose());
  else out.noalias() = small_product<N>(A, B);
}

// Debug builds (the sanitizer run) instantiate sizes 1 and 2 only — their special cases — so
// that the unoptimized, instrumented object stays small; Release instantiates all eight.
#ifdef NDEBUG
inline constexpr int kLargestFixedOrder = 8;
#else
inline constexpr int kLargestFixedOrder = 2;
#endif
template <class F>
decltype(auto) with_size(Eigen::Index n, F&& f) {
  switch (n) {
    case 1: return f(std::integral_constant<int, 1>{});
    case 2: return f(std::integral_constant<int, 2>{});
#ifdef NDEBUG
    case 3: return f(std::integral_constant<int, 3>{});
    case 4: return f(std::integral_constant<int, 4>{});
    case 5: return f(std::integral_constant<int, 5>{});
    case 6: return f(std::integral_constant<int, 6>{});
    case 7: return f(std::integral_constant<int, 7>{});
    case 8: return f(std::integral_constant<int, 8>{});
#endif
    default: return f(std::integral_constant<int, Eigen::Dynamic>{});
  }
}

TRAILERCERT_SDP_DETAIL_END
