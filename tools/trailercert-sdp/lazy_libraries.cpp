// Lazy binding of BLAS, LAPACK and METIS for the standalone solver (tools/CMakeLists.txt).
//
// Why: most SDP files solve in a millisecond or two, and loading OpenBLAS costs more than that:
// about 3 ms and 3.7 MiB resident on the 2-core benchmark machine (2026-12-22: a dlopen of
// libblas.so.3 alone takes 3.2–3.4 ms, spent on its 14 000 symbolic relocations and on
// libgfortran and libquadmath, not in its constructor, which costs nothing measurable in a
// static link), METIS another 0.3–0.5 ms and 0.5 MiB. Yet only large problems call
// them: blocks of order ≥ 64 and dense Schur complements of ≥ 200 rows (dense_lapack.hpp), and
// CHOLMOD's supernodal factorization and METIS ordering. So trailercert-sdp does not name
// these libraries at all. It defines, instead, every BLAS, LAPACK and METIS function that the
// solver library and the static CHOLMOD archive call. Each one opens its library by soname
// (TRAILERCERT_LAZY_BLAS and friends, read from the libraries found at configure time) on its
// first call, looks up the real function and forwards to it. So a machine's BLAS alternative is
// honoured as with an ordinary link (by trailercert-sdp-full, where the static front end has
// OpenBLAS linked in: hand_over.hpp). A routine missing from this list (a newer SuiteSparse may
// call another) would not fail the link: --as-needed would quietly bring the shared library
// back. The test SdpExecutable.LoadsNoBlasLapackOrMetisAtStartUp (ldd) catches that.
//
// The forwarding is a plain call with the same arguments. Every argument of these Fortran and
// METIS interfaces is a pointer. Each character argument also has a hidden length, appended
// by gfortran's calling convention; CHOLMOD's C callers do not pass those, so the trampolines
// take only the pointers and pass length 1 (every such argument is one character).
//
// A library that cannot be loaded ends the process with the dynamic loader's exit code for a
// missing library, 127, and the reason on stderr, just as an ordinary link would have at start-up
// (docs/cli.md).
#ifndef TRAILERCERT_LAZY_HAND_OVER
#include <dlfcn.h>
#endif

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <utility>

#if !defined(TRAILERCERT_LAZY_BLAS) || !defined(TRAILERCERT_LAZY_LAPACK) || !defined(TRAILERCERT_LAZY_METIS)
#error "tools/CMakeLists.txt defines the sonames TRAILERCERT_LAZY_BLAS, TRAILERCERT_LAZY_LAPACK, TRAILERCERT_LAZY_METIS"
#endif

#ifdef TRAILERCERT_LAZY_HAND_OVER
// In the static front end (hand_over.hpp) no library is ever opened: the first call of a
// routine hands the whole run over to the full executable.
extern "C" [[noreturn]] void trailercert_sdp_hand_over(const char* routine);
#endif

namespace {

using P = void*;

// The function `symbol` of the library `soname`, loading the library on first use.
void* resolve(const char* soname, const char* symbol) {
#ifdef TRAILERCERT_LAZY_HAND_OVER
  static_cast<void>(soname);
  trailercert_sdp_hand_over(symbol);
#else
  // dlopen counts references: a second call for the same soname returns the same handle.
  // RTLD_LAZY, as an ordinary link binds: OpenBLAS's own calls are bound when first made, not
  // all at its loading (0.3–0.4 ms less to open it on the benchmark machine, median of 40).
  void* library = dlopen(soname, RTLD_LAZY | RTLD_LOCAL);
  void* function = library ? dlsym(library, symbol) : nullptr;
  if (!function) {
    const char* why = dlerror();
    std::fprintf(stderr, "trailercert-sdp: this problem needs %s from %s, which cannot be loaded: %s\n", symbol,
                 soname, why ? why : "symbol not found");
    std::_Exit(127);
  }
  return function;
#endif
}

// Calls the Fortran routine `function` with `args` and then `Lengths` hidden character lengths
// of 1.
template <std::size_t Lengths, class... Args>
void call_fortran(void* function, Args... args) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    using Routine = void (*)(Args..., decltype(static_cast<void>(I), std::size_t{})...);
    reinterpret_cast<Routine>(function)(args..., (static_cast<void>(I), std::size_t{1})...);
  }(std::make_index_sequence<Lengths>{});
}

}  // namespace

// The pointer parameters and the forwarded arguments of a routine with 5, 8, 10, 11, 12 or 13 of them.
#define TRAILERCERT_PARAMS_5 P a, P b, P c, P d, P e
#define TRAILERCERT_ARGS_5 a, b, c, d, e
#define TRAILERCERT_PARAMS_8 TRAILERCERT_PARAMS_5, P f, P g, P h
#define TRAILERCERT_ARGS_8 TRAILERCERT_ARGS_5, f, g, h
#define TRAILERCERT_PARAMS_10 TRAILERCERT_PARAMS_8, P i, P j
#define TRAILERCERT_ARGS_10 TRAILERCERT_ARGS_8, i, j
#define TRAILERCERT_PARAMS_11 TRAILERCERT_PARAMS_10, P k
#define TRAILERCERT_ARGS_11 TRAILERCERT_ARGS_10, k
#define TRAILERCERT_PARAMS_12 TRAILERCERT_PARAMS_11, P l
#define TRAILERCERT_ARGS_12 TRAILERCERT_ARGS_11, l
#define TRAILERCERT_PARAMS_13 TRAILERCERT_PARAMS_12, P m
#define TRAILERCERT_ARGS_13 TRAILERCERT_ARGS_12, m

// One trampoline: `name` takes `count` pointers and forwards them, and `lengths` hidden lengths,
// to the same name in `soname`. The function pointer is looked up once (a thread-safe local
// static: CHOLMOD may call from OpenMP threads).
#define TRAILERCERT_FORTRAN(soname, name, count, lengths)                  \
  extern "C" void name(TRAILERCERT_PARAMS_##count) {                       \
    static void* const function = resolve(soname, #name);                  \
    call_fortran<lengths>(function, TRAILERCERT_ARGS_##count);             \
  }

// BLAS, double: called by CHOLMOD's supernodal factorization and solve and by dense_lapack.cpp.
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, dgemm_, 13, 2)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, dgemv_, 11, 1)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, dsymv_, 10, 1)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, dsyr2k_, 12, 2)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, dsyrk_, 10, 2)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, dtrmm_, 11, 4)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, dtrsm_, 11, 4)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, dtrsv_, 8, 3)
// BLAS, complex: CHOLMOD's complex factorization links them; the solver never calls it.
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, zgemm_, 13, 2)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, zgemv_, 11, 1)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, zherk_, 10, 2)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, ztrsm_, 11, 4)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_BLAS, ztrsv_, 8, 3)
// LAPACK.
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_LAPACK, dpotrf_, 5, 1)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_LAPACK, dpotri_, 5, 1)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_LAPACK, zpotrf_, 5, 1)
TRAILERCERT_FORTRAN(TRAILERCERT_LAZY_LAPACK, dsyevd_, 11, 2)

#undef TRAILERCERT_FORTRAN

// METIS (CHOLMOD's nested-dissection ordering). idx_t is METIS's build-time integer; only
// pointers to it cross here, so the trampolines need not know its width.
extern "C" int METIS_NodeND(P nvtxs, P xadj, P adjncy, P vwgt, P options, P perm, P iperm) {
  using Routine = int (*)(P, P, P, P, P, P, P);
  static const auto function = reinterpret_cast<Routine>(resolve(TRAILERCERT_LAZY_METIS, "METIS_NodeND"));
  return function(nvtxs, xadj, adjncy, vwgt, options, perm, iperm);
}

extern "C" int METIS_ComputeVertexSeparator(P nvtxs, P xadj, P adjncy, P vwgt, P options, P sepsize, P part) {
  using Routine = int (*)(P, P, P, P, P, P, P);
  static const auto function = reinterpret_cast<Routine>(resolve(TRAILERCERT_LAZY_METIS, "METIS_ComputeVertexSeparator"));
  return function(nvtxs, xadj, adjncy, vwgt, options, sepsize, part);
}
