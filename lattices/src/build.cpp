// Building the lattice: one OCP per symmetry class of maneuvers, the rest by the symmetries of
// the model (rotation by 90 degrees, mirroring) and by time reversal, re-validation of every
// primitive, and the Pivtoraiko-Kelly reduction.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <queue>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include <nlohmann/json.hpp>

#include "lattice_internal.hpp"
#include "trailercert/models/kinematics.hpp"

namespace trailercert::lattice {

// ---------------------------------------------------------------------------------------------
// Symmetries.  The spatial model is invariant under translation and rotation of the plane and
// under the mirror y -> -y with every angle (theta, beta_i, alpha, omega, u) negated; the
// heading set is closed under rotation by 90 degrees and that mirror, so the dihedral group of
// the square maps lattice vertices to lattice vertices.

std::array<int, 2> Symmetry::apply(std::array<int, 2> v) const {
  if (mirror) v[1] = -v[1];
  for (int r = 0; r < rotation; ++r) v = {-v[1], v[0]};
  return v;
}

int Symmetry::heading(const LatticeSpec& spec, int k) const {
  const auto d = apply(spec.headings.at(static_cast<std::size_t>(k)));
  for (std::size_t i = 0; i < spec.headings.size(); ++i) {
    if (spec.headings[i] == d) return static_cast<int>(i);
  }
  throw std::logic_error("heading set not closed under the symmetry");
}

int Symmetry::state(const LatticeSpec& spec, int v) const {
  if (!mirror) return v;
  const double k = -spec.vertex_curvatures.at(static_cast<std::size_t>(v));
  for (std::size_t i = 0; i < spec.vertex_curvatures.size(); ++i) {
    if (spec.vertex_curvatures[i] == k) return static_cast<int>(i);
  }
  throw std::logic_error("vertex curvatures not closed under mirroring");
}

Eigen::VectorXd Symmetry::apply(const Eigen::VectorXd& z) const {
  Eigen::VectorXd w = z;
  const Eigen::Index n = z.size() - 5;
  if (mirror) {
    w(1) = -w(1);
    w(2) = -w(2);
    for (Eigen::Index j = 3; j < n + 5; ++j) w(j) = -w(j);  // joints, alpha, omega
  }
  for (int r = 0; r < rotation; ++r) {
    const double x = w(0);
    w(0) = -w(1);
    w(1) = x;
  }
  w(2) += rotation * std::numbers::pi / 2;
  return w;
}

std::vector<Symmetry> all_symmetries() {
  std::vector<Symmetry> g;
  for (int m = 0; m < 2; ++m) {
    for (int r = 0; r < 4; ++r) g.push_back({r, m == 1});
  }
  return g;
}

double wrap_angle(double a) {
  a = std::remainder(a, 2 * std::numbers::pi);
  return a;
}

namespace {

void normalize_heading(const LatticeSpec& spec, Primitive& p) {
  // theta of the first sample equals the start heading's angle exactly (up to 2 pi k).
  const double shift = spec.heading_angle(p.start.heading) - p.z.front()(2);
  const double turns = std::round(shift / (2 * std::numbers::pi));
  if (turns != 0.0) {
    for (auto& z : p.z) z(2) += turns * 2 * std::numbers::pi;
  }
}

Primitive transformed(const LatticeSpec& spec, const Primitive& p, const Symmetry& g) {
  Primitive q = p;
  q.start = {0, 0, g.heading(spec, p.start.heading), g.state(spec, p.start.state)};
  const auto e = g.apply(std::array<int, 2>{p.end.ix, p.end.iy});
  q.end = {e[0], e[1], g.heading(spec, p.end.heading), g.state(spec, p.end.state)};
  for (auto& z : q.z) z = g.apply(z);
  if (g.mirror) {
    for (auto& u : q.u) u = -u;
  }
  normalize_heading(spec, q);
  return q;
}

}  // namespace

Primitive reversed(const LatticeSpec& spec, const Primitive& p) {
  // x_b(s) = x(S - s) solves dx/ds = -f(x, kappa): the backward model (2.13) with d = -1.
  // alpha_b(s) = alpha(S - s), so omega_b = -omega(S - s), u_b = u(S - s); the running cost
  // 1 + alpha^2 + w omega^2 + u^2 is unchanged, hence the same cost.
  Primitive b = p;
  b.direction = -p.direction;
  b.start = {0, 0, p.end.heading, p.end.state};
  b.end = {-p.end.ix, -p.end.iy, p.start.heading, p.start.state};
  const std::size_t M = p.s.size();
  const double dx = p.end.ix * spec.resolution, dy = p.end.iy * spec.resolution;
  const Eigen::Index iw = p.z.front().size() - 1;
  for (std::size_t k = 0; k < M; ++k) {
    b.s[k] = p.length - p.s[M - 1 - k];
    b.z[k] = p.z[M - 1 - k];
    b.z[k](0) -= dx;
    b.z[k](1) -= dy;
    b.z[k](iw) = -b.z[k](iw);
    b.u[k] = k + 1 < M ? p.u[M - 2 - k] : 0.0;  // u is constant on each interval
  }
  b.s.front() = 0.0;
  b.s.back() = p.length;
  normalize_heading(spec, b);
  return b;
}

namespace {

// ---------------------------------------------------------------------------------------------
// Cache: one JSON file per OCP, named by a hash of everything the solution depends on.

std::string cache_key(const VehicleGeometry& v, const LatticeSpec& s, const Eigen::VectorXd& z0,
                      const Eigen::VectorXd& z1, bool free_end) {
  std::ostringstream os;
  os.precision(17);
  os << "trailercert-lattice-ocp-v1|" << v.truck.wheelbase << ',' << v.truck.hitch_offset << ','
     << v.truck.max_steering_angle << ',' << v.truck.max_steering_rate;
  for (const auto& t : v.trailers) os << '|' << t.length << ',' << t.hitch_offset;
  os << '|' << s.max_steering_angle << ',' << s.max_steering_rate << ',' << s.max_steering_acceleration << ','
     << s.max_joint_angle << ',' << s.max_length << ',' << s.bound_margin << ',' << s.weights.alpha << ',' << s.weights.omega << ','
     << s.weights.u << ',' << s.intervals << '|' << free_end;
  for (Eigen::Index i = 0; i < z0.size(); ++i) os << ',' << z0(i);
  for (Eigen::Index i = 0; i < z1.size(); ++i) os << ',' << z1(i);
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (unsigned char c : os.str()) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::optional<OcpResult> cache_read(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    const auto j = nlohmann::json::parse(in);
    OcpResult r;
    r.solved = j.at("solved").get<bool>();
    r.status = j.at("status").get<std::string>();
    r.iterations = j.at("iterations").get<int>();
    r.cost = j.at("cost").get<double>();
    r.length = j.at("length").get<double>();
    for (const auto& z : j.at("z")) {
      const auto v = z.get<std::vector<double>>();
      r.z.emplace_back(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
    }
    r.u = j.at("u").get<std::vector<double>>();
    return r;
  } catch (const std::exception&) {
    return std::nullopt;  // a damaged cache entry is a miss
  }
}

void cache_write(const std::filesystem::path& file, const OcpResult& r) {
  nlohmann::json j{{"solved", r.solved}, {"status", r.status}, {"iterations", r.iterations},
                   {"cost", r.cost}, {"length", r.length}, {"u", r.u}};
  j["z"] = nlohmann::json::array();
  for (const auto& z : r.z) j["z"].push_back(std::vector<double>(z.data(), z.data() + z.size()));
  write_file_atomically(file, j.dump());
}

struct Solver {
  const VehicleGeometry& vehicle;
  const LatticeSpec& spec;
  const BuildOptions& options;
  BuildReport& report;

  void say(const std::string& line) const {
    if (options.progress) options.progress(line);
  }

  OcpResult solve(const Eigen::VectorXd& z0, const Eigen::VectorXd& z1, bool free_end, bool& hit,
                  const OcpResult* guess = nullptr) {
    hit = false;
    std::filesystem::path file;
    if (!options.cache_dir.empty()) {
      file = options.cache_dir / (cache_key(vehicle, spec, z0, z1, free_end) + ".json");
      if (auto r = cache_read(file)) {
        hit = true;
        ++report.cache_hits;
        return *r;
      }
    }
    const auto t0 = std::chrono::steady_clock::now();
    OcpResult r = solve_ocp(vehicle, spec, z0, z1, free_end, options.print_level, guess);
    report.seconds_solving += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    report.iterations.push_back(r.iterations);
    if (r.solved) ++report.solved;
    if (!file.empty()) {
      std::filesystem::create_directories(options.cache_dir);
      cache_write(file, r);
    }
    return r;
  }
};

std::string describe(const Maneuver& m) {
  std::ostringstream os;
  os << "heading " << m.start_heading << " -> " << m.end_heading;
  if (m.end) os << " to [" << (*m.end)[0] << ", " << (*m.end)[1] << "]";
  else os << " (free end)";
  if (m.start_state || m.end_state) os << ", state " << m.start_state << " -> " << m.end_state;
  return os.str();
}

using OrbitKey = std::tuple<int, int, int, int, int, int, int>;

OrbitKey key_of(const Maneuver& m) {
  return {m.start_heading, m.end_heading, m.end ? (*m.end)[0] : 1 << 20, m.end ? (*m.end)[1] : 1 << 20,
          m.start_state, m.end_state, m.end ? 1 : 0};
}

Maneuver image(const LatticeSpec& spec, const Maneuver& m, const Symmetry& g) {
  Maneuver q = m;
  q.start_heading = g.heading(spec, m.start_heading);
  q.end_heading = g.heading(spec, m.end_heading);
  q.start_state = g.state(spec, m.start_state);
  q.end_state = g.state(spec, m.end_state);
  if (m.end) q.end = g.apply(*m.end);
  return q;
}

}  // namespace

std::vector<int> Lattice::from(int heading, int state) const {
  std::vector<int> out;
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    if (primitives[i].start.heading == heading && primitives[i].start.state == state) out.push_back(static_cast<int>(i));
  }
  return out;
}

Lattice build_lattice(const VehicleGeometry& vehicle, const LatticeSpec& spec, const BuildOptions& options,
                      BuildReport* report_out) {
  const auto t0 = std::chrono::steady_clock::now();
  validate_spec(spec, vehicle, spec.name.empty() ? "<spec>" : spec.name);
  BuildReport report;
  Solver solver{vehicle, spec, options, report};
  Lattice lattice;
  lattice.vehicle = vehicle;
  lattice.spec = spec;
  const auto group = all_symmetries();
  std::set<OrbitKey> covered;
  std::set<std::tuple<int, int, int, int, int, int>> have;  // (start heading, state, ix, iy, end heading, state)
  std::vector<Primitive> forward;
  int orbit = 0;
  const std::size_t total = spec.maneuvers.size();
  for (std::size_t mi = 0; mi < total; ++mi) {
    const Maneuver& m = spec.maneuvers[mi];
    if (covered.count(key_of(m))) {
      ++report.symmetric_duplicates;
      solver.say("[" + std::to_string(mi + 1) + "/" + std::to_string(total) + "] " + describe(m) + ": symmetric to an earlier maneuver, skipped");
      continue;
    }
    for (const auto& g : group) covered.insert(key_of(image(spec, m, g)));
    ++report.maneuvers;
    const double th0 = spec.heading_angle(m.start_heading);
    const double th1 = th0 + wrap_angle(spec.heading_angle(m.end_heading) - th0);  // (-pi, pi) turn
    const Eigen::VectorXd z0 = vertex_vector(vehicle, spec, 0.0, 0.0, th0, m.start_state);
    Eigen::VectorXd z1 = vertex_vector(vehicle, spec, 0.0, 0.0, th1, m.end_state);
    std::array<int, 2> end{0, 0};
    bool hit = false;
    std::string how;
    OcpResult r;
    if (m.end) {
      end = *m.end;
    } else {
      // Free end position first; its end rounded to the grid fixes the maneuver.
      r = solver.solve(z0, z1, true, hit);
      how = hit ? "cache" : "Ipopt " + std::to_string(r.iterations) + " it";
      if (!r.solved) {
        report.failures.push_back({m, r.status});
        solver.say("[" + std::to_string(mi + 1) + "/" + std::to_string(total) + "] " + describe(m) + ": FAILED (free end): Ipopt " + r.status);
        continue;
      }
      end = {static_cast<int>(std::lround(r.z.back()(0) / spec.resolution)),
             static_cast<int>(std::lround(r.z.back()(1) / spec.resolution))};
    }
    z1(0) = end[0] * spec.resolution;
    z1(1) = end[1] * spec.resolution;
    const OcpResult phase1 = r;
    r = solver.solve(z0, z1, false, hit, m.end ? nullptr : &phase1);
    how += (how.empty() ? "" : ", ") + (hit ? std::string("cache") : "Ipopt " + std::to_string(r.iterations) + " it");
    Maneuver fixed = m;
    fixed.end = end;
    if (!r.solved) {
      report.failures.push_back({fixed, r.status});
      solver.say("[" + std::to_string(mi + 1) + "/" + std::to_string(total) + "] " + describe(fixed) + ": FAILED: Ipopt " + r.status);
      continue;
    }
    for (const auto& g : group) covered.insert(key_of(image(spec, fixed, g)));
    {
      std::ostringstream os;
      os.precision(4);
      os << "[" << mi + 1 << "/" << total << "] " << describe(fixed) << ": cost " << r.cost << ", length " << r.length
         << " m (" << how << ")";
      solver.say(os.str());
    }
    Primitive p;
    p.direction = 1;
    p.start = {0, 0, m.start_heading, m.start_state};
    p.end = {end[0], end[1], m.end_heading, m.end_state};
    p.cost = r.cost;
    p.length = r.length;
    p.iterations = hit ? 0 : r.iterations;
    p.origin = hit ? "cache" : "solved";
    for (std::size_t k = 0; k < r.z.size(); ++k) p.s.push_back(r.length * static_cast<double>(k) / static_cast<double>(r.z.size() - 1));
    p.z = r.z;
    p.u = r.u;
    p.orbit = orbit++;
    for (const auto& g : group) {
      Primitive q = transformed(spec, p, g);
      const auto key = std::make_tuple(q.start.heading, q.start.state, q.end.ix, q.end.iy, q.end.heading, q.end.state);
      if (have.insert(key).second) {
        if (g.rotation != 0 || g.mirror) q.origin = "symmetry of " + describe(fixed);
        forward.push_back(std::move(q));
      }
    }
  }
  for (auto& p : forward) lattice.primitives.push_back(p);
  if (spec.backward) {
    for (const auto& p : forward) {
      Primitive b = reversed(spec, p);
      b.orbit = p.orbit + orbit;  // reversal maps an orbit onto a backward orbit
      b.origin = "reverse";
      lattice.primitives.push_back(std::move(b));
    }
  }
  sort_and_number(lattice);
  for (const auto& p : lattice.primitives) {
    const Validation v = validate_primitive(lattice, p);
    report.max_endpoint_error = std::max(report.max_endpoint_error, v.endpoint_error);
    if (!v.ok) throw std::runtime_error("primitive " + std::to_string(p.id) + " fails re-validation: " + v.reason);
  }
  report.before_reduction = static_cast<int>(lattice.primitives.size());
  if (spec.reduction_factor >= 1.0) report.removed_by_reduction = reduce_lattice(lattice, spec.reduction_factor);
  report.seconds_total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (report_out) *report_out = report;
  return lattice;
}

void sort_and_number(Lattice& lattice) {
  auto key = [](const Primitive& p) {
    return std::make_tuple(-p.direction, p.start.heading, p.start.state, p.end.heading, p.end.state, p.end.ix, p.end.iy);
  };
  std::stable_sort(lattice.primitives.begin(), lattice.primitives.end(),
                   [&](const Primitive& a, const Primitive& b) { return key(a) < key(b); });
  for (std::size_t i = 0; i < lattice.primitives.size(); ++i) lattice.primitives[i].id = static_cast<int>(i);
}

// ---------------------------------------------------------------------------------------------
// Re-validation: RK4 with 20 steps per sample interval on the primitive's own controls (u
// constant on each interval, as in the OCP), from its start vertex; the end is compared with
// the end vertex.

Validation validate_primitive(const Lattice& lattice, const Primitive& p) {
  const VehicleGeometry& veh = lattice.vehicle;
  const LatticeSpec& spec = lattice.spec;
  const Eigen::Index n = static_cast<Eigen::Index>(veh.num_trailers());
  const double amax = spec.max_steering_angle > 0 ? spec.max_steering_angle : veh.truck.max_steering_angle;
  const double wmax = spec.max_steering_rate > 0 ? spec.max_steering_rate : veh.truck.max_steering_rate;
  Validation v;
  auto bound = [&](double value, double limit, const char* what) {
    const double excess = std::abs(value) - limit;
    v.max_bound_violation = std::max(v.max_bound_violation, excess);
    if (excess > 1e-6 && v.ok) {
      v.ok = false;
      v.reason = std::string(what) + " = " + std::to_string(value) + " exceeds its bound " + std::to_string(limit);
    }
  };
  auto check_state = [&](const Eigen::VectorXd& z, double u) {
    for (Eigen::Index j = 0; j < n; ++j) bound(z(3 + j), spec.max_joint_angle, "joint angle");
    bound(z(n + 3), amax, "alpha");
    bound(z(n + 4), wmax, "omega");
    bound(u, spec.max_steering_acceleration, "u");
    std::vector<double> joints(z.data() + 3, z.data() + 3 + n);
    const DomainCheck d = check_domain(veh, joints, std::tan(z(n + 3)) / veh.truck.wheelbase);
    if (!d.inside && v.ok) {
      v.ok = false;
      v.reason = "leaves the domain of definition: " + d.violated;
    }
  };
  const Eigen::VectorXd start = vertex_vector(veh, spec, 0.0, 0.0, spec.heading_angle(p.start.heading), p.start.state);
  const Eigen::VectorXd end = vertex_vector(veh, spec, p.end.ix * spec.resolution, p.end.iy * spec.resolution,
                                            spec.heading_angle(p.end.heading), p.end.state);
  // The OCP fixes the first node of a forward primitive, hence the last of a backward one.
  const Eigen::VectorXd& fixed_sample = p.direction > 0 ? p.z.front() : p.z.back();
  Eigen::VectorXd gap = fixed_sample - (p.direction > 0 ? start : end);
  gap(2) = wrap_angle(gap(2));  // headings agree modulo 2 pi
  if (gap.lpNorm<Eigen::Infinity>() > 1e-9) {
    v.ok = false;
    v.reason = "the sample fixed by the OCP is not on its vertex";
  }
  // Forward primitives are integrated from the start vertex in increasing s.  The backward model
  // is unstable in increasing s (thesis 3.4.1): any error grows along it, so its own solution
  // is integrated from the end vertex towards the start (the same ODE dz/ds = F(z, u; d = -1),
  // stepped with negative h) and the error is measured at the start vertex.
  const bool from_end = p.direction < 0;
  Eigen::VectorXd z = from_end ? end : start;
  const int sub = 20;
  const std::size_t M = p.s.size();
  for (std::size_t step = 0; step + 1 < M; ++step) {
    const std::size_t k = from_end ? M - 2 - step : step;  // interval [s_k, s_{k+1}]
    const double h = (from_end ? -1.0 : 1.0) * (p.s[k + 1] - p.s[k]) / sub;
    const double u = p.u[k];
    for (int i = 0; i < sub; ++i) {
      z = primitive_step(veh, p.direction, z, u, h);
      check_state(z, u);
    }
    const std::size_t reached = from_end ? k : k + 1;
    Eigen::VectorXd dev = z - p.z[reached];
    dev(2) = wrap_angle(dev(2));
    v.max_sample_deviation = std::max(v.max_sample_deviation, dev.lpNorm<Eigen::Infinity>());
  }
  const Eigen::VectorXd& target = from_end ? start : end;
  Eigen::VectorXd err = z - target;
  err(2) = wrap_angle(err(2));
  v.endpoint_error = err.lpNorm<Eigen::Infinity>();
  if (v.endpoint_error > spec.validation_tolerance && v.ok) {
    v.ok = false;
    std::ostringstream os;
    os << "endpoint error " << v.endpoint_error << " exceeds validation_tolerance " << spec.validation_tolerance
       << " (error vector " << err.transpose() << ")";
    v.reason = os.str();
  }
  return v;
}

// ---------------------------------------------------------------------------------------------
// Reduction (Pivtoraiko-Kelly, thesis 3.5.1): cheapest orbit first; an orbit goes when a
// bounded Dijkstra from its representative's start, over the kept primitives of the same
// direction outside the orbit, reaches its end within eta times its cost.  Deciding per orbit
// keeps the kept set symmetric.

int reduce_lattice(Lattice& lattice, double eta) {
  auto& prims = lattice.primitives;
  std::map<int, std::vector<int>> orbits;
  for (std::size_t i = 0; i < prims.size(); ++i) orbits[prims[i].orbit].push_back(static_cast<int>(i));
  std::vector<int> order;
  for (const auto& [o, members] : orbits) order.push_back(o);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return prims[static_cast<std::size_t>(orbits[a][0])].cost < prims[static_cast<std::size_t>(orbits[b][0])].cost;
  });
  std::vector<bool> kept(prims.size(), true);
  const int H = static_cast<int>(lattice.spec.headings.size());
  const int V = static_cast<int>(lattice.spec.vertex_curvatures.size());
  std::vector<std::vector<int>> by_start(static_cast<std::size_t>(H * V));
  for (std::size_t i = 0; i < prims.size(); ++i) {
    by_start[static_cast<std::size_t>(prims[i].start.heading * V + prims[i].start.state)].push_back(static_cast<int>(i));
  }
  for (int o : order) {
    const Primitive& p = prims[static_cast<std::size_t>(orbits[o][0])];
    const double limit = eta * p.cost;
    using Node = std::tuple<int, int, int, int>;
    std::map<Node, double> dist;
    using Item = std::pair<double, Node>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
    const Node s{0, 0, p.start.heading, p.start.state};
    const Node goal{p.end.ix, p.end.iy, p.end.heading, p.end.state};
    dist[s] = 0.0;
    open.push({0.0, s});
    bool replaced = false;
    while (!open.empty()) {
      const auto [d, node] = open.top();
      open.pop();
      if (d > dist[node]) continue;
      if (node == goal) {
        replaced = true;
        break;
      }
      const auto [x, y, h, st] = node;
      for (int qi : by_start[static_cast<std::size_t>(h * V + st)]) {
        const Primitive& q = prims[static_cast<std::size_t>(qi)];
        if (!kept[static_cast<std::size_t>(qi)] || q.orbit == o || q.direction != p.direction) continue;
        const double nd = d + q.cost;
        if (nd > limit) continue;
        const Node next{x + q.end.ix, y + q.end.iy, q.end.heading, q.end.state};
        auto it = dist.find(next);
        if (it == dist.end() || nd < it->second) {
          dist[next] = nd;
          open.push({nd, next});
        }
      }
    }
    if (replaced) {
      for (int i : orbits[o]) kept[static_cast<std::size_t>(i)] = false;
    }
  }
  std::vector<Primitive> out;
  for (std::size_t i = 0; i < prims.size(); ++i) {
    if (kept[i]) out.push_back(std::move(prims[i]));
  }
  const int removed = static_cast<int>(prims.size() - out.size());
  prims = std::move(out);
  sort_and_number(lattice);
  return removed;
}

}  // namespace trailercert::lattice
