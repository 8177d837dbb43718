// The main() of the standalone executables (trailercert-check, trailercert-sdp): one command,
// configured on the app itself, and the exit codes of docs/cli.md.
#pragma once

#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

namespace trailercert::cli {

// `configure(app, exit_code)` adds the command's options and callback; returns the exit code.
template <class Configure>
int run_standalone(const std::string& description, const std::string& version, Configure configure, int argc,
                   char** argv) {
  CLI::App app{description};
  app.set_version_flag("--version", version);
  int exit_code = 0;
  configure(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;  // bad usage
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return 3;
  }
  return exit_code;
}

}  // namespace trailercert::cli
