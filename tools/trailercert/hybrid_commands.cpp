// `trailercert prune`: the lattice + controller hybrid system — transition maps, stability tests,
// the constraints that make it stable, the hybrid certificate (checked before it is written) and
// an optional closed-loop simulation of a plan with and without the constraints.
// Exit codes: 0 certified (with the constraints written), 1 not certified, 2 bad input.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>

#include "cli.hpp"
#include "trailercert/check.hpp"
#include "trailercert/hybrid.hpp"

#ifndef TRAILERCERT_VERSION
#define TRAILERCERT_VERSION "unknown"
#endif

namespace trailercert::cli {
namespace {

namespace hy = trailercert::hybrid;
namespace lat = trailercert::lattice;

struct PruneCommand {
  std::string lattice;
  std::vector<std::string> certificates;
  std::string out, certificate, scenario, svg;
  bool require_coverage = false;
  double target_rho = hy::PruneOptions{}.target_rho;
  int max_min_dwell = hy::PruneOptions{}.max_min_dwell;
  int cycle_length = hy::AnalysisOptions{}.cycle_length;
  std::string linear_solver = "automatic";
  int runs = 20;
  std::uint64_t seed = 1;
  bool json = false;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "(file)", path, "must be a readable file");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void remove_stale(const std::vector<std::string>& paths) {
  for (const std::string& p : paths) {
    std::error_code ignored;
    if (!p.empty()) std::filesystem::remove(p, ignored);
  }
}

int run_prune(const PruneCommand& c) {
  const lat::Lattice lattice = lat::load_lattice(c.lattice);
  const std::string lattice_text = read_text(c.lattice);
  std::vector<hy::ControllerCertificate> controllers;
  for (const std::string& path : c.certificates) controllers.push_back(hy::read_controller_certificate(path));
  hy::PruneOptions options;
  options.target_rho = c.target_rho;
  options.max_min_dwell = c.max_min_dwell;
  options.analysis.cycle_length = c.cycle_length;
  options.analysis.linear_solver = c.linear_solver == "dense"    ? sdp::LinearSolver::dense
                                   : c.linear_solver == "sparse" ? sdp::LinearSolver::sparse
                                                                 : sdp::LinearSolver::automatic;
  std::optional<lat::Scenario> scenario;
  if (!c.scenario.empty()) scenario = lat::load_scenario(c.scenario);
  auto progress = [](const std::string& line) { std::cerr << "prune: " << line << '\n'; };
  const auto t0 = std::chrono::steady_clock::now();
  auto since = [](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  const hy::SwitchedSystem sys = hy::lattice_switched_system(lattice, controllers, {}, progress);
  const double seconds_maps = since(t0);
  // Which primitives each controller certificate's parameter set covers (the continuous-time
  // proof along the primitive); the maps of the others rest on the numerical integration alone.
  nlohmann::json uncovered = nlohmann::json::object();
  std::set<int> outside_ids;
  for (const hy::ControllerCertificate& cc : controllers) {
    nlohmann::json ids = nlohmann::json::array();
    for (const hy::Outside& o : hy::primitives_outside(lattice, cc.set)) {
      ids.push_back(o.primitive);
      outside_ids.insert(o.primitive);
    }
    uncovered[cc.direction > 0 ? "forward" : "backward"] = ids;
  }
  std::cerr << "prune: " << outside_ids.size() << " of " << sys.modes.size()
            << " primitives lie outside their certificate's parameter set"
            << (c.require_coverage ? " and are disallowed (--require-coverage)" : "") << '\n';
  if (c.require_coverage) {
    options.initial.allowed.emplace();
    for (const hy::Mode& m : sys.modes) {
      if (!outside_ids.count(m.id)) options.initial.allowed->push_back(m.id);
    }
    if (options.initial.allowed->empty()) throw NegativeAnswer("no primitive lies inside its certificate's parameter set");
  }
  const auto t1 = std::chrono::steady_clock::now();
  const hy::Pruning pr = hy::prune(sys, options, progress);
  const double seconds_pruning = since(t1);

  nlohmann::json summary{{"certified", pr.certified},
                         {"primitives", sys.modes.size()},
                         {"unconstrained",
                          {{"lower_bound", pr.before.lower.rho},
                           {"common_lyapunov_rho", pr.before.common.feasible ? nlohmann::json(pr.before.common.rho) : nlohmann::json(nullptr)},
                           {"graph_lyapunov_rho", pr.before.graph.feasible ? nlohmann::json(pr.before.graph.rho) : nlohmann::json(nullptr)}}},
                         {"constraints", hy::constraints_json(pr.constraints, pr.system)},
                         {"uncovered", uncovered},
                         {"log", pr.log}};
  if (pr.certified) {
    summary["constrained"] = {{"lower_bound", pr.after.lower.rho},
                              {"graph_lyapunov_rho", pr.after.graph.rho},
                              {"certificate_rho", pr.certificate.rho},
                              {"nodes", pr.after.graph.P.size()},
                              {"sdp_blocks", pr.certificate.blocks},
                              {"sdp_variables", pr.certificate.variables},
                              {"sparse_schur", pr.certificate.sparse_schur},
                              {"bisection_solves", pr.after.graph.sdp_solves},
                              {"bisection_seconds", pr.after.graph.seconds},
                              {"certificate_solve_seconds", pr.certificate.seconds}};
  }
  // Every output is made and checked before any is written.  The hybrid certificate is made and
  // checked even when it is not asked for: "certified" means the checker accepted it.
  std::string certificate_text;
  if (pr.certified) {
    try {
      certificate_text = hy::hybrid_certificate_json(pr, lattice.vehicle, controllers, std::filesystem::path(c.lattice).filename().string(),
                                                     hy::fingerprint(lattice_text), TRAILERCERT_VERSION).dump(1) + "\n";
    } catch (const std::runtime_error& e) {  // no positive margin in double: not certified
      summary["certified"] = false;
      if (c.json) print_json(summary);
      remove_stale({c.out, c.certificate});
      throw NegativeAnswer(std::string("not certified: ") + e.what());
    }
    const check::Result verdict = check::check_certificate(certificate_text, c.certificate.empty() ? "(hybrid certificate)" : c.certificate);
    summary["check"] = check::to_json({verdict});
    if (verdict.verdict != check::Verdict::valid) {
      summary["certified"] = false;
      if (c.json) print_json(summary);
      remove_stale({c.out, c.certificate});
      throw NegativeAnswer("the checker rejects the hybrid certificate: " + verdict.Summary());
    }
  }
  std::string svg;
  if (scenario) {
    // The same query planned without and with the constraints, each plan simulated in closed
    // loop with the same seeded initial errors and disturbances.
    const lat::Planner planner(lattice);
    std::vector<std::pair<std::string, hy::PlanSimulation>> runs;
    nlohmann::json sims = nlohmann::json::object();
    for (const bool constrained : {false, true}) {
      if (constrained && !pr.certified) break;
      const lat::PlanResult plan = planner.plan(*scenario, constrained ? pr.constraints : options.initial);
      const std::string name = constrained ? "with the constraints" : "without constraints";
      if (!plan.found) {
        sims[constrained ? "constrained" : "unconstrained"] = {{"found", false}, {"reason", plan.reason}};
        continue;
      }
      hy::PlanSimulationOptions so;
      so.runs = c.runs;
      so.seed = c.seed;
      const hy::PlanSimulation s = hy::simulate_plan(lattice, controllers, plan.primitives, so);
      sims[constrained ? "constrained" : "unconstrained"] = {{"found", true}, {"primitives", plan.primitives}, {"cost", plan.cost},
                                                             {"runs", so.runs}, {"diverged", s.diverged}, {"max_error", s.max_error},
                                                             {"final_error_median", s.final_error_median}};
      std::cerr << "prune: " << name << ": plan of " << plan.primitives.size() << " primitives, cost " << plan.cost
                << "; closed loop: max |x~| " << s.max_error << ", median final " << s.final_error_median << ", "
                << s.diverged << " of " << so.runs << " diverged\n";
      runs.emplace_back(name, s);
    }
    summary["simulation"] = sims;
    if (!c.svg.empty() && !runs.empty()) svg = hy::plan_simulation_svg(runs);
  }
  if (pr.certified) {
    // The certificate first: constraints never exist without the proof that was asked for.
    if (!c.certificate.empty()) lat::write_file_atomically(c.certificate, certificate_text);
    lat::write_file_atomically(c.out, hy::constraints_json(pr.constraints, pr.system).dump(1) + "\n");
  } else {
    remove_stale({c.out, c.certificate});  // no constraints from an earlier run survive exit 1
  }
  if (!svg.empty()) lat::write_file_atomically(c.svg, svg);
  summary["seconds"] = {{"transition_maps", seconds_maps}, {"pruning", seconds_pruning}, {"total", since(t0)}};
  if (c.json) {
    print_json(summary);
  } else {
    for (const std::string& line : pr.log) std::cout << line << '\n';
    if (pr.certified) std::cout << "wrote " << c.out << (c.certificate.empty() ? "" : " and " + c.certificate) << '\n';
  }
  if (!pr.certified) throw NegativeAnswer("not certified: " + pr.reason);
  return kOk;
}

}  // namespace

void add_hybrid_commands(CLI::App& app, int& exit_code) {
  auto c = std::make_shared<PruneCommand>();
  CLI::App* prune = app.add_subcommand(
      "prune", "Stability of the lattice + controller hybrid system; constraints for the planner that keep it stable");
  prune->add_option("LATTICE", c->lattice, "lattice JSON from 'lattice build'")->required()->check(CLI::ExistingFile);
  prune->add_option("CERTIFICATE", c->certificates, "controller certificates, one per direction the lattice uses")
      ->required()
      ->check(CLI::ExistingFile);
  prune->add_option("--out", c->out, "primitive constraints JSON to write (the planner's --constraints)")->required();
  prune->add_option("--certificate", c->certificate, "hybrid certificate JSON to write (checked before it is written)");
  prune->add_option("--target-rho", c->target_rho, "certify a decrease rho below this per primitive")
      ->capture_default_str()
      ->check(CLI::Range(1e-6, 1.0));
  prune->add_option("--max-min-dwell", c->max_min_dwell, "largest minimum dwell tried before forbidding successions")
      ->capture_default_str()
      ->check(CLI::Range(0, 100));
  prune->add_option("--cycle-length", c->cycle_length, "longest cycle for the lower bound")->capture_default_str()->check(CLI::Range(1, 6));
  prune->add_option("--linear-solver", c->linear_solver, "Schur complement: automatic, dense or sparse (CHOLMOD)")
      ->capture_default_str()
      ->check(CLI::IsMember({"automatic", "dense", "sparse"}));
  prune->add_flag("--require-coverage", c->require_coverage,
                  "disallow the primitives that lie outside their controller certificate's parameter set");
  prune->add_option("--scenario", c->scenario, "scenario JSON: plan it without and with the constraints and simulate both")
      ->check(CLI::ExistingFile);
  prune->add_option("--svg", c->svg, "with --scenario: the closed-loop error norms along both plans as SVG");
  prune->add_option("--runs", c->runs, "Monte Carlo runs of the simulation")->capture_default_str()->check(CLI::Range(1, 10000));
  prune->add_option("--seed", c->seed, "seed of the simulation")->capture_default_str();
  prune->add_flag("--json", c->json, "machine-readable summary on stdout");
  prune->callback([c, &exit_code] { exit_code = run_prune(*c); });
}

}  // namespace trailercert::cli
