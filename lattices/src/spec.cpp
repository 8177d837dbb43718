// The lattice specification (YAML): parsing with field-naming errors, and the rules.
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "trailercert/lattices.hpp"
#include "trailercert/models/equilibrium.hpp"
#include "trailercert/models/kinematics.hpp"

namespace trailercert::lattice {
namespace {

std::string text_of(const YAML::Node& node) {
  if (!node) return "(missing)";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << node;
  return e.c_str();
}

struct Reader {
  std::string source;

  [[noreturn]] void fail(const std::string& field, const YAML::Node& node, const std::string& rule) const {
    throw InputError(source, field, text_of(node), rule);
  }
  double number(const YAML::Node& node, const std::string& field) const {
    if (!node || !node.IsScalar()) fail(field, node, "must be a number");
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(field, node, "must be a number");
    }
    if (!std::isfinite(v)) fail(field, node, "must be finite");
    return v;
  }
  int integer(const YAML::Node& node, const std::string& field) const {
    const double v = number(node, field);
    if (v != std::round(v) || std::abs(v) > 1e6) fail(field, node, "must be an integer");
    return static_cast<int>(v);
  }
  double optional_number(const YAML::Node& map, const char* key, const std::string& prefix, double fallback) const {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    return number(n, prefix + key);
  }
  // A misspelt key would silently fall back to a default: unknown keys are errors.
  void only_keys(const YAML::Node& map, const std::string& prefix, std::initializer_list<const char*> keys) const {
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      bool known = false;
      std::string list;
      for (const char* allowed : keys) {
        known = known || k == allowed;
        list += std::string(list.empty() ? "" : ", ") + allowed;
      }
      if (!known) throw InputError(source, prefix + k, text_of(kv.second), "unknown key (known: " + list + ")");
    }
  }
  std::array<int, 2> pair(const YAML::Node& node, const std::string& field) const {
    if (!node || !node.IsSequence() || node.size() != 2) fail(field, node, "must be a list of two integers");
    return {integer(node[0], field + "[0]"), integer(node[1], field + "[1]")};
  }
};

}  // namespace

double LatticeSpec::heading_angle(int k) const {
  const auto& h = headings.at(static_cast<std::size_t>(k));
  return std::atan2(static_cast<double>(h[1]), static_cast<double>(h[0]));
}

LatticeSpec parse_spec(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, "(document)", "", std::string("must be valid YAML: ") + e.what());
  }
  const Reader r{source};
  if (!root.IsMap()) r.fail("(document)", root, "must be a mapping");
  r.only_keys(root, "", {"name", "resolution", "headings", "vertex_curvatures", "backward", "bounds", "cost", "intervals",
                         "validation_tolerance", "reduction_factor", "bodies", "maneuvers"});
  LatticeSpec s;
  if (root["name"]) s.name = root["name"].as<std::string>();
  s.resolution = r.number(root["resolution"], "resolution");
  if (s.resolution <= 0) r.fail("resolution", root["resolution"], "must be > 0");

  const YAML::Node hs = root["headings"];
  if (!hs || !hs.IsSequence() || hs.size() < 4 || hs.size() % 4 != 0) {
    r.fail("headings", hs, "must be a list of integer pairs whose length is a multiple of 4");
  }
  for (std::size_t i = 0; i < hs.size(); ++i) {
    const auto p = r.pair(hs[i], "headings[" + std::to_string(i) + "]");
    if (p[0] == 0 && p[1] == 0) r.fail("headings[" + std::to_string(i) + "]", hs[i], "must not be [0, 0]");
    s.headings.push_back(p);
  }
  // Sorted counter-clockwise from angle 0, and closed under rotation by 90 degrees and the
  // mirror y -> -y: the symmetries that let one heading per class be solved.
  std::set<std::pair<int, int>> dirs;
  for (std::size_t i = 0; i < s.headings.size(); ++i) {
    const auto& h = s.headings[i];
    double a = std::atan2(static_cast<double>(h[1]), static_cast<double>(h[0]));
    if (a < 0) a += 2 * std::numbers::pi;
    if (i == 0 && a != 0.0) r.fail("headings[0]", hs[0], "must point along +x (angle 0)");
    if (i > 0) {
      const auto& g = s.headings[i - 1];
      double b = std::atan2(static_cast<double>(g[1]), static_cast<double>(g[0]));
      if (b < 0) b += 2 * std::numbers::pi;
      if (!(a > b)) r.fail("headings[" + std::to_string(i) + "]", hs[i], "headings must be sorted by increasing angle in [0, 2 pi) and distinct");
    }
    dirs.insert({h[0], h[1]});
  }
  for (std::size_t i = 0; i < s.headings.size(); ++i) {
    const auto& h = s.headings[i];
    if (!dirs.count({-h[1], h[0]}) || !dirs.count({h[0], -h[1]})) {
      r.fail("headings[" + std::to_string(i) + "]", hs[i], "the set must be closed under rotation by 90 degrees and mirroring (a, b) -> (a, -b)");
    }
  }

  if (const YAML::Node vc = root["vertex_curvatures"]) {
    if (!vc.IsSequence() || vc.size() == 0) r.fail("vertex_curvatures", vc, "must be a non-empty list of numbers");
    s.vertex_curvatures.clear();
    for (std::size_t i = 0; i < vc.size(); ++i) s.vertex_curvatures.push_back(r.number(vc[i], "vertex_curvatures[" + std::to_string(i) + "]"));
    if (s.vertex_curvatures[0] != 0.0) r.fail("vertex_curvatures[0]", vc[0], "must be 0 (the straight configuration)");
    for (std::size_t i = 0; i < s.vertex_curvatures.size(); ++i) {
      bool mirrored = false;
      for (double k : s.vertex_curvatures) mirrored = mirrored || k == -s.vertex_curvatures[i];
      if (!mirrored) r.fail("vertex_curvatures[" + std::to_string(i) + "]", vc[i], "the list must contain the mirrored curvature -kappa too");
    }
  }
  if (const YAML::Node b = root["backward"]) {
    try {
      s.backward = b.as<bool>();
    } catch (const YAML::Exception&) {
      r.fail("backward", b, "must be true or false");
    }
  }
  if (const YAML::Node b = root["bounds"]) {
    if (!b.IsMap()) r.fail("bounds", b, "must be a mapping");
    r.only_keys(b, "bounds.", {"max_steering_angle", "max_steering_rate", "max_steering_acceleration", "max_joint_angle",
                               "max_length", "margin"});
    s.max_steering_angle = r.optional_number(b, "max_steering_angle", "bounds.", 0.0);
    s.max_steering_rate = r.optional_number(b, "max_steering_rate", "bounds.", 0.0);
    s.max_steering_acceleration = r.optional_number(b, "max_steering_acceleration", "bounds.", s.max_steering_acceleration);
    s.max_joint_angle = r.optional_number(b, "max_joint_angle", "bounds.", s.max_joint_angle);
    s.max_length = r.optional_number(b, "max_length", "bounds.", s.max_length);
    s.bound_margin = r.optional_number(b, "margin", "bounds.", s.bound_margin);
    if (s.bound_margin < 0 || s.bound_margin > 0.2) r.fail("bounds.margin", b["margin"], "must be in [0, 0.2]");
    if (s.max_steering_angle < 0 || s.max_steering_angle >= std::numbers::pi / 2) r.fail("bounds.max_steering_angle", b["max_steering_angle"], "must be in [0, pi/2) (0: the vehicle's)");
    if (s.max_steering_rate < 0) r.fail("bounds.max_steering_rate", b["max_steering_rate"], "must be >= 0 (0: the vehicle's)");
    if (s.max_steering_acceleration <= 0) r.fail("bounds.max_steering_acceleration", b["max_steering_acceleration"], "must be > 0");
    if (s.max_joint_angle <= 0 || s.max_joint_angle >= std::numbers::pi / 2) r.fail("bounds.max_joint_angle", b["max_joint_angle"], "must be in (0, pi/2)");
    if (s.max_length <= 1) r.fail("bounds.max_length", b["max_length"], "must be > 1 m");
  }
  if (const YAML::Node c = root["cost"]) {
    if (!c.IsMap()) r.fail("cost", c, "must be a mapping");
    r.only_keys(c, "cost.", {"alpha", "omega", "u"});
    s.weights.alpha = r.optional_number(c, "alpha", "cost.", s.weights.alpha);
    s.weights.omega = r.optional_number(c, "omega", "cost.", s.weights.omega);
    s.weights.u = r.optional_number(c, "u", "cost.", s.weights.u);
    for (const char* k : {"alpha", "omega", "u"}) {
      if (c[k] && c[k].as<double>() < 0) r.fail(std::string("cost.") + k, c[k], "must be >= 0");
    }
  }
  if (const YAML::Node n = root["intervals"]) {
    s.intervals = r.integer(n, "intervals");
    if (s.intervals < 4 || s.intervals > 400) r.fail("intervals", n, "must be in [4, 400]");
  }
  if (const YAML::Node n = root["validation_tolerance"]) {
    s.validation_tolerance = r.number(n, "validation_tolerance");
    if (s.validation_tolerance <= 0) r.fail("validation_tolerance", n, "must be > 0");
  }
  if (const YAML::Node n = root["reduction_factor"]) {
    s.reduction_factor = r.number(n, "reduction_factor");
    if (s.reduction_factor != 0.0 && s.reduction_factor < 1.0) r.fail("reduction_factor", n, "must be 0 (no reduction) or >= 1");
  }
  if (const YAML::Node bs = root["bodies"]) {
    if (!bs.IsSequence()) r.fail("bodies", bs, "must be a list of {front, rear, width}");
    for (std::size_t i = 0; i < bs.size(); ++i) {
      const std::string p = "bodies[" + std::to_string(i) + "].";
      if (!bs[i].IsMap()) r.fail("bodies[" + std::to_string(i) + "]", bs[i], "must be a mapping {front, rear, width}");
      BodyShape b{r.number(bs[i]["front"], p + "front"), r.number(bs[i]["rear"], p + "rear"), r.number(bs[i]["width"], p + "width")};
      if (b.front + b.rear <= 0) r.fail(p + "front", bs[i]["front"], "front + rear must be > 0");
      if (b.width <= 0) r.fail(p + "width", bs[i]["width"], "must be > 0");
      s.bodies.push_back(b);
    }
  }
  const YAML::Node ms = root["maneuvers"];
  if (!ms || !ms.IsSequence() || ms.size() == 0) r.fail("maneuvers", ms, "must be a non-empty list");
  const int H = static_cast<int>(s.headings.size());
  const int V = static_cast<int>(s.vertex_curvatures.size());
  for (std::size_t i = 0; i < ms.size(); ++i) {
    const std::string p = "maneuvers[" + std::to_string(i) + "].";
    const YAML::Node m = ms[i];
    if (!m.IsMap()) r.fail("maneuvers[" + std::to_string(i) + "]", m, "must be a mapping {from, to, end}");
    r.only_keys(m, p, {"from", "to", "end", "from_state", "to_state"});
    Maneuver mv;
    mv.start_heading = r.integer(m["from"], p + "from");
    mv.end_heading = r.integer(m["to"], p + "to");
    if (mv.start_heading < 0 || mv.start_heading >= H) r.fail(p + "from", m["from"], "must be a heading index in [0, " + std::to_string(H) + ")");
    if (mv.end_heading < 0 || mv.end_heading >= H) r.fail(p + "to", m["to"], "must be a heading index in [0, " + std::to_string(H) + ")");
    if (m["end"]) {
      mv.end = r.pair(m["end"], p + "end");
      if ((*mv.end)[0] == 0 && (*mv.end)[1] == 0) r.fail(p + "end", m["end"], "must not be the start cell");
    }
    if (m["from_state"]) mv.start_state = r.integer(m["from_state"], p + "from_state");
    if (m["to_state"]) mv.end_state = r.integer(m["to_state"], p + "to_state");
    if (mv.start_state < 0 || mv.start_state >= V) r.fail(p + "from_state", m["from_state"], "must index vertex_curvatures");
    if (mv.end_state < 0 || mv.end_state >= V) r.fail(p + "to_state", m["to_state"], "must index vertex_curvatures");
    // The heading change of one primitive stays below 180 degrees (the initial guess and the
    // unwrapping of theta assume it).
    const int dk = ((mv.end_heading - mv.start_heading) % H + H) % H;
    if (dk == H / 2) r.fail(p + "to", m["to"], "a primitive may not reverse the heading (change of 180 degrees)");
    s.maneuvers.push_back(mv);
  }
  return s;
}

LatticeSpec load_spec(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "(file)", "", "must be a readable file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_spec(ss.str(), file.string());
}

void validate_spec(const LatticeSpec& spec, const VehicleGeometry& vehicle, const std::string& source) {
  const std::size_t n = vehicle.num_trailers();
  const double amax = spec.max_steering_angle > 0 ? spec.max_steering_angle : vehicle.truck.max_steering_angle;
  if (amax > vehicle.truck.max_steering_angle) {
    throw InputError(source, "bounds.max_steering_angle", std::to_string(amax), "must not exceed the vehicle's max_steering_angle");
  }
  // The box |beta_i| <= beta_max, |alpha| <= alpha_max must lie inside the domain of definition
  // (2.21); check_domain at every corner bounds C_1 = 1 + M1 tan(beta_2) kappa from below
  // because C_1 is monotone in tan(beta_2) and in kappa.
  const double kmax = std::tan(amax) / vehicle.truck.wheelbase;
  for (int corner = 0; corner < (1 << (n + 1)); ++corner) {
    std::vector<double> joints(n);
    for (std::size_t j = 0; j < n; ++j) joints[j] = (corner >> j & 1) ? spec.max_joint_angle : -spec.max_joint_angle;
    const double kappa = (corner >> n & 1) ? kmax : -kmax;
    const DomainCheck d = check_domain(vehicle, joints, kappa);
    if (!d.inside || d.margin < 0.05) {
      throw InputError(source, "bounds.max_joint_angle", std::to_string(spec.max_joint_angle),
                       "the box of joint and steering angles must lie inside the domain of definition (" + d.violated + ")");
    }
  }
  for (std::size_t i = 0; i < spec.vertex_curvatures.size(); ++i) {
    const double k = spec.vertex_curvatures[i];
    const auto eq = circular_equilibrium(vehicle, k);
    const std::string field = "vertex_curvatures[" + std::to_string(i) + "]";
    if (!eq || std::abs(k) >= kmax) throw InputError(source, field, std::to_string(k), "needs a circular equilibrium with |kappa| < tan(alpha_max)/L1");
    for (double b : eq->joints) {
      if (std::abs(b) >= spec.max_joint_angle) throw InputError(source, field, std::to_string(k), "its equilibrium joint angles must lie within bounds.max_joint_angle");
    }
  }
  if (!spec.bodies.empty() && spec.bodies.size() != n + 1) {
    throw InputError(source, "bodies", std::to_string(spec.bodies.size()) + " bodies",
                     "must list one body per axle (truck first): " + std::to_string(n + 1));
  }
}

}  // namespace trailercert::lattice
