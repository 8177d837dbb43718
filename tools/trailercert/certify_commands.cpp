// `trailercert certify VEHICLE.yaml`: prove the LDI, synthesize K and P, simulate, write
// DIR/certificate.json (only after the independent checker accepted it) and DIR/report.html.
// Exit 0 certified, 1 not certified (no certificate is written), 2 bad input.
#include <algorithm>
#include <filesystem>
#include <iostream>

#include "cli.hpp"
#include "trailercert/certify.hpp"
#include "trailercert/hybrid.hpp"
#include "trailercert/models.hpp"
#include "trailercert/report.hpp"

namespace trailercert::cli {
namespace {

struct CertifyCommand {
  std::string file;
  std::string direction = "backward";
  std::string out = "trailercert-out";
  std::string lattice;           // cover this lattice's primitives of the direction
  double lattice_margin = 0.02;  // relative widening of the lattice's proved extent
  bool explicit_set = false;     // --max-curvature / --joint-band / --slope-bound given
  bool json = false;
  CertifyOptions options;
};

int run_certify(CertifyCommand& c) {
  if (c.direction != "forward" && c.direction != "backward") bad_option("--direction", c.direction, "must be 'forward' or 'backward'");
  c.options.direction = c.direction == "forward" ? 1 : -1;
  std::string why;
  if (!c.options.IsValid(&why)) bad_option("certify options", "", why);
  std::vector<std::string> warnings;
  const VehicleGeometry vehicle = load_vehicle(c.file, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << '\n';
  nlohmann::json lattice_json;
  std::vector<hybrid::Outside> outside;
  if (!c.lattice.empty()) {
    // The set that covers every path the planner can make of this direction (docs/hybrid.md,
    // "Certify against a lattice"), unless the user fixed the set: then the primitives it does
    // not cover are listed (and `prune` disallows them).
    const lattice::Lattice lat = lattice::load_lattice(c.lattice);
    if (!same_kinematics(lat.vehicle, vehicle)) {
      throw InputError(c.lattice, "vehicle", lat.vehicle.name, "must be the certified vehicle (" + vehicle.name + ")");
    }
    std::vector<hybrid::PrimitiveExtent> extents;
    const ParameterSet covering = hybrid::lattice_parameter_set(lat, c.options.direction, c.lattice_margin, &extents);
    const auto representable = std::count_if(extents.begin(), extents.end(), [](const auto& e) { return e.representable; });
    if (!c.explicit_set) {
      if (representable == 0) {
        throw NegativeAnswer("not certified: no " + c.direction + " primitive of " + c.lattice +
                             " stays below the equilibrium curvature limit, so no parameter set of this kind contains one");
      }
      try {
        validate_parameter_set(vehicle, covering, c.lattice);
      } catch (const InputError& e) {
        throw NegativeAnswer(std::string("not certified: the lattice's primitives span no valid parameter set: ") + e.what());
      }
      c.options.set = covering;
    }
    const ParameterSet used = c.options.parameter_set(vehicle);
    outside = hybrid::primitives_outside(lat, used);
    nlohmann::json out = nlohmann::json::array();
    for (const auto& o : outside) out.push_back({{"primitive", o.primitive}, {"parameters", o.parameters}});
    lattice_json = {{"lattice", c.lattice}, {"primitives", extents.size()}, {"outside", out},
                    {"covering_set", {{"max_curvature", covering.max_curvature}, {"joint_band", covering.joint_band},
                                      {"slope_bound", covering.slope_bound}}}};
    std::cerr << "certify: the lattice's " << extents.size() << " " << c.direction << " primitives span |kappa_r| <= "
              << covering.max_curvature << ", joint bands " << nlohmann::json(covering.joint_band).dump() << " rad, slopes "
              << nlohmann::json(covering.slope_bound).dump() << " rad/m (proved between samples, widened by "
              << c.lattice_margin * 100 << " %)\n";
    if (!outside.empty()) {
      std::cerr << "certify: " << outside.size() << " primitives lie outside the certified set:";
      for (const auto& o : outside) std::cerr << ' ' << o.primitive;
      std::cerr << '\n';
    }
  }
  const ParameterSet set = c.options.parameter_set(vehicle);
  validate_parameter_set(vehicle, set, "<command line>");

  std::cerr << "certify: " << vehicle.name << ", " << c.direction << ", |kappa_r| <= " << set.max_curvature
            << " 1/m: proving the LDI, LQ, LMI synthesis, simulation ...\n";
  const CertifyResult r = certify(vehicle, c.options);
  std::cerr << r.ldi.Report();
  std::cerr << "timings [s]: global optimization " << r.seconds.optimization << ", interval proof "
            << r.seconds.interval_proof << ", LQ " << r.seconds.lq << ", SDP " << r.seconds.sdp << ", simulation "
            << r.seconds.simulation << ", check " << r.seconds.check << ", total " << r.seconds.total << '\n';
  const std::filesystem::path stale = std::filesystem::path(c.out) / "certificate.json";
  if (!r.certified) {
    // No certificate may survive a run that did not certify (e.g. from an earlier run in DIR).
    std::error_code ignored;
    std::filesystem::remove(stale, ignored);
    if (c.json) print_json({{"certified", false}, {"reason", r.reason}, {"lattice", lattice_json}});
    throw NegativeAnswer("not certified: " + r.reason);
  }
  std::filesystem::create_directories(c.out);
  const std::string certificate = (std::filesystem::path(c.out) / "certificate.json").string();
  const std::string html = (std::filesystem::path(c.out) / "report.html").string();
  write_report(r, html);  // the certificate last: it exists only if everything before succeeded
  report::write_file_atomically(certificate, r.certificate);  // the text the checker accepted
  if (c.json) {
    print_json({{"certified", true},
                {"checked", true},
                {"certificate", certificate},
                {"report", html},
                {"decay_rate", r.decay_rate},
                {"vertices", r.ldi.vertices.size()},
                {"varying_entries", r.ldi.varying().size()},
                {"proof_boxes", r.ldi.proof.leaves.size()},
                {"K", std::vector<double>(r.K.data(), r.K.data() + r.K.size())},
                {"closed_loop", r.run.distance.empty() ? "not simulated" : sim::to_string(r.run.end)},
                {"monte_carlo", {{"runs", r.monte_carlo.runs}, {"V_grew", r.monte_carlo.V_grew},
                                 {"left_domain", r.monte_carlo.left_domain}}},
                {"seconds", r.seconds.total},
                {"lattice", lattice_json},
                {"timings", {{"global_optimization", r.seconds.optimization}, {"interval_proof", r.seconds.interval_proof},
                             {"lq", r.seconds.lq}, {"sdp", r.seconds.sdp}, {"margins", r.seconds.margins},
                             {"simulation", r.seconds.simulation}, {"check", r.seconds.check}}}});
  } else {
    std::cout << "certified and checked: " << vehicle.name << " " << c.direction << ", decay rate " << r.decay_rate
              << ", " << r.ldi.vertices.size() << " LDI vertices\n  K = " << r.K << "\n  closed loop on the figure eight: "
              << (r.run.distance.empty() ? "not simulated" : sim::to_string(r.run.end)) << "; Monte Carlo "
              << r.monte_carlo.runs << " runs, V grew in " << r.monte_carlo.V_grew << ", left the domain in "
              << r.monte_carlo.left_domain << "\n  wrote " << certificate << " and " << html << '\n';
  }
  return kOk;
}

}  // namespace

void add_certify_commands(CLI::App& app, int& exit_code) {
  auto command = std::make_shared<CertifyCommand>();
  CLI::App* sub = app.add_subcommand("certify", "Certify a path-following controller for a vehicle (LDI, LQ, LMI, simulation)");
  sub->add_option("VEHICLE", command->file, "vehicle YAML file")->required()->check(CLI::ExistingFile);
  sub->add_option("--direction", command->direction, "backward (default) or forward");
  CLI::Option* kappa = sub->add_option("--max-curvature", command->options.max_curvature,
                  "bound on the nominal truck curvature [1/m] (default 0.8 min(kappa_max, equilibrium limit))")
      ->check(CLI::NonNegativeNumber);
  CLI::Option* band = sub->add_option("--joint-band", command->options.joint_band, "nominal joint angles within this of the equilibrium [rad]")
      ->capture_default_str();
  CLI::Option* slope = sub->add_option("--slope-bound", command->options.slope_bound, "bound on d beta_r / ds [rad/m]")->capture_default_str();
  sub->add_option("--lattice", command->lattice,
                  "cover every primitive of this lattice (its proved extent sets the parameter set unless the three options above fix it)")
      ->check(CLI::ExistingFile);
  sub->add_option("--lattice-margin", command->lattice_margin, "relative widening of the lattice's extent")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  sub->add_option("--decay-rate", command->options.decay_rate, "decay rate eps of V [1/m]")->capture_default_str();
  sub->add_option("--monte-carlo", command->options.monte_carlo_runs, "Monte Carlo runs")->capture_default_str();
  sub->add_option("--seed", command->options.seed, "seed of the Monte Carlo runs")->capture_default_str();
  sub->add_flag("--no-simulate", [command](std::int64_t) { command->options.simulate = false; }, "skip simulation");
  sub->add_option("--out", command->out, "output directory")->capture_default_str();
  sub->add_flag("--json", command->json, "machine-readable summary on stdout");
  sub->callback([command, kappa, band, slope, &exit_code] {
    command->explicit_set = kappa->count() + band->count() + slope->count() > 0;
    exit_code = run_certify(*command);
  });
}

}  // namespace trailercert::cli
