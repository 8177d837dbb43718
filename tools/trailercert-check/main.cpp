// trailercert-check: the independent certificate checker on its own, for CI machines that need
// nothing else.  The same command as `trailercert check` (docs/cli.md).
#include "../trailercert/check_cli.hpp"
#include "../trailercert/standalone_main.hpp"

#ifndef TRAILERCERT_VERSION
#define TRAILERCERT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  return trailercert::cli::run_standalone(
      "trailercert-check: check trailercert certificates in exact arithmetic (docs/certificate-format.md)",
      std::string("trailercert-check ") + TRAILERCERT_VERSION, trailercert::cli::configure_check, argc, argv);
}
