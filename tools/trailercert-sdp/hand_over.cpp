// The static front end's hand-over to trailercert-sdp-full (hand_over.hpp).
#include "hand_over.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#ifndef TRAILERCERT_SDP_FULL_NAME
#error "tools/CMakeLists.txt defines TRAILERCERT_SDP_FULL_NAME, the full executable's file name"
#endif

namespace trailercert::cli {

namespace {
std::vector<char*> command_line;  // argv, null-terminated
bool verbose = false;             // --verbose: a hand-over says why
}  // namespace

void remember_command_line(int argc, char** argv) { command_line.assign(argv, argv + argc + 1); }

void remember_verbosity(bool say_why) { verbose = say_why; }

void hand_over(const char* reason) {
  // The full executable sits next to this one (the build tree and the installed bin/ alike):
  // found by /proc/self/exe, else by argv[0] when that names a path, else on PATH.
  std::string self(4096, '\0');
  const ssize_t length = readlink("/proc/self/exe", self.data(), self.size());
  if (length > 0 && static_cast<std::size_t>(length) < self.size()) self.resize(static_cast<std::size_t>(length));
  else self = command_line.size() > 1 && std::strchr(command_line[0], '/') ? command_line[0] : "";
  const bool beside = !self.empty();
  std::string full = beside ? self.substr(0, self.rfind('/') + 1) + TRAILERCERT_SDP_FULL_NAME : TRAILERCERT_SDP_FULL_NAME;
  // A process already handed over that would hand over again is the front end under the full
  // executable's name (a broken installation): it stops instead of executing itself forever.
  // (The full executable clears the variable at its start: nothing it runs inherits it.)
  if (std::getenv(kHandedOverVariable)) {
    std::fprintf(stderr, "trailercert-sdp: %s, but this process was handed over already (%s is set): %s is not the full executable\n",
                 reason, kHandedOverVariable, full.c_str());
    std::_Exit(127);
  }
  setenv(kHandedOverVariable, "1", 1);
  if (verbose) std::cerr << "trailercert-sdp: " << reason << ": handing over to " << full << '\n';
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  std::vector<char*> argv = command_line;
  if (argv.size() < 2) argv = {nullptr, nullptr};
  argv[0] = full.data();
  if (beside) execv(full.c_str(), argv.data());
  else execvp(full.c_str(), argv.data());
  const int error = errno;
  std::fprintf(stderr, "trailercert-sdp: %s, and %s cannot be run: %s\n", reason, full.c_str(), std::strerror(error));
  std::_Exit(127);
}

}  // namespace trailercert::cli

// For the trampolines of lazy_libraries.cpp built with TRAILERCERT_LAZY_HAND_OVER and the
// CHOLMOD of cholmod_hand_over.cpp: a BLAS, LAPACK, METIS or CHOLMOD routine called in the
// static front end.
extern "C" [[noreturn]] void trailercert_sdp_hand_over(const char* routine) {
  const std::string reason = std::string("the solver called ") + routine + ", which this static executable leaves to the full one";
  trailercert::cli::hand_over(reason.c_str());
}
