// `trailercert model info | equilibrium | linearize`.
#include <cmath>
#include <complex>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "cli.hpp"
#include "trailercert/models.hpp"

namespace trailercert::cli {

void bad_option(const std::string& option, const std::string& value, const std::string& rule) {
  throw InputError("<command line>", option, value, rule);
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << '\n'; }

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

VehicleGeometry load_with_warnings(const std::string& file) {
  std::vector<std::string> warnings;
  VehicleGeometry v = load_vehicle(file, &warnings);
  for (const auto& w : warnings) std::cerr << "warning: " << w << '\n';
  return v;
}

std::string model_name(const VehicleGeometry& v) {
  const std::size_t n = v.num_trailers();
  if (n == 0) return "kinematic bicycle (2.11)";
  std::string name = "general " + std::to_string(n) + "-trailer (2.14)-(2.17)";
  if (n == 2 && v.hitch_offset(2) == 0.0 && v.hitch_offset(1) != 0.0) {
    name += "; truck with a dolly-steered trailer (2.20)";
  }
  return name;
}

nlohmann::json matrix_rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

std::vector<std::complex<double>> sorted_eigenvalues(const Eigen::MatrixXd& a) {
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  std::vector<std::complex<double>> ev(es.eigenvalues().data(),
                                       es.eigenvalues().data() + es.eigenvalues().size());
  std::sort(ev.begin(), ev.end(), [](auto x, auto y) {
    return x.real() != y.real() ? x.real() < y.real() : x.imag() < y.imag();
  });
  return ev;
}

nlohmann::json eigen_json(const std::vector<std::complex<double>>& ev) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& e : ev) j.push_back({{"re", e.real()}, {"im", e.imag()}});
  return j;
}

std::string eigen_text(const std::vector<std::complex<double>>& ev) {
  std::ostringstream os;
  os << std::setprecision(5);
  for (std::size_t i = 0; i < ev.size(); ++i) {
    if (i) os << ", ";
    os << ev[i].real();
    if (ev[i].imag() != 0.0) os << (ev[i].imag() > 0 ? "+" : "") << ev[i].imag() << "i";
  }
  return os.str();
}

std::string limit_text(double v) {
  if (std::isinf(v)) return "unbounded";
  std::ostringstream os;
  os << std::setprecision(6) << v << " 1/m";
  return os.str();
}

// |beta2| bound from (2.21) that holds for every |kappa| <= kappa_max (M1 != 0).
double truck_hitch_joint_bound(const VehicleGeometry& v) {
  if (v.num_trailers() == 0 || v.hitch_offset(1) == 0.0) return std::numbers::pi / 2;
  return std::atan(1.0 / (std::abs(v.hitch_offset(1)) * v.max_curvature()));
}

int parse_direction(const std::string& text) {
  if (text == "forward") return 1;
  if (text == "backward") return -1;
  bad_option("--direction", text, "must be 'forward' or 'backward'");
}

void require_finite(const std::string& option, double value) {
  if (!std::isfinite(value)) {
    std::ostringstream os;
    os << value;
    bad_option(option, os.str(), "must be a finite number (1/m)");
  }
}

// The equilibrium for kappa, or a negative answer that says why there is none.
CircularEquilibrium admissible_equilibrium(const VehicleGeometry& v, double kappa) {
  const auto eq = circular_equilibrium(v, kappa);
  std::ostringstream why;
  if (!eq) {
    why << "no circular equilibrium for curvature " << kappa << " 1/m: equilibria exist only for |kappa| < "
        << limit_text(equilibrium_existence_limit(v));
    throw NegativeAnswer(why.str());
  }
  const DomainCheck dom = check_domain(v, eq->joints, kappa);
  if (!dom.inside) {
    why << "the circular equilibrium for curvature " << kappa
        << " 1/m lies outside the domain of definition (2.21): " << dom.violated
        << " fails (margin " << dom.margin << "); admissible for |kappa| < "
        << limit_text(equilibrium_curvature_limit(v));
    throw NegativeAnswer(why.str());
  }
  return *eq;
}

nlohmann::json equilibrium_json(const VehicleGeometry& v, const CircularEquilibrium& eq) {
  nlohmann::json j;
  j["curvature"] = eq.kappa;
  const auto names = joint_names(v);
  for (std::size_t k = 0; k < names.size(); ++k) j[names[k]] = eq.joints[k];
  nlohmann::json radii = nlohmann::json::array();
  for (double r : eq.radii) radii.push_back(finite_or_null(r));
  j["radii"] = radii;
  j["last_axle_curvature"] = eq.last_axle_curvature;
  j["within_steering_limit"] = std::abs(eq.kappa) <= v.max_curvature();
  return j;
}

void run_info(const std::string& file, bool json) {
  const VehicleGeometry v = load_with_warnings(file);
  const std::size_t n = v.num_trailers();
  const double existence = equilibrium_existence_limit(v);
  const double admissible = equilibrium_curvature_limit(v);
  const double beta2_bound = truck_hitch_joint_bound(v);
  const NominalPathPoint<double> straight = as_nominal(*circular_equilibrium(v, 0.0));
  const auto fwd = sorted_eigenvalues(linearize_path_error(v, +1, straight).A);
  const auto bwd = sorted_eigenvalues(linearize_path_error(v, -1, straight).A);

  std::vector<std::string> conditions;
  for (const auto& b : joint_names(v)) conditions.push_back("|" + b + "| < pi/2");
  for (std::size_t i = 1; i <= n; ++i) {
    if (v.hitch_offset(i) == 0.0) continue;
    const std::string s = std::to_string(i);
    conditions.push_back("1 + M" + s + " tan(beta" + std::to_string(i + 1) + ") kappa" + s + " > 0");
  }

  if (json) {
    nlohmann::json j;
    j["name"] = v.name;
    j["file"] = file;
    j["model"] = model_name(v);
    j["num_trailers"] = n;
    nlohmann::json state = {"x" + std::to_string(n + 1), "y" + std::to_string(n + 1),
                            "theta" + std::to_string(n + 1)};
    for (auto& b : joint_names(v)) state.push_back(b);
    j["state"] = state;
    j["truck"] = {{"wheelbase", v.truck.wheelbase}, {"hitch_offset", v.truck.hitch_offset},
                  {"max_steering_angle", v.truck.max_steering_angle},
                  {"max_steering_rate", v.truck.max_steering_rate}};
    j["trailers"] = nlohmann::json::array();
    for (const auto& t : v.trailers) {
      j["trailers"].push_back({{"name", t.name}, {"length", t.length}, {"hitch_offset", t.hitch_offset}});
    }
    j["max_curvature"] = v.max_curvature();
    j["equilibrium_existence_limit"] = finite_or_null(existence);
    j["equilibrium_curvature_limit"] = finite_or_null(admissible);
    j["domain_of_definition"] = {{"conditions", conditions},
                                 {"beta2_bound_at_max_curvature", n > 0 ? nlohmann::json(beta2_bound) : nlohmann::json(nullptr)}};
    j["straight_path_eigenvalues"] = {{"forward", eigen_json(fwd)}, {"backward", eigen_json(bwd)}};
    print_json(j);
    return;
  }
  std::cout << std::setprecision(6);
  std::cout << "vehicle      " << v.name << "  (" << file << ")\n"
            << "model        " << model_name(v) << "\n"
            << "truck        L1 = " << v.truck.wheelbase << " m, M1 = " << v.truck.hitch_offset
            << " m, alpha_max = " << v.truck.max_steering_angle << " rad ("
            << v.truck.max_steering_angle * kDeg << " deg), steering rate <= "
            << v.truck.max_steering_rate << " rad/s\n";
  for (std::size_t i = 0; i < n; ++i) {
    std::cout << "trailer " << i + 1 << "    " << v.trailers[i].name << ": L" << i + 2 << " = "
              << v.trailers[i].length << " m, M" << i + 2 << " = " << v.trailers[i].hitch_offset << " m\n";
  }
  std::cout << "steering     kappa_max = tan(alpha_max)/L1 = " << v.max_curvature() << " 1/m\n";
  if (n > 0) {
    std::cout << "equilibria   circular equilibria exist for |kappa| < " << limit_text(existence)
              << ", inside the domain of definition for |kappa| < " << limit_text(admissible) << "\n";
    const double usable = std::min(admissible, v.max_curvature());
    std::cout << "             usable stationary turns: |kappa| < " << limit_text(usable) << " ("
              << (admissible < v.max_curvature() ? "the trailers limit it" : "the steering limits it")
              << ")\n";
  }
  std::cout << "domain       (2.21):";
  if (conditions.empty()) std::cout << " all states (no joints)";
  for (std::size_t k = 0; k < conditions.size(); ++k) std::cout << (k ? ", " : " ") << conditions[k];
  std::cout << "\n";
  if (n > 0 && v.hitch_offset(1) != 0.0) {
    std::cout << "             for every |kappa| <= kappa_max this holds when |beta2| < "
              << beta2_bound << " rad (" << beta2_bound * kDeg << " deg)\n";
  }
  std::cout << "straight-path error model eigenvalues (per metre driven)\n"
            << "             forward:  " << eigen_text(fwd) << "\n"
            << "             backward: " << eigen_text(bwd) << "\n";
}

void run_equilibrium(const std::string& file, double kappa, bool json) {
  require_finite("--curvature", kappa);
  const VehicleGeometry v = load_with_warnings(file);
  const CircularEquilibrium eq = admissible_equilibrium(v, kappa);
  if (json) {
    print_json(equilibrium_json(v, eq));
    return;
  }
  std::cout << std::setprecision(10) << "circular equilibrium for kappa = " << kappa << " 1/m\n";
  const auto names = joint_names(v);
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::cout << "  " << names[k] << " = " << eq.joints[k] << " rad (" << eq.joints[k] * kDeg << " deg)\n";
  }
  std::cout << "  last axle turning radius = " << eq.radii.back() << " m\n";
  if (std::abs(kappa) > v.max_curvature()) {
    std::cout << "  note: |kappa| exceeds the steering limit kappa_max = " << v.max_curvature() << " 1/m\n";
  }
}

void run_linearize(const std::string& file, double kappa, const std::string& direction_text, bool json) {
  require_finite("--curvature", kappa);
  const int direction = parse_direction(direction_text);
  const VehicleGeometry v = load_with_warnings(file);
  const CircularEquilibrium eq = admissible_equilibrium(v, kappa);
  const Linearization lin = linearize_path_error(v, direction, as_nominal(eq));
  const auto ev = sorted_eigenvalues(lin.A);
  if (json) {
    nlohmann::json j = equilibrium_json(v, eq);
    j["direction"] = direction_text;
    j["state"] = error_state_names(v);
    j["input"] = "kappa_error";
    j["A"] = matrix_rows(lin.A);
    j["B"] = matrix_rows(lin.B);
    j["eigenvalues"] = eigen_json(ev);
    print_json(j);
    return;
  }
  const auto names = error_state_names(v);
  std::cout << std::setprecision(6) << "path-following error model about the circular equilibrium path, kappa = "
            << kappa << " 1/m, " << direction_text << "\n  state (";
  for (std::size_t k = 0; k < names.size(); ++k) std::cout << (k ? ", " : "") << names[k] << "~";
  std::cout << "), input kappa~ = kappa - kappa_r; derivatives per metre driven by the truck\n";
  Eigen::IOFormat fmt(6, 0, "  ", "\n", "    [", "]");
  std::cout << "  A =\n" << lin.A.format(fmt) << "\n  B =\n" << lin.B.format(fmt) << "\n"
            << "  eigenvalues of A: " << eigen_text(ev) << "\n";
}

}  // namespace

void add_model_commands(CLI::App& app, int& exit_code) {
  CLI::App* model = app.add_subcommand("model", "Vehicle models: geometry, equilibria, linearization");
  model->require_subcommand(1);

  struct Options {
    std::string file;
    double curvature = 0.0;
    std::string direction = "forward";
    bool json = false;
  };
  auto opts = std::make_shared<Options>();

  CLI::App* info = model->add_subcommand("info", "Geometry, curvature limits and domain of definition");
  info->add_option("vehicle", opts->file, "Vehicle YAML file")->required();
  info->add_flag("--json", opts->json, "Machine-readable output");
  info->callback([opts, &exit_code] { run_info(opts->file, opts->json); exit_code = kOk; });

  CLI::App* eq = model->add_subcommand("equilibrium", "Circular equilibrium joint angles for a curvature");
  eq->add_option("vehicle", opts->file, "Vehicle YAML file")->required();
  eq->add_option("--curvature", opts->curvature, "Truck curvature kappa [1/m]")->required();
  eq->add_flag("--json", opts->json, "Machine-readable output (keys beta2, beta3, ...)");
  eq->callback([opts, &exit_code] { run_equilibrium(opts->file, opts->curvature, opts->json); exit_code = kOk; });

  CLI::App* lin = model->add_subcommand("linearize", "Linearized path-following error model about a circular path");
  lin->add_option("vehicle", opts->file, "Vehicle YAML file")->required();
  lin->add_option("--curvature", opts->curvature, "Truck curvature kappa of the nominal path [1/m]")->required();
  lin->add_option("--direction", opts->direction, "forward or backward")->required();
  lin->add_flag("--json", opts->json, "Machine-readable output (keys A, B, state, input, ...)");
  lin->callback([opts, &exit_code] {
    run_linearize(opts->file, opts->curvature, opts->direction, opts->json);
    exit_code = kOk;
  });
}

}  // namespace trailercert::cli
