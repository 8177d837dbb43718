// trailercert-sdp: our interior-point SDP solver on its own, the same command as
// `trailercert sdp solve` (docs/cli.md).  It links the solver library, CLI11 and nlohmann-json and
// nothing else, so it starts as fast as CSDP's and SDPA's executables: tools/benchmarks/sdp.py
// runs it beside them.
#include "../trailercert/allocator_policy.hpp"
#include "../trailercert/sdp_cli.hpp"
#include "../trailercert/standalone_main.hpp"
#include "hand_over.hpp"  // kHandedOverVariable; the rest in the static front end only

#include <cstdlib>

#ifndef TRAILERCERT_VERSION
#define TRAILERCERT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
#ifdef TRAILERCERT_SDP_STATIC_FRONT
  trailercert::cli::remember_command_line(argc, argv);
#else
  unsetenv(trailercert::cli::kHandedOverVariable);  // the hand-over ends here (hand_over.hpp)
#endif
  trailercert::cli::keep_freed_memory();
  return trailercert::cli::run_standalone(
      "trailercert-sdp: solve a semidefinite program in SDPA sparse format (docs/sdp.md)",
      std::string("trailercert-sdp ") + TRAILERCERT_VERSION, trailercert::cli::configure_sdp_solve, argc, argv);
}
