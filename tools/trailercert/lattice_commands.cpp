// `trailercert lattice build | plan`: motion primitives by optimal control, and A* over them.
// Exit codes: 0 ok, 1 an OCP failed (build) or no plan exists (plan), 2 bad input.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <numeric>

#include "cli.hpp"
#include "trailercert/lattices.hpp"
#include "trailercert/models.hpp"

namespace trailercert::cli {
namespace {

namespace lat = trailercert::lattice;

struct BuildCommand {
  std::string vehicle, spec, out, cache, svg, nav2;
  bool json = false, allow_failures = false, verbose = false;
};

int run_build(const BuildCommand& c) {
  std::vector<std::string> warnings;
  const VehicleGeometry vehicle = load_vehicle(c.vehicle, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << '\n';
  lat::LatticeSpec spec = lat::load_spec(c.spec);
  lat::validate_spec(spec, vehicle, c.spec);
  if (spec.name.empty()) spec.name = c.spec;
  lat::BuildOptions options;
  if (!c.cache.empty()) options.cache_dir = c.cache;
  options.progress = [](const std::string& line) { std::cerr << "lattice: " << line << '\n'; };
  options.print_level = c.verbose ? 5 : 0;
  lat::BuildReport report;
  const lat::Lattice lattice = lat::build_lattice(vehicle, spec, options, &report);
  for (const auto& f : report.failures) {
    std::cerr << "lattice: OCP failed: heading " << f.maneuver.start_heading << " -> " << f.maneuver.end_heading
              << ": Ipopt " << f.status << '\n';
  }
  const int iterations = std::accumulate(report.iterations.begin(), report.iterations.end(), 0);
  const int max_iterations = report.iterations.empty() ? 0 : *std::max_element(report.iterations.begin(), report.iterations.end());
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& f : report.failures) {
    failures.push_back({{"from", f.maneuver.start_heading}, {"to", f.maneuver.end_heading}, {"status", f.status}});
  }
  const bool failed = !report.failures.empty();
  if (!failed || c.allow_failures) {
    // Every output is made before any is written: an export that cannot be made writes nothing.
    const std::string nav2 = c.nav2.empty() ? std::string() : lat::lattice_to_nav2_json(lattice);
    lat::write_file_atomically(c.out, lat::lattice_to_json(lattice));
    if (!c.svg.empty()) lat::write_file_atomically(c.svg, lat::primitives_to_svg(lattice));
    if (!c.nav2.empty()) lat::write_file_atomically(c.nav2, nav2);
  }
  if (c.json) {
    print_json({{"lattice", (!failed || c.allow_failures) ? nlohmann::json(c.out) : nlohmann::json(nullptr)},
                {"primitives", lattice.primitives.size()},
                {"forward", std::count_if(lattice.primitives.begin(), lattice.primitives.end(), [](const auto& p) { return p.direction > 0; })},
                {"maneuvers_solved", report.maneuvers},
                {"symmetric_duplicates", report.symmetric_duplicates},
                {"ipopt_runs", report.iterations.size()},
                {"ipopt_iterations_total", iterations},
                {"ipopt_iterations_max", max_iterations},
                {"cache_hits", report.cache_hits},
                {"failures", failures},
                {"before_reduction", report.before_reduction},
                {"removed_by_reduction", report.removed_by_reduction},
                {"max_endpoint_error", report.max_endpoint_error},
                {"seconds_solving", report.seconds_solving},
                {"seconds", report.seconds_total}});
  } else {
    std::cout << "lattice: " << lattice.primitives.size() << " primitives (" << report.before_reduction << " before reduction), "
              << report.maneuvers << " maneuvers solved (" << report.iterations.size() << " Ipopt runs, " << iterations
              << " iterations, " << report.cache_hits << " cache hits), " << report.failures.size() << " failed; max endpoint error "
              << report.max_endpoint_error << "; " << report.seconds_total << " s\n";
    if (!failed || c.allow_failures) std::cout << "  wrote " << c.out << '\n';
  }
  if (failed) throw NegativeAnswer(std::to_string(report.failures.size()) + " OCP(s) failed" +
                                   (c.allow_failures ? " (lattice written without them)" : "; no lattice written (--allow-failures writes it)"));
  return kOk;
}

struct PlanCommand {
  std::string lattice, scenario, constraints, out, svg;
  bool json = false, dijkstra = false;
  int heuristic_radius = lat::PlanOptions{}.heuristic_radius;
};

int run_plan(const PlanCommand& c) {
  const lat::Lattice lattice = lat::load_lattice(c.lattice);
  const lat::Scenario scenario = lat::load_scenario(c.scenario);
  lat::Constraints constraints;
  if (!c.constraints.empty()) constraints = lat::load_constraints(c.constraints, lattice);
  lat::PlanOptions options;
  options.use_heuristic = !c.dijkstra;
  options.heuristic_radius = c.heuristic_radius;
  const lat::Planner planner(lattice, options);
  const lat::PlanResult r = planner.plan(scenario, constraints);
  if (!r.found) {
    std::error_code ignored;
    std::filesystem::remove(c.out, ignored);  // no stale plan survives a failed query
    if (c.json) print_json({{"found", false}, {"reason", r.reason}, {"expansions", r.expansions}, {"seconds", r.seconds}});
    throw NegativeAnswer("no plan: " + r.reason);
  }
  lat::write_file_atomically(c.out, lat::plan_to_json(lattice, scenario, r));
  if (!c.svg.empty()) lat::write_file_atomically(c.svg, lat::plan_to_svg(lattice, scenario, r));
  int changes = 0;
  for (std::size_t i = 1; i < r.primitives.size(); ++i) {
    changes += lattice.primitives[static_cast<std::size_t>(r.primitives[i])].direction !=
               lattice.primitives[static_cast<std::size_t>(r.primitives[i - 1])].direction;
  }
  if (c.json) {
    print_json({{"found", true}, {"plan", c.out}, {"cost", r.cost}, {"primitives", r.primitives},
                {"direction_changes", changes}, {"expansions", r.expansions}, {"seconds", r.seconds},
                {"cpu_seconds", r.cpu_seconds}, {"seconds_heuristic_table", r.seconds_heuristic}});
  } else {
    std::cout << "plan: " << r.primitives.size() << " primitives, cost " << r.cost << ", " << changes
              << " direction changes, " << r.expansions << " expansions, " << r.seconds * 1e3 << " ms (table "
              << r.seconds_heuristic * 1e3 << " ms)\n  wrote " << c.out << (c.svg.empty() ? "" : " and " + c.svg) << '\n';
  }
  return kOk;
}

}  // namespace

void add_lattice_commands(CLI::App& app, int& exit_code) {
  CLI::App* lattice = app.add_subcommand("lattice", "State lattice: motion primitives by optimal control, A* planning");
  lattice->require_subcommand(1);

  auto b = std::make_shared<BuildCommand>();
  CLI::App* build = lattice->add_subcommand("build", "Solve the motion-primitive OCPs of a lattice specification (Ipopt)");
  build->add_option("VEHICLE", b->vehicle, "vehicle YAML file")->required()->check(CLI::ExistingFile);
  build->add_option("SPEC", b->spec, "lattice specification YAML file")->required()->check(CLI::ExistingFile);
  build->add_option("--out", b->out, "lattice JSON to write")->required();
  build->add_option("--cache", b->cache, "cache directory of solved OCPs (a hit skips Ipopt)");
  build->add_option("--svg", b->svg, "also draw the primitives from one octant of start headings");
  build->add_option("--nav2", b->nav2, "also export the forward primitives as Nav2 lattice JSON (straight vertex states only)");
  build->add_flag("--allow-failures", b->allow_failures, "write the lattice even if some OCPs failed (still exit 1)");
  build->add_flag("--verbose", b->verbose, "Ipopt's iteration log");
  build->add_flag("--json", b->json, "machine-readable summary on stdout");
  build->callback([b, &exit_code] { exit_code = run_build(*b); });

  auto p = std::make_shared<PlanCommand>();
  CLI::App* plan = lattice->add_subcommand("plan", "A* over a lattice for a scenario (start, goal, obstacles)");
  plan->add_option("LATTICE", p->lattice, "lattice JSON from 'lattice build'")->required()->check(CLI::ExistingFile);
  plan->add_option("SCENARIO", p->scenario, "scenario JSON")->required()->check(CLI::ExistingFile);
  plan->add_option("--constraints", p->constraints, "primitive constraints JSON (allowed_primitives, forbidden_successions, min_dwell)")
      ->check(CLI::ExistingFile);
  plan->add_option("--out", p->out, "plan JSON to write")->required();
  plan->add_option("--svg", p->svg, "SVG drawing of the plan with the bodies along it");
  plan->add_option("--heuristic-radius", p->heuristic_radius, "radius of the free-space heuristic table [cells]")
      ->capture_default_str()
      ->check(CLI::Range(1, 200));
  plan->add_flag("--dijkstra", p->dijkstra, "no heuristic (exhaustive Dijkstra; for comparison)");
  plan->add_flag("--json", p->json, "machine-readable summary on stdout");
  plan->callback([p, &exit_code] { exit_code = run_plan(*p); });
}

}  // namespace trailercert::cli
