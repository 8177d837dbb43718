// trailercert-sdp: our interior-point SDP solver on its own, the same command as
// `trailercert sdp solve` (docs/cli.md).  It links the solver library, CLI11 and nlohmann-json and
// nothing else, so it starts as fast as CSDP's and SDPA's executables: tools/benchmarks/sdp.py
// runs it beside them.
#include <exception>
#include <iostream>

#include "../trailercert/cli.hpp"
#include "../trailercert/sdp_cli.hpp"

#ifndef TRAILERCERT_VERSION
#define TRAILERCERT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"trailercert-sdp: solve a semidefinite program in SDPA sparse format (docs/sdp.md)"};
  app.set_version_flag("--version", std::string("trailercert-sdp ") + TRAILERCERT_VERSION);
  int exit_code = trailercert::cli::kOk;
  trailercert::cli::configure_sdp_solve(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return trailercert::cli::kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return trailercert::cli::kInternalError;
  }
  return exit_code;
}
