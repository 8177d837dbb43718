// The static front end of trailercert-sdp (tools/CMakeLists.txt, TRAILERCERT_SDP_STATIC_FRONT).
//
// Why: a fully static executable starts in about 0.5–0.8 ms less than one that the dynamic
// loader has to link against libc and libm, and holds about 1.3 MiB less resident (truss1 on
// the benchmark machine, best of 5: 2.8 → 2.4 ms, 3.4 → 2.2 MiB), which is a fifth to a third
// of a small problem's whole run. But a static executable cannot load BLAS, LAPACK or METIS
// safely: glibc gives a library opened there a second libc, and OpenBLAS's threads then crash
// the process. Two builds follow from that.
//
// - With a single-threaded OpenBLAS archive (TRAILERCERT_SDP_FRONT_BLAS, the default where
//   Debian's libopenblas-serial-dev is installed), BLAS and LAPACK are linked in: no library
//   is opened at all, which also saves the 3 ms that opening the shared OpenBLAS costs. Only
//   CHOLMOD (and METIS, its ordering) is left out. A problem that asks for it
//   (--linear-solver sparse) is handed over before the file is read, one for which the solver
//   will choose it (sdp::may_choose_sparse_schur) after the parse. Should the solver call a
//   CHOLMOD routine anyway, that routine (cholmod_hand_over.cpp) hands over.
// - Without it, the front end solves only the problems that never call those libraries and
//   hands every other one, before reading more than its header, to the full executable. Which
//   problems those are is the solver's to say (sdp::may_use_system_libraries). If the solver
//   called one of them anyway, the front end's trampolines hand over at that call instead
//   (lazy_libraries.cpp, TRAILERCERT_LAZY_HAND_OVER), and so do the CHOLMOD routines.
//
// The full executable, trailercert-sdp-full, is the same command linked as before (the
// libraries opened on first use, lazy_libraries.cpp); the hand-over is an exec with the same
// arguments. A hand-over after the file was read starts the solve again there, nothing having
// been written to stdout; the --verbose log up to that call is then written twice and
// --time-limit counts from the restart.
#pragma once

namespace trailercert::cli {

// Set by hand_over for the process it executes; the full executable unsets it at its start.
inline constexpr const char* kHandedOverVariable = "TRAILERCERT_SDP_HANDED_OVER";

// Keeps the command line for hand_over (main calls it first).
void remember_command_line(int argc, char** argv);

// Whether a hand-over writes its reason to stderr (--verbose); set before the first one.
void remember_verbosity(bool say_why);

// Replaces the process by trailercert-sdp-full with the remembered command line; `reason` is
// written to stderr first with --verbose (remember_verbosity). Does not return: when the full
// executable cannot be run, the reason goes to stderr and the process ends with 127
// (docs/cli.md), as for a library that cannot be loaded.
[[noreturn]] void hand_over(const char* reason);

}  // namespace trailercert::cli
