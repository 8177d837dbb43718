// Files: the lattice JSON, scenarios, primitive constraints, plans, SVG drawings, atomic writes.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "lattice_internal.hpp"
#include "trailercert/models/kinematics.hpp"

namespace trailercert::lattice {

using nlohmann::json;

std::vector<std::string> state_keys(std::size_t n) {
  const std::string last = std::to_string(n + 1);
  std::vector<std::string> k{"x" + last, "y" + last, "theta" + last};
  for (std::size_t i = n + 1; i >= 2; --i) k.push_back("beta" + std::to_string(i));
  k.push_back("alpha");
  k.push_back("omega");
  return k;
}

namespace {

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "(file)", "", "must be a readable file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

json parse_json(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    throw InputError(source, "(document)", "", std::string("must be valid JSON: ") + e.what());
  }
}

struct Fields {
  std::string source;
  const json& at(const json& j, const std::string& key, const std::string& path) const {
    if (!j.is_object()) throw InputError(source, path.empty() ? "(document)" : path, j.dump(), "must be an object");
    const auto it = j.find(key);
    if (it == j.end()) throw InputError(source, path + (path.empty() ? "" : ".") + key, "(missing)", "is required");
    return *it;
  }
  double number(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    const std::string f = path + (path.empty() ? "" : ".") + key;
    if (!v.is_number()) throw InputError(source, f, v.dump(), "must be a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) throw InputError(source, f, v.dump(), "must be finite");
    return d;
  }
  int integer(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    const std::string f = path + (path.empty() ? "" : ".") + key;
    if (!v.is_number_integer()) throw InputError(source, f, v.dump(), "must be an integer");
    return v.get<int>();
  }
  const json& array(const json& j, const std::string& key, const std::string& path) const {
    const json& v = at(j, key, path);
    if (!v.is_array()) throw InputError(source, path + (path.empty() ? "" : ".") + key, v.dump().substr(0, 80), "must be a list");
    return v;
  }
};

json vertex_json(const Lattice& l, const Vertex& v) {
  const Eigen::VectorXd z = vertex_vector(l.vehicle, l.spec, v.ix * l.spec.resolution, v.iy * l.spec.resolution,
                                          l.spec.heading_angle(v.heading), v.state);
  const auto keys = state_keys(l.vehicle.num_trailers());
  json j{{"ix", v.ix}, {"iy", v.iy}, {"heading", v.heading}, {"state", v.state}};
  for (std::size_t i = 0; i < keys.size(); ++i) j[keys[i]] = z(static_cast<Eigen::Index>(i));
  return j;
}

Vertex vertex_from(const Fields& f, const json& j, const std::string& path, const LatticeSpec& spec) {
  Vertex v{f.integer(j, "ix", path), f.integer(j, "iy", path), f.integer(j, "heading", path), f.integer(j, "state", path)};
  if (v.heading < 0 || v.heading >= static_cast<int>(spec.headings.size())) {
    throw InputError(f.source, path + ".heading", std::to_string(v.heading), "must index spec.headings");
  }
  if (v.state < 0 || v.state >= static_cast<int>(spec.vertex_curvatures.size())) {
    throw InputError(f.source, path + ".state", std::to_string(v.state), "must index spec.vertex_curvatures");
  }
  return v;
}

}  // namespace

std::string lattice_to_json(const Lattice& l) {
  const LatticeSpec& s = l.spec;
  json veh{{"name", l.vehicle.name},
           {"truck", {{"wheelbase", l.vehicle.truck.wheelbase}, {"hitch_offset", l.vehicle.truck.hitch_offset},
                      {"max_steering_angle", l.vehicle.truck.max_steering_angle},
                      {"max_steering_rate", l.vehicle.truck.max_steering_rate}}}};
  veh["trailers"] = json::array();
  for (const auto& t : l.vehicle.trailers) veh["trailers"].push_back({{"name", t.name}, {"length", t.length}, {"hitch_offset", t.hitch_offset}});
  json headings = json::array(), curvatures = json::array();
  for (const auto& h : s.headings) headings.push_back(json::array({h[0], h[1]}));
  for (double k : s.vertex_curvatures) curvatures.push_back(k);
  json spec{{"name", s.name}, {"resolution", s.resolution}, {"headings", headings},
            {"vertex_curvatures", curvatures}, {"backward", s.backward},
            {"bounds", {{"max_steering_angle", s.max_steering_angle}, {"max_steering_rate", s.max_steering_rate},
                        {"max_steering_acceleration", s.max_steering_acceleration},
                        {"max_joint_angle", s.max_joint_angle}, {"max_length", s.max_length},
                        {"margin", s.bound_margin}}},
            {"cost", {{"alpha", s.weights.alpha}, {"omega", s.weights.omega}, {"u", s.weights.u}}},
            {"intervals", s.intervals}, {"validation_tolerance", s.validation_tolerance},
            {"reduction_factor", s.reduction_factor}};
  spec["heading_angles"] = json::array();
  for (int k = 0; k < static_cast<int>(s.headings.size()); ++k) spec["heading_angles"].push_back(s.heading_angle(k));
  spec["bodies"] = json::array();
  for (const auto& b : s.bodies) spec["bodies"].push_back({{"front", b.front}, {"rear", b.rear}, {"width", b.width}});
  json prims = json::array();
  const auto keys = state_keys(l.vehicle.num_trailers());
  for (const auto& p : l.primitives) {
    json samples = json::array();
    for (std::size_t k = 0; k < p.s.size(); ++k) {
      json smp{{"s", p.s[k]}, {"u", p.u[k]}};
      for (std::size_t i = 0; i < keys.size(); ++i) smp[keys[i]] = p.z[k](static_cast<Eigen::Index>(i));
      samples.push_back(std::move(smp));
    }
    prims.push_back({{"id", p.id}, {"direction", p.direction}, {"start", vertex_json(l, p.start)},
                     {"end", vertex_json(l, p.end)}, {"cost", p.cost}, {"length", p.length}, {"orbit", p.orbit},
                     {"origin", p.origin}, {"iterations", p.iterations}, {"samples", std::move(samples)}});
  }
  json j{{"format", "trailercert-lattice"}, {"version", 1}, {"vehicle", veh}, {"spec", spec}, {"primitives", prims}};
  return j.dump(1) + "\n";
}

Lattice lattice_from_json(const std::string& text, const std::string& source) {
  const json j = parse_json(text, source);
  const Fields f{source};
  if (!j.is_object() || j.value("format", "") != "trailercert-lattice") {
    throw InputError(source, "format", j.is_object() && j.contains("format") ? j["format"].dump() : "(missing)",
                     "must be \"trailercert-lattice\"");
  }
  Lattice l;
  const json& veh = f.at(j, "vehicle", "");
  l.vehicle.name = veh.value("name", "");
  const json& truck = f.at(veh, "truck", "vehicle");
  l.vehicle.truck = {f.number(truck, "wheelbase", "vehicle.truck"), f.number(truck, "hitch_offset", "vehicle.truck"),
                     f.number(truck, "max_steering_angle", "vehicle.truck"), f.number(truck, "max_steering_rate", "vehicle.truck")};
  const json& trailers = f.array(veh, "trailers", "vehicle");
  for (std::size_t i = 0; i < trailers.size(); ++i) {
    const std::string p = "vehicle.trailers[" + std::to_string(i) + "]";
    l.vehicle.trailers.push_back({trailers[i].value("name", ""), f.number(trailers[i], "length", p), f.number(trailers[i], "hitch_offset", p)});
  }
  validate_vehicle(l.vehicle, source);
  const json& sp = f.at(j, "spec", "");
  LatticeSpec& s = l.spec;
  s.name = sp.value("name", "");
  s.resolution = f.number(sp, "resolution", "spec");
  if (s.resolution <= 0) throw InputError(source, "spec.resolution", std::to_string(s.resolution), "must be > 0");
  const json& hs = f.array(sp, "headings", "spec");
  for (std::size_t i = 0; i < hs.size(); ++i) {
    if (!hs[i].is_array() || hs[i].size() != 2 || !hs[i][0].is_number_integer() || !hs[i][1].is_number_integer()) {
      throw InputError(source, "spec.headings[" + std::to_string(i) + "]", hs[i].dump(), "must be a pair of integers");
    }
    s.headings.push_back({hs[i][0].get<int>(), hs[i][1].get<int>()});
  }
  if (s.headings.empty()) throw InputError(source, "spec.headings", "[]", "must not be empty");
  const json& vc = f.array(sp, "vertex_curvatures", "spec");
  s.vertex_curvatures.clear();
  for (const auto& k : vc) {
    if (!k.is_number()) throw InputError(source, "spec.vertex_curvatures", vc.dump(), "must be numbers");
    s.vertex_curvatures.push_back(k.get<double>());
  }
  if (s.vertex_curvatures.empty()) throw InputError(source, "spec.vertex_curvatures", "[]", "must not be empty");
  const json& b = f.at(sp, "bounds", "spec");
  s.max_steering_angle = f.number(b, "max_steering_angle", "spec.bounds");
  s.max_steering_rate = f.number(b, "max_steering_rate", "spec.bounds");
  s.max_steering_acceleration = f.number(b, "max_steering_acceleration", "spec.bounds");
  s.max_joint_angle = f.number(b, "max_joint_angle", "spec.bounds");
  s.max_length = f.number(b, "max_length", "spec.bounds");
  s.bound_margin = b.contains("margin") ? f.number(b, "margin", "spec.bounds") : 0.01;
  const json& c = f.at(sp, "cost", "spec");
  s.weights = {f.number(c, "alpha", "spec.cost"), f.number(c, "omega", "spec.cost"), f.number(c, "u", "spec.cost")};
  s.intervals = f.integer(sp, "intervals", "spec");
  s.validation_tolerance = f.number(sp, "validation_tolerance", "spec");
  s.reduction_factor = f.number(sp, "reduction_factor", "spec");
  s.backward = sp.value("backward", true);
  const json& bodies = f.array(sp, "bodies", "spec");
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const std::string p = "spec.bodies[" + std::to_string(i) + "]";
    s.bodies.push_back({f.number(bodies[i], "front", p), f.number(bodies[i], "rear", p), f.number(bodies[i], "width", p)});
    if (s.bodies.back().width <= 0) throw InputError(source, p + ".width", std::to_string(s.bodies.back().width), "must be > 0");
  }
  if (!s.bodies.empty() && s.bodies.size() != l.vehicle.num_trailers() + 1) {
    throw InputError(source, "spec.bodies", std::to_string(s.bodies.size()), "must have one body per axle");
  }
  validate_spec(s, l.vehicle, source);
  const auto keys = state_keys(l.vehicle.num_trailers());
  const json& prims = f.array(j, "primitives", "");
  for (std::size_t i = 0; i < prims.size(); ++i) {
    const std::string p = "primitives[" + std::to_string(i) + "]";
    const json& pj = prims[i];
    Primitive q;
    q.id = f.integer(pj, "id", p);
    if (q.id != static_cast<int>(i)) throw InputError(source, p + ".id", std::to_string(q.id), "ids must be 0, 1, 2, ... in order");
    q.direction = f.integer(pj, "direction", p);
    if (q.direction != 1 && q.direction != -1) throw InputError(source, p + ".direction", std::to_string(q.direction), "must be +1 or -1");
    q.start = vertex_from(f, f.at(pj, "start", p), p + ".start", s);
    q.end = vertex_from(f, f.at(pj, "end", p), p + ".end", s);
    if (q.start.ix != 0 || q.start.iy != 0) throw InputError(source, p + ".start.ix", std::to_string(q.start.ix), "a primitive starts at cell [0, 0]");
    // The vertex states written beside the indices must be the vertices' states.
    for (const char* which : {"start", "end"}) {
      const Vertex& vx = std::string(which) == "start" ? q.start : q.end;
      const Eigen::VectorXd z = vertex_vector(l.vehicle, s, vx.ix * s.resolution, vx.iy * s.resolution, s.heading_angle(vx.heading), vx.state);
      const json& vj = pj[which];
      for (std::size_t c2 = 0; c2 < keys.size(); ++c2) {
        const double value = f.number(vj, keys[c2], p + "." + which);
        if (std::abs(value - z(static_cast<Eigen::Index>(c2))) > 1e-6) {
          throw InputError(source, p + "." + which + "." + keys[c2], std::to_string(value), "must equal the state of the vertex given by ix, iy, heading, state");
        }
      }
    }
    q.cost = f.number(pj, "cost", p);
    if (!(q.cost > 0)) throw InputError(source, p + ".cost", std::to_string(q.cost), "must be > 0");
    q.length = f.number(pj, "length", p);
    q.orbit = pj.value("orbit", static_cast<int>(i));
    q.origin = pj.value("origin", "");
    q.iterations = pj.value("iterations", 0);
    const json& smp = f.array(pj, "samples", p);
    if (smp.size() < 2) throw InputError(source, p + ".samples", std::to_string(smp.size()) + " samples", "needs at least 2 samples");
    for (std::size_t k = 0; k < smp.size(); ++k) {
      const std::string sp2 = p + ".samples[" + std::to_string(k) + "]";
      q.s.push_back(f.number(smp[k], "s", sp2));
      if (k > 0 && !(q.s[k] > q.s[k - 1])) throw InputError(source, sp2 + ".s", std::to_string(q.s[k]), "must increase along the primitive");
      Eigen::VectorXd z(static_cast<Eigen::Index>(keys.size()));
      for (std::size_t c2 = 0; c2 < keys.size(); ++c2) z(static_cast<Eigen::Index>(c2)) = f.number(smp[k], keys[c2], sp2);
      q.z.push_back(z);
      q.u.push_back(smp[k].contains("u") ? f.number(smp[k], "u", sp2) : 0.0);
    }
    l.primitives.push_back(std::move(q));
  }
  if (l.primitives.empty()) throw InputError(source, "primitives", "[]", "must not be empty");
  return l;
}

Lattice load_lattice(const std::filesystem::path& file) { return lattice_from_json(slurp(file), file.string()); }

// ---------------------------------------------------------------------------------------------

Scenario parse_scenario(const std::string& text, const std::string& source) {
  const json j = parse_json(text, source);
  const Fields f{source};
  Scenario sc;
  if (!j.is_object()) throw InputError(source, "(document)", "", "must be an object");
  sc.name = j.value("name", "");
  auto pose = [&](const char* key) {
    const json& p = f.at(j, key, "");
    return Pose{f.number(p, "x", key), f.number(p, "y", key), f.number(p, "theta", key)};
  };
  sc.start = pose("start");
  sc.goal = pose("goal");
  // Coordinates become grid cells (ints) in the planner: keep them far from overflow.
  constexpr double kMaxCoordinate = 1e6;  // [m]
  for (const auto& [key, q] : {std::pair{"start", sc.start}, std::pair{"goal", sc.goal}}) {
    for (const auto& [axis, value] : {std::pair{"x", q.x}, std::pair{"y", q.y}}) {
      if (std::abs(value) > kMaxCoordinate) {
        throw InputError(source, std::string(key) + "." + axis, std::to_string(value), "must lie within 1e6 m of the origin");
      }
    }
  }
  if (j.contains("obstacles")) {
    const json& obs = f.array(j, "obstacles", "");
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string p = "obstacles[" + std::to_string(i) + "]";
      if (!obs[i].is_array() || obs[i].size() < 3) throw InputError(source, p, obs[i].dump(), "must be a list of at least 3 [x, y] points");
      Polygon poly;
      for (std::size_t k = 0; k < obs[i].size(); ++k) {
        const json& pt = obs[i][k];
        if (!pt.is_array() || pt.size() != 2 || !pt[0].is_number() || !pt[1].is_number()) {
          throw InputError(source, p + "[" + std::to_string(k) + "]", pt.dump(), "must be [x, y] with numbers");
        }
        poly.push_back({pt[0].get<double>(), pt[1].get<double>()});
        if (!std::isfinite(poly.back()[0]) || !std::isfinite(poly.back()[1]) || std::abs(poly.back()[0]) > kMaxCoordinate ||
            std::abs(poly.back()[1]) > kMaxCoordinate) {
          throw InputError(source, p + "[" + std::to_string(k) + "]", pt.dump(), "must be finite and within 1e6 m of the origin");
        }
      }
      // Convex (the separating-axis test needs it), either orientation, non-degenerate.
      int sign = 0;
      const std::size_t m = poly.size();
      for (std::size_t k = 0; k < m; ++k) {
        const auto& a = poly[k];
        const auto& b = poly[(k + 1) % m];
        const auto& c = poly[(k + 2) % m];
        const double cross = (b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]);
        const int sg = cross > 1e-12 ? 1 : (cross < -1e-12 ? -1 : 0);
        if (sg == 0 || (sign != 0 && sg != sign)) {
          throw InputError(source, p, obs[i].dump(), "must be a convex polygon without repeated or collinear vertices");
        }
        sign = sg;
      }
      sc.obstacles.push_back(std::move(poly));
    }
  }
  if (j.contains("bounds")) {
    const json& b = j["bounds"];
    if (!b.is_array() || b.size() != 4) throw InputError(source, "bounds", b.dump(), "must be [xmin, ymin, xmax, ymax]");
    std::array<double, 4> v{};
    for (std::size_t i = 0; i < 4; ++i) {
      if (!b[i].is_number()) throw InputError(source, "bounds", b.dump(), "must be numbers");
      v[i] = b[i].get<double>();
    }
    if (!(v[0] < v[2] && v[1] < v[3])) throw InputError(source, "bounds", b.dump(), "needs xmin < xmax and ymin < ymax");
    sc.bounds = v;
  }
  if (j.contains("goal_tolerance")) {
    const json& t = j["goal_tolerance"];
    if (t.contains("position")) sc.goal_position_tolerance = f.number(t, "position", "goal_tolerance");
    if (t.contains("heading")) sc.goal_heading_tolerance = f.number(t, "heading", "goal_tolerance");
    if (sc.goal_position_tolerance < 0) throw InputError(source, "goal_tolerance.position", t["position"].dump(), "must be >= 0");
    if (sc.goal_heading_tolerance < 0) throw InputError(source, "goal_tolerance.heading", t["heading"].dump(), "must be >= 0");
  }
  return sc;
}

Scenario load_scenario(const std::filesystem::path& file) { return parse_scenario(slurp(file), file.string()); }

Constraints parse_constraints(const std::string& text, const std::string& source, const Lattice& lattice) {
  const json j = parse_json(text, source);
  if (!j.is_object()) throw InputError(source, "(document)", "", "must be an object");
  const int N = static_cast<int>(lattice.primitives.size());
  auto id = [&](const json& v, const std::string& field) {
    if (!v.is_number_integer() || v.get<long>() < 0 || v.get<long>() >= N) {
      throw InputError(source, field, v.dump(), "must be a primitive id in [0, " + std::to_string(N) + ")");
    }
    return v.get<int>();
  };
  // The versioned form `trailercert prune` writes; hand-written files may omit both keys.
  if (j.contains("format") && j["format"] != "trailercert-constraints") {
    throw InputError(source, "format", j["format"].dump(), "must be \"trailercert-constraints\"");
  }
  if (j.contains("version") && !(j["version"].is_number_integer() && j["version"].get<long>() == 1)) {
    throw InputError(source, "version", j["version"].dump(), "must be 1 (the only constraints version)");
  }
  Constraints c;
  if (j.contains("allowed_primitives")) {
    const json& a = j["allowed_primitives"];
    if (!a.is_array()) throw InputError(source, "allowed_primitives", a.dump(), "must be a list of primitive ids");
    c.allowed.emplace();
    for (std::size_t i = 0; i < a.size(); ++i) c.allowed->push_back(id(a[i], "allowed_primitives[" + std::to_string(i) + "]"));
  }
  if (j.contains("forbidden_successions")) {
    const json& a = j["forbidden_successions"];
    if (!a.is_array()) throw InputError(source, "forbidden_successions", a.dump(), "must be a list of [i, j] id pairs");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string fld = "forbidden_successions[" + std::to_string(i) + "]";
      if (!a[i].is_array() || a[i].size() != 2) throw InputError(source, fld, a[i].dump(), "must be an [i, j] pair of ids");
      c.forbidden.push_back({id(a[i][0], fld + "[0]"), id(a[i][1], fld + "[1]")});
    }
  }
  if (j.contains("min_dwell")) {
    const json& d = j["min_dwell"];
    if (!d.is_number_integer() || d.get<long>() < 0 || d.get<long>() > 1000) throw InputError(source, "min_dwell", d.dump(), "must be an integer in [0, 1000]");
    c.min_dwell = d.get<int>();
  }
  return c;
}

Constraints load_constraints(const std::filesystem::path& file, const Lattice& lattice) {
  return parse_constraints(slurp(file), file.string(), lattice);
}

// ---------------------------------------------------------------------------------------------
// Bodies and collision

std::vector<std::array<double, 3>> body_poses(const Lattice& lattice, const Eigen::VectorXd& z) {
  const VehicleGeometry& v = lattice.vehicle;
  const std::size_t n = v.num_trailers();
  // Axle poses from the last trailer forwards: theta_{i-1} = theta_i + beta_i, the hitch at
  // L_i ahead of axle i, axle i-1 at M_{i-1} ahead of the hitch.
  std::vector<std::array<double, 3>> pose(n + 1);  // index i-1 for axle i
  pose[n] = {z(0), z(1), z(2)};
  for (std::size_t i = n + 1; i >= 2; --i) {
    const auto& p = pose[i - 1];
    const double beta = z(static_cast<Eigen::Index>(3 + joint_slot(n, i)));
    const double th = p[2] + beta;
    const double hx = p[0] + v.length(i) * std::cos(p[2]), hy = p[1] + v.length(i) * std::sin(p[2]);
    pose[i - 2] = {hx + v.hitch_offset(i - 1) * std::cos(th), hy + v.hitch_offset(i - 1) * std::sin(th), th};
  }
  return pose;
}

std::vector<std::array<std::array<double, 2>, 4>> body_rectangles(const Lattice& lattice, const Eigen::VectorXd& z,
                                                                   const std::vector<double>& inflate) {
  const std::vector<std::array<double, 3>> pose = body_poses(lattice, z);
  std::vector<std::array<std::array<double, 2>, 4>> out;
  for (std::size_t b = 0; b < lattice.spec.bodies.size() && b < pose.size(); ++b) {
    const BodyShape& s = lattice.spec.bodies[b];
    const auto& p = pose[b];
    const double m = b < inflate.size() ? inflate[b] : 0.0;
    const double c = std::cos(p[2]), sn = std::sin(p[2]), w = 0.5 * s.width + m;
    auto pt = [&](double a, double l) { return std::array<double, 2>{p[0] + a * c - l * sn, p[1] + a * sn + l * c}; };
    out.push_back({pt(s.front + m, w), pt(-s.rear - m, w), pt(-s.rear - m, -w), pt(s.front + m, -w)});
  }
  return out;
}

bool convex_intersect(const Polygon& a, const Polygon& b) {
  // Separating-axis theorem: disjoint iff the projections onto some edge normal are disjoint.
  auto separated = [](const Polygon& p, const Polygon& q) {
    const std::size_t m = p.size();
    for (std::size_t i = 0; i < m; ++i) {
      const auto& e0 = p[i];
      const auto& e1 = p[(i + 1) % m];
      const double nx = e1[1] - e0[1], ny = e0[0] - e1[0];
      double pmin = 1e300, pmax = -1e300, qmin = 1e300, qmax = -1e300;
      for (const auto& v : p) {
        const double d = nx * v[0] + ny * v[1];
        pmin = std::min(pmin, d);
        pmax = std::max(pmax, d);
      }
      for (const auto& v : q) {
        const double d = nx * v[0] + ny * v[1];
        qmin = std::min(qmin, d);
        qmax = std::max(qmax, d);
      }
      if (pmax < qmin || qmax < pmin) return true;
    }
    return false;
  };
  return !separated(a, b) && !separated(b, a);
}

// ---------------------------------------------------------------------------------------------
// Plans

namespace {

// World state of sample k of primitive p placed at vertex cell (ix, iy).
Eigen::VectorXd placed(const Lattice& l, const Primitive& p, std::size_t k, int ix, int iy) {
  Eigen::VectorXd z = p.z[k];
  z(0) += ix * l.spec.resolution;
  z(1) += iy * l.spec.resolution;
  return z;
}

}  // namespace

std::string plan_to_json(const Lattice& l, const Scenario& sc, const PlanResult& r) {
  const auto keys = state_keys(l.vehicle.num_trailers());
  json path = json::array();
  double s0 = 0.0;
  for (std::size_t i = 0; i < r.primitives.size(); ++i) {
    const Primitive& p = l.primitives[static_cast<std::size_t>(r.primitives[i])];
    const Vertex& at = r.vertices[i];
    for (std::size_t k = (i == 0 ? 0 : 1); k < p.s.size(); ++k) {
      const Eigen::VectorXd z = placed(l, p, k, at.ix, at.iy);
      json smp{{"s", s0 + p.s[k]}, {"direction", p.direction}, {"primitive", p.id}};
      for (std::size_t c = 0; c < keys.size(); ++c) smp[keys[c]] = z(static_cast<Eigen::Index>(c));
      path.push_back(std::move(smp));
    }
    s0 += p.length;
  }
  json verts = json::array();
  for (const auto& v : r.vertices) {
    verts.push_back({{"ix", v.ix}, {"iy", v.iy}, {"heading", v.heading}, {"state", v.state},
                     {"x", v.ix * l.spec.resolution}, {"y", v.iy * l.spec.resolution}, {"theta", l.spec.heading_angle(v.heading)}});
  }
  json j{{"format", "trailercert-plan"}, {"version", 1}, {"scenario", sc.name}, {"found", r.found},
         {"primitives", r.primitives}, {"cost", r.cost}, {"length", s0}, {"vertices", verts}, {"path", path},
         {"expansions", r.expansions}, {"seconds", r.seconds}};
  if (!r.found) j["reason"] = r.reason;
  return j.dump(1) + "\n";
}

namespace {

std::string svg_polygon(const std::vector<std::array<double, 2>>& pts, const std::string& style) {
  std::ostringstream os;
  os.precision(6);
  os << "<polygon points=\"";
  for (const auto& p : pts) os << p[0] << ',' << -p[1] << ' ';
  os << "\" " << style << "/>\n";
  return os.str();
}

std::string svg_document(double xmin, double ymin, double xmax, double ymax, const std::string& body) {
  std::ostringstream os;
  os.precision(6);
  const double w = xmax - xmin, h = ymax - ymin;
  const double scale = 800.0 / std::max(w, h);
  os << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w * scale << "\" height=\"" << h * scale
     << "\" viewBox=\"" << xmin << ' ' << -ymax << ' ' << w << ' ' << h << "\">\n"
     << "<rect x=\"" << xmin << "\" y=\"" << -ymax << "\" width=\"" << w << "\" height=\"" << h
     << "\" fill=\"white\"/>\n"
     << body << "</svg>\n";
  return os.str();
}

}  // namespace

std::string plan_to_svg(const Lattice& l, const Scenario& sc, const PlanResult& r) {
  std::ostringstream body;
  body.precision(6);
  double xmin = std::min(sc.start.x, sc.goal.x) - 15, xmax = std::max(sc.start.x, sc.goal.x) + 15;
  double ymin = std::min(sc.start.y, sc.goal.y) - 15, ymax = std::max(sc.start.y, sc.goal.y) + 15;
  if (sc.bounds) {
    xmin = (*sc.bounds)[0];
    ymin = (*sc.bounds)[1];
    xmax = (*sc.bounds)[2];
    ymax = (*sc.bounds)[3];
  }
  for (const auto& o : sc.obstacles) body << svg_polygon(o, "fill=\"#555\"");
  const double lw = std::max(xmax - xmin, ymax - ymin) / 400.0;
  const std::string colors[] = {"#1f77b4", "#2ca02c", "#d62728", "#9467bd"};
  for (std::size_t i = 0; i < r.primitives.size(); ++i) {
    const Primitive& p = l.primitives[static_cast<std::size_t>(r.primitives[i])];
    const Vertex& at = r.vertices[i];
    body << "<polyline fill=\"none\" stroke=\"" << (p.direction > 0 ? "#000" : "#e67e22") << "\" stroke-width=\"" << 2 * lw
         << "\" points=\"";
    for (std::size_t k = 0; k < p.s.size(); ++k) {
      const Eigen::VectorXd z = placed(l, p, k, at.ix, at.iy);
      body << z(0) << ',' << -z(1) << ' ';
    }
    body << "\"/>\n";
    const std::size_t step = std::max<std::size_t>(1, p.s.size() / 3);
    for (std::size_t k = 0; k < p.s.size(); k += step) {
      const auto rects = body_rectangles(l, placed(l, p, k, at.ix, at.iy));
      for (std::size_t b = 0; b < rects.size(); ++b) {
        body << svg_polygon({rects[b].begin(), rects[b].end()},
                            "fill=\"none\" stroke=\"" + colors[b % 4] + "\" stroke-width=\"" + std::to_string(lw) + "\" opacity=\"0.6\"");
      }
    }
  }
  auto marker = [&](const Pose& p, const char* color) {
    body << "<circle cx=\"" << p.x << "\" cy=\"" << -p.y << "\" r=\"" << 6 * lw << "\" fill=\"" << color << "\"/>\n"
         << "<line x1=\"" << p.x << "\" y1=\"" << -p.y << "\" x2=\"" << p.x + 3 * std::cos(p.theta) << "\" y2=\""
         << -(p.y + 3 * std::sin(p.theta)) << "\" stroke=\"" << color << "\" stroke-width=\"" << 2 * lw << "\"/>\n";
  };
  marker(sc.start, "#2ca02c");
  marker(sc.goal, "#d62728");
  return svg_document(xmin, ymin, xmax, ymax, body.str());
}

std::string primitives_to_svg(const Lattice& l) {
  std::ostringstream body;
  body.precision(6);
  double xmin = -1, xmax = 1, ymin = -1, ymax = 1;
  for (const auto& p : l.primitives) {
    if (p.start.heading > static_cast<int>(l.spec.headings.size()) / 8) continue;  // one octant of starts
    body << "<polyline fill=\"none\" stroke=\"" << (p.direction > 0 ? "#1f77b4" : "#e67e22") << "\" stroke-width=\"0.15\" points=\"";
    for (const auto& z : p.z) {
      body << z(0) << ',' << -z(1) << ' ';
      xmin = std::min(xmin, z(0));
      xmax = std::max(xmax, z(0));
      ymin = std::min(ymin, z(1));
      ymax = std::max(ymax, z(1));
    }
    body << "\"/>\n";
  }
  return svg_document(xmin - 2, ymin - 2, xmax + 2, ymax + 2, body.str());
}

std::string lattice_to_nav2_json(const Lattice& lattice) {
  const LatticeSpec& spec = lattice.spec;
  // Nav2's format carries poses only: a vertex's trailer state must follow from its pose.
  for (double k : spec.vertex_curvatures) {
    if (k != 0.0) {
      throw InputError(spec.name, "vertex_curvatures", std::to_string(k),
                       "Nav2's lattice format carries poses only: every vertex state must be the straight one");
    }
  }
  const double two_pi = 2.0 * std::numbers::pi;
  auto positive = [two_pi](double a) {
    a = std::fmod(a, two_pi);
    return a < 0.0 ? a + two_pi : a;
  };
  // Nav2 lists the headings in increasing angle; ours are in spec order.
  const int count = static_cast<int>(spec.headings.size());
  std::vector<int> order(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) order[static_cast<std::size_t>(k)] = k;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return positive(spec.heading_angle(a)) < positive(spec.heading_angle(b)); });
  std::vector<int> rank(static_cast<std::size_t>(count));
  json angles = json::array();
  for (int r = 0; r < count; ++r) {
    rank[static_cast<std::size_t>(order[static_cast<std::size_t>(r)])] = r;
    angles.push_back(positive(spec.heading_angle(order[static_cast<std::size_t>(r)])));
  }
  json primitives = json::array();
  for (const Primitive& p : lattice.primitives) {
    if (p.direction < 0) continue;  // Nav2 reverses forward primitives itself (allow_reverse_expansion)
    json poses = json::array();
    double length = 0.0;
    for (std::size_t i = 0; i < p.z.size(); ++i) {
      const Eigen::VectorXd& z = p.z[i];  // (x, y, theta) of the last axle first
      if (i > 0) length += std::hypot(z(0) - p.z[i - 1](0), z(1) - p.z[i - 1](1));
      poses.push_back({z(0), z(1), positive(z(2))});
    }
    const double turn = std::remainder(spec.heading_angle(p.end.heading) - spec.heading_angle(p.start.heading), two_pi);
    const bool straight = p.start.heading == p.end.heading && p.end.iy * spec.headings[static_cast<std::size_t>(p.start.heading)][0] ==
                                                              p.end.ix * spec.headings[static_cast<std::size_t>(p.start.heading)][1];
    primitives.push_back({{"trajectory_id", primitives.size()},
                          {"trailercert_id", p.id},
                          {"start_angle_index", rank[static_cast<std::size_t>(p.start.heading)]},
                          {"end_angle_index", rank[static_cast<std::size_t>(p.end.heading)]},
                          {"left_turn", turn > 0.0},
                          {"trajectory_radius", 0.0},  // not a circular arc: a general curve
                          {"trajectory_length", length},
                          {"arc_length", straight ? 0.0 : length},
                          {"straight_length", straight ? length : 0.0},
                          {"poses", poses}});
  }
  const VehicleGeometry& v = lattice.vehicle;
  json doc = {{"version", 1.0},
              {"lattice_metadata",
               {{"motion_model", "ackermann"},
                {"turning_radius", v.truck.wheelbase / std::tan(spec.max_steering_angle > 0.0 ? spec.max_steering_angle
                                                                                              : v.truck.max_steering_angle)},
                {"grid_resolution", spec.resolution},
                {"stopping_threshold", 5},
                {"num_of_headings", count},
                {"heading_angles", angles},
                {"number_of_trajectories", primitives.size()},
                {"generator", "trailercert lattice build --nav2 (poses of the last trailer's axle)"}}},
              {"primitives", primitives}};
  return doc.dump(1) + "\n";
}

}  // namespace trailercert::lattice
