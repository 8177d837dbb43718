// Shared pieces of the trailercert command line: exit codes, output helpers.
#pragma once

#include <cmath>
#include <iosfwd>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

namespace trailercert::cli {

// Documented in docs/cli.md; other tools rely on them.
enum ExitCode : int {
  kOk = 0,             // the command did what it was asked and the answer is positive
  kNegative = 1,       // a negative answer: no equilibrium, not certified, a claim is false
  kBadInput = 2,       // bad input or usage: the message names the field, value and rule
  kInternalError = 3,  // an internal or numerical failure
};

// Thrown by a command to end with a negative answer (exit 1) and a reason on stderr.
class NegativeAnswer : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A command-line value that breaks a rule (exit 2), e.g. a curvature that is not finite.
[[noreturn]] void bad_option(const std::string& option, const std::string& value,
                             const std::string& rule);

// JSON has no infinity: an unbounded limit is written as null.
inline nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

// Prints JSON (pretty, round-trip precision) to stdout.
void print_json(const nlohmann::json& j);

// Registers `trailercert model ...`.  `exit_code` receives the command's result code.
void add_model_commands(CLI::App& app, int& exit_code);

// Registers `trailercert sdp solve`.
void add_sdp_commands(CLI::App& app, int& exit_code);

// Registers `trailercert certify`.
void add_certify_commands(CLI::App& app, int& exit_code);

// Registers `trailercert check` (check_cli.hpp).
void add_check_commands(CLI::App& app, int& exit_code);

// Registers `trailercert lattice build | plan`.
void add_lattice_commands(CLI::App& app, int& exit_code);

// Registers `trailercert prune` (the hybrid system).
void add_hybrid_commands(CLI::App& app, int& exit_code);

}  // namespace trailercert::cli
