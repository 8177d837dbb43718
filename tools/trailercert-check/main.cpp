// trailercert-check: the independent certificate checker on its own, for CI machines that need
// nothing else.  The same command as `trailercert check` (docs/cli.md).
#include <exception>
#include <iostream>

#include "../trailercert/check_cli.hpp"

#ifndef TRAILERCERT_VERSION
#define TRAILERCERT_VERSION "unknown"
#endif

int main(int argc, char** argv) {
  CLI::App app{"trailercert-check: check trailercert certificates in exact arithmetic (docs/certificate-format.md)"};
  app.set_version_flag("--version", std::string("trailercert-check ") + TRAILERCERT_VERSION);
  int exit_code = 0;
  trailercert::cli::configure_check(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << '\n';
    return 3;
  }
  return exit_code;
}
