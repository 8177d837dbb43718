// Reading controller certificates, building the lattice's switched system, and the JSON documents
// the hybrid analysis writes (constraints, hybrid certificate).
#include <cstdio>
#include <cstdlib>
#include <limits>

#include <Eigen/Eigenvalues>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "trailercert/certificate_format.hpp"
#include "trailercert/check.hpp"
#include "trailercert/hybrid.hpp"

namespace trailercert::hybrid {

using nlohmann::json;

std::string fingerprint(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "(file)", path, "must be a readable file");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

// An exact number of the certificate format (hex float or p/q), to the nearest double; the
// checker has already accepted the file, so the text is well formed.
double number(const json& j, const std::string& source, const std::string& field) {
  if (!j.is_string()) throw InputError(source, field, j.dump(), "must be an exact number (a string)");
  const std::string s = j.get<std::string>();
  const std::size_t slash = s.find('/');
  char* end = nullptr;
  if (slash == std::string::npos) return std::strtod(s.c_str(), &end);
  const double p = std::strtod(s.substr(0, slash).c_str(), &end);
  const double q = std::strtod(s.substr(slash + 1).c_str(), &end);
  return p / q;
}

Eigen::MatrixXd matrix(const json& rows, const std::string& source, const std::string& field) {
  const Eigen::Index r = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index c = r > 0 ? static_cast<Eigen::Index>(rows[0].size()) : 0;
  Eigen::MatrixXd M(r, c);
  for (Eigen::Index i = 0; i < r; ++i) {
    for (Eigen::Index k = 0; k < c; ++k) {
      M(i, k) = number(rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)], source,
                       field + "[" + std::to_string(i) + "][" + std::to_string(k) + "]");
    }
  }
  return M;
}

json hex_matrix(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index k = 0; k < M.cols(); ++k) row.push_back(certificate::hex_float(M(i, k)));
    rows.push_back(row);
  }
  return rows;
}

json vehicle_json(const VehicleGeometry& v) {
  json trailers = json::array();
  for (const auto& t : v.trailers) {
    trailers.push_back({{"name", t.name}, {"length", certificate::hex_float(t.length)}, {"hitch_offset", certificate::hex_float(t.hitch_offset)}});
  }
  return {{"name", v.name},
          {"truck", {{"wheelbase", certificate::hex_float(v.truck.wheelbase)},
                     {"hitch_offset", certificate::hex_float(v.truck.hitch_offset)},
                     {"max_steering_angle", certificate::hex_float(v.truck.max_steering_angle)},
                     {"max_steering_rate", certificate::hex_float(v.truck.max_steering_rate)}}},
          {"trailers", trailers}};
}

}  // namespace

ControllerCertificate read_controller_certificate(const std::string& path) {
  const std::string text = slurp(path);
  const check::Result verdict = check::check_certificate(text, path);
  if (verdict.verdict == check::Verdict::valid && verdict.direction == "hybrid") {
    throw InputError(path, "format", "trailercert-hybrid-certificate", "must be a controller certificate (trailercert-certificate)");
  }
  if (verdict.verdict != check::Verdict::valid) {
    throw InputError(path, verdict.claim.empty() ? "(certificate)" : verdict.claim, verdict.where,
                     std::string("must be a valid certificate; the checker says ") + check::to_string(verdict.verdict) + ": " + verdict.detail);
  }
  const json doc = certificate::parse_strict(text);
  ControllerCertificate c;
  c.source = path;
  c.fingerprint = fingerprint(text);
  const json& v = doc.at("vehicle");
  c.vehicle.name = v.value("name", "");
  const json& truck = v.at("truck");
  c.vehicle.truck = {number(truck.at("wheelbase"), path, "vehicle.truck.wheelbase"),
                     number(truck.at("hitch_offset"), path, "vehicle.truck.hitch_offset"),
                     number(truck.at("max_steering_angle"), path, "vehicle.truck.max_steering_angle"),
                     number(truck.at("max_steering_rate"), path, "vehicle.truck.max_steering_rate")};
  for (const json& t : v.at("trailers")) {
    c.vehicle.trailers.push_back({t.value("name", ""), number(t.at("length"), path, "vehicle.trailers[].length"),
                                  number(t.at("hitch_offset"), path, "vehicle.trailers[].hitch_offset")});
  }
  c.direction = doc.at("direction").get<std::string>() == "forward" ? 1 : -1;
  c.K = matrix(doc.at("controller").at("K"), path, "controller.K");
  c.P = matrix(doc.at("lyapunov").at("P"), path, "lyapunov.P");
  c.decay_rate = number(doc.at("decay_rate"), path, "decay_rate");
  const json& ps = doc.at("parameter_set");
  c.set.direction = c.direction;
  c.set.max_curvature = number(ps.at("max_curvature"), path, "parameter_set.max_curvature");
  for (const json& b : ps.at("joint_band")) c.set.joint_band.push_back(number(b, path, "parameter_set.joint_band[]"));
  for (const json& b : ps.at("slope_bound")) c.set.slope_bound.push_back(number(b, path, "parameter_set.slope_bound[]"));
  return c;
}

SwitchedSystem lattice_switched_system(const lattice::Lattice& lattice,
                                       const std::vector<ControllerCertificate>& controllers,
                                       const TransitionOptions& options,
                                       const std::function<void(const std::string&)>& progress) {
  const int states = static_cast<int>(lattice.spec.vertex_curvatures.size());
  std::map<int, const ControllerCertificate*> by_direction;
  for (const ControllerCertificate& c : controllers) {
    if (!same_kinematics(c.vehicle, lattice.vehicle)) {
      throw InputError(c.source, "vehicle", c.vehicle.name,
                       "must be the lattice's vehicle (\"" + lattice.vehicle.name + "\"): the geometries differ");
    }
    if (by_direction.count(c.direction)) {
      throw InputError(c.source, "direction", c.direction > 0 ? "forward" : "backward", "must not repeat: one certificate per direction");
    }
    by_direction[c.direction] = &c;
  }
  SwitchedSystem sys;
  sys.states = static_cast<int>(lattice.vehicle.num_trailers() + 2);
  std::map<std::array<int, 3>, int> class_of;  // (direction, end heading, end state)
  std::size_t done = 0;
  for (const lattice::Primitive& p : lattice.primitives) {
    const auto it = by_direction.find(p.direction);
    if (it == by_direction.end()) {
      throw InputError("(certificates)", "direction", p.direction > 0 ? "forward" : "backward",
                       "needs a certificate: the lattice has " + std::string(p.direction > 0 ? "forward" : "backward") +
                           " primitives (e.g. " + std::to_string(p.id) + ")");
    }
    Mode m;
    m.id = p.id;
    m.direction = p.direction;
    m.start_vertex = p.start.heading * states + p.start.state;
    m.end_vertex = p.end.heading * states + p.end.state;
    m.length = p.length;
    const std::array<int, 3> key{p.direction, p.end.heading, p.end.state};
    const auto [cit, inserted] = class_of.try_emplace(key, static_cast<int>(sys.class_names.size()));
    if (inserted) {
      sys.class_names.push_back(std::string(p.direction > 0 ? "forward" : "backward") + " into heading " +
                                std::to_string(p.end.heading) + ", state " + std::to_string(p.end.state));
    }
    m.lyapunov_class = cit->second;
    double estimate = 0.0;
    m.Phi = transition_map(lattice.vehicle, p, it->second->K, options, &estimate);
    // RK4 at 2h has about 16 times the error at h: the finer map's error is about estimate / 15;
    // the radius keeps a factor of 10 above that, and never below 1e-12 of the map's size.
    m.radius = std::max(10.0 * estimate / 15.0, 1e-12 * std::max(1.0, m.Phi.cwiseAbs().maxCoeff()));
    sys.modes.push_back(std::move(m));
    if (progress && (++done % 64 == 0 || done == lattice.primitives.size())) {
      progress("transition maps: " + std::to_string(done) + " / " + std::to_string(lattice.primitives.size()));
    }
  }
  return sys;
}

json constraints_json(const Constraints& constraints, const SwitchedSystem& sys) {
  json j;
  j["format"] = "trailercert-constraints";
  j["version"] = 1;
  json allowed_ids = json::array();
  for (const Mode& m : sys.modes) {
    if (allowed(constraints, m.id)) allowed_ids.push_back(m.id);
  }
  j["allowed_primitives"] = allowed_ids;
  json f = json::array();
  for (const auto& p : constraints.forbidden) f.push_back({p[0], p[1]});
  j["forbidden_successions"] = f;
  j["min_dwell"] = constraints.min_dwell;
  return j;
}

}  // namespace trailercert::hybrid

namespace trailercert::hybrid {

json hybrid_certificate_json(const Pruning& pruning, const VehicleGeometry& vehicle,
                             const std::vector<ControllerCertificate>& controllers, const std::string& lattice_source,
                             const std::string& lattice_fingerprint, const std::string& tool_version) {
  if (!pruning.certified) throw std::runtime_error("hybrid_certificate_json: the pruning did not certify the system");
  const SwitchedSystem& sys = pruning.system;
  const Graph g = succession_graph(sys, pruning.constraints);
  const LyapunovResult& L = pruning.certificate;
  if (L.P.size() != g.nodes.size()) throw std::runtime_error("hybrid_certificate_json: one P per graph node expected");
  const double rho = L.rho;
  double min_P = std::numeric_limits<double>::infinity();
  for (const Eigen::MatrixXd& P : L.P) min_P = std::min(min_P, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues()(0));
  const double min_edge = edge_slack(sys, g, L.P, rho).slack;
  if (!(min_P > 0.0) || !(min_edge > 0.0)) {
    throw std::runtime_error("hybrid_certificate_json: no positive margin (P: " + std::to_string(min_P) + ", edges: " + std::to_string(min_edge) + ")");
  }
  json doc;
  doc["format"] = "trailercert-hybrid-certificate";
  doc["format_version"] = 1;
  doc["tool"] = {{"name", "trailercert"}, {"version", tool_version}};
  doc["vehicle"] = vehicle_json(vehicle);
  doc["lattice"] = {{"source", lattice_source}, {"fingerprint", lattice_fingerprint}, {"primitives", sys.modes.size()}};
  json cs = json::array();
  for (const ControllerCertificate& c : controllers) {
    cs.push_back({{"direction", c.direction > 0 ? "forward" : "backward"}, {"source", c.source}, {"fingerprint", c.fingerprint},
                  {"K", hex_matrix(c.K)}});
  }
  doc["controllers"] = cs;
  doc["states"] = sys.states;
  json modes = json::array();
  for (const Mode& m : sys.modes) {
    modes.push_back({{"id", m.id},
                     {"direction", m.direction > 0 ? "forward" : "backward"},
                     {"start_vertex", m.start_vertex},
                     {"end_vertex", m.end_vertex},
                     {"class", m.lyapunov_class},
                     {"length", certificate::hex_float(m.length)},
                     {"Phi", hex_matrix(m.Phi)},
                     {"radius", certificate::hex_float(m.radius)}});
  }
  doc["modes"] = modes;
  doc["classes"] = sys.class_names;
  json cons = constraints_json(pruning.constraints, sys);
  cons.erase("format");
  cons.erase("version");
  doc["constraints"] = cons;
  json nodes = json::array();
  for (std::size_t q = 0; q < g.nodes.size(); ++q) {
    nodes.push_back({{"class", g.nodes[q].lyapunov_class}, {"run", g.nodes[q].run}, {"P", hex_matrix(L.P[q])}});
  }
  doc["lyapunov"] = {{"rho", certificate::hex_float(rho)},
                     {"margin_P", certificate::hex_float(0.5 * min_P)},
                     {"margin_edges", certificate::hex_float(0.5 * min_edge)},
                     {"nodes", nodes}};
  const StabilityAnalysis& a = pruning.after;
  json cycle = json::array();
  for (int m : a.lower.modes) cycle.push_back(sys.modes[static_cast<std::size_t>(m)].id);
  doc["analysis"] = {{"edges", g.edges.size()},
                     {"nodes", g.nodes.size()},
                     {"lower_bound", a.lower.rho},
                     {"lower_bound_cycle", cycle},
                     {"graph_rho", a.graph.rho},
                     {"graph_rho_note", "the smallest rho the bisection found feasible; the claims use lyapunov.rho"},
                     {"unconstrained_lower_bound", pruning.before.lower.rho},
                     {"unconstrained_graph_feasible", pruning.before.graph.feasible},
                     {"unconstrained_graph_rho", pruning.before.graph.rho},
                     {"unconstrained_common_feasible", pruning.before.common.feasible},
                     {"unconstrained_common_rho", pruning.before.common.rho},
                     {"log", pruning.log}};
  return doc;
}

}  // namespace trailercert::hybrid
