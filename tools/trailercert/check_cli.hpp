// `check CERT.json... [--junit FILE] [--json]`, shared by `trailercert check` and the standalone
// `trailercert-check` (which links the checker and CLI11 only).  Verdicts on stdout, diagnostics
// on stderr; exit 0 all valid, 1 a claim is false, 2 a file is unreadable or malformed.
#pragma once

#include <CLI/CLI.hpp>

namespace trailercert::cli {

// Adds the check options to `command` and a callback that sets `exit_code`.
void configure_check(CLI::App& command, int& exit_code);

}  // namespace trailercert::cli
