// The certificate checker's command line (check_cli.hpp).
#include <iostream>
#include <memory>

#include "check_cli.hpp"
#include "cli.hpp"
#include "trailercert/certificate_format.hpp"
#include "trailercert/check.hpp"

namespace trailercert::cli {
namespace {

struct CheckCommand {
  std::vector<std::string> files;
  std::string junit;
  bool json = false;
};

int run_check(const CheckCommand& c) {
  std::vector<check::Result> results;
  for (const std::string& file : c.files) {
    results.push_back(check::check_certificate_file(file));
    const check::Result& r = results.back();
    if (r.verdict != check::Verdict::valid) std::cerr << r.Summary() << '\n';
    if (!c.json) std::cout << check::to_string(r.verdict) << ": " << file << '\n';
  }
  if (!c.junit.empty()) certificate::write_file_atomically(c.junit, check::to_junit(results));
  if (c.json) std::cout << check::to_json(results).dump(2) << '\n';
  return check::exit_code(results);
}

}  // namespace

void configure_check(CLI::App& command, int& exit_code) {
  auto c = std::make_shared<CheckCommand>();
  command.add_option("CERT", c->files, "certificate JSON files")->required();
  command.add_option("--junit", c->junit, "also write the verdicts as JUnit XML to this file");
  command.add_flag("--json", c->json, "machine-readable verdicts on stdout");
  command.footer(
      "Exit codes: 0 every certificate is valid, 1 a claim is false (stderr names the claim, where and by how "
      "much), 2 a file is unreadable or malformed (stderr names the field and the reason).");
  command.callback([c, &exit_code] { exit_code = run_check(*c); });
}

void add_check_commands(CLI::App& app, int& exit_code) {
  configure_check(*app.add_subcommand("check", "Check certificates in exact arithmetic (the independent checker)"),
                  exit_code);
}

}  // namespace trailercert::cli
