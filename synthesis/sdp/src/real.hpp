// The solver's floating-point type.  Its internals (src/*.cpp but problem.cpp) are written once on
// detail::Real and compiled twice: as double, and with TRAILERCERT_SDP_EXTENDED defined as long
// double (x87 extended precision on x86-64: a 64-bit significand, machine epsilon 2⁻⁶³ ≈ 1.1e-19
// against double's 2⁻⁵² ≈ 2.2e-16).  Settings::precision decides which one runs (docs/sdp.md, "Extended
// precision").  Each build's detail namespace lives in its own inline namespace, standard or
// extended, so that both link into one library: every name and template instance of the
// internals differs between the two at link level, while the source names stay the same.
// The public API (trailercert/sdp.hpp) and the problem's data stay double in both.
#pragma once

#include <Eigen/Core>
#include <limits>

#ifdef TRAILERCERT_SDP_EXTENDED
#define TRAILERCERT_SDP_PRECISION extended
#else
#define TRAILERCERT_SDP_PRECISION standard
#endif

#define TRAILERCERT_SDP_DETAIL_BEGIN \
  namespace trailercert::sdp::detail {  \
  inline namespace TRAILERCERT_SDP_PRECISION {
#define TRAILERCERT_SDP_DETAIL_END \
  }                                \
  }

TRAILERCERT_SDP_DETAIL_BEGIN
#ifdef TRAILERCERT_SDP_EXTENDED
using Real = long double;
static_assert(std::numeric_limits<Real>::digits > std::numeric_limits<double>::digits,
              "the extended-precision build needs a long double wider than double (x86-64 Linux: x87)");
// True in the build where BLAS, LAPACK and CHOLMOD (all double only) are available.
inline constexpr bool kSystemLibraries = false;
#else
using Real = double;
inline constexpr bool kSystemLibraries = true;
#endif
using RealMatrix = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic>;
using RealVector = Eigen::Matrix<Real, Eigen::Dynamic, 1>;
// This build's machine epsilon over double's: 1 in the double build (so that every threshold
// scaled by it is exactly what it was), 2⁻¹¹ in the extended one.  Thresholds that stand for
// "rounding level" (a rotation too small to matter, a residual at rounding, the first
// regularization) scale with it; the extended build would otherwise stop at double's level.
inline constexpr Real kRoundingScale = std::numeric_limits<Real>::epsilon() / std::numeric_limits<double>::epsilon();
TRAILERCERT_SDP_DETAIL_END

#ifdef TRAILERCERT_SDP_EXTENDED
// Expressions that mix the problem's double data with long double iterates (c · x, 0.5 * M):
// Eigen's documented customization point for mixed scalar types, the result in long double.
// Only the extended build's translation units (and its test) mix the two.
namespace Eigen {
template <typename BinaryOp>
struct ScalarBinaryOpTraits<long double, double, BinaryOp> {
  using ReturnType = long double;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, long double, BinaryOp> {
  using ReturnType = long double;
};
}  // namespace Eigen
#endif
