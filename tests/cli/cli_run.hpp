// Running the command line from a test: a scratch folder per test process, and a run that
// captures the exit code, stdout and stderr.  Shared by the CLI tests of every module.
#pragma once

#include <gtest/gtest.h>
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

// A folder of this test process (named after `prefix` and the pid; one per process, so the
// first call's prefix names it), removed with everything in it when the process exits normally
// and every test passed: after a failure it stays, with the inputs and outputs of the runs.
inline std::filesystem::path scratch(const std::string& prefix = "trailercert-cli-") {
  struct Folder {
    std::filesystem::path path;
    ~Folder() {
      if (::testing::UnitTest::GetInstance()->Failed()) return;
      std::error_code ignored;  // a folder that cannot be removed must not fail the test run
      std::filesystem::remove_all(path, ignored);
    }
  };
  static const Folder folder{[&prefix] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }()};
  return folder.path;
}

// Runs `program args` with stdin from /dev/null.
inline CliRun run_program(const std::string& program, const std::string& args) {
  const std::filesystem::path out = scratch() / "stdout", err = scratch() / "stderr";
  const std::string cmd = program + " " + args + " >" + out.string() + " 2>" + err.string() + " </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

}  // namespace trailercert::test
