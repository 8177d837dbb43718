// `solve FILE.dat-s [--json] [--tol T] ...`, shared by `trailercert sdp solve` and the standalone
// `trailercert-sdp` (which links the solver, CLI11 and nlohmann-json only, so that benchmarks
// against CSDP and SDPA time the solver and not the start-up of the whole command line).
#pragma once

#include <CLI/CLI.hpp>

namespace trailercert::cli {

// Adds the solve options to `command` and a callback that sets `exit_code`: 0 solved, 1 primal
// or dual infeasible (certificate found), 2 bad input, 3 not solved to the tolerance.
void configure_sdp_solve(CLI::App& command, int& exit_code);

}  // namespace trailercert::cli
