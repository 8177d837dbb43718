// Running the command line from a test: a scratch folder per test process, and a run that
// captures the exit code, stdout and stderr.  Shared by the CLI tests of every module.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace trailercert::test {

struct CliRun {
  int code;
  std::string out;
  std::string err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A folder of this test process (named after `prefix` and the pid).
inline std::filesystem::path scratch(const std::string& prefix = "trailercert-cli-") {
  static const std::filesystem::path dir = [&prefix] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// Runs `program args` with stdin from /dev/null.
inline CliRun run_program(const std::string& program, const std::string& args) {
  const std::filesystem::path out = scratch() / "stdout", err = scratch() / "stderr";
  const std::string cmd = program + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

}  // namespace trailercert::test
