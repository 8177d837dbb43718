// trailercert: the command line.  Thin by design: every subcommand parses its options, calls a
// library, and prints text or (--json) JSON.  Exit codes: cli.hpp / docs/cli.md.
#include <exception>
#include <iostream>

#include "allocator_policy.hpp"
#include "cli.hpp"
#include "trailercert/models/input_error.hpp"

#ifndef TRAILERCERT_VERSION
#define TRAILERCERT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  using namespace trailercert;
  cli::keep_freed_memory();
  CLI::App app{"trailercert: certified path-following control for truck-and-trailer vehicles"};
  app.set_version_flag("--version", std::string("trailercert ") + TRAILERCERT_VERSION);
  app.require_subcommand(1);
  app.footer("Exit codes: 0 ok, 1 negative answer, 2 bad input or usage, 3 internal failure.");
  int exit_code = cli::kOk;
  cli::add_model_commands(app, exit_code);
  cli::add_sdp_commands(app, exit_code);
  cli::add_certify_commands(app, exit_code);
  cli::add_check_commands(app, exit_code);
  cli::add_lattice_commands(app, exit_code);
  cli::add_hybrid_commands(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the usage error
    return cli::kBadInput;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return cli::kBadInput;
  } catch (const cli::NegativeAnswer& e) {
    std::cerr << e.what() << '\n';
    return cli::kNegative;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return cli::kInternalError;
  }
  return exit_code;
}
