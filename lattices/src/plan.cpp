// A* over the lattice (thesis Algorithm 1) with a free-space heuristic look-up table, collision
// checks of every body along every primitive, a goal region, and primitive constraints.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <numbers>
#include <queue>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "lattice_internal.hpp"

namespace trailercert::lattice {
// The types PlannerData holds (it is declared in the public header, so it has external linkage)
// live in a named namespace: a member of an anonymous-namespace type would give PlannerData
// internal linkage in part, which GCC rejects once this file shares a unity source.
namespace plan_detail {

struct Rect {
  Polygon corners;
  double xmin, ymin, xmax, ymax;
};

// One heading per orbit of the symmetry group, and for every heading a symmetry that maps it
// onto its representative: the table is computed for representatives only.
struct HeadingClasses {
  std::vector<int> representative;   // per heading
  std::vector<Symmetry> to_rep;      // per heading: to_rep[k].heading(k) == representative[k]
  std::vector<std::vector<int>> heading_map;  // [k][h] = to_rep[k].heading(h), precomputed
  std::vector<std::vector<int>> state_map;    // [k][v] = to_rep[k].state(v)
};

}  // namespace plan_detail

namespace {

using plan_detail::HeadingClasses;
using plan_detail::Rect;

constexpr float kUnreached = std::numeric_limits<float>::infinity();

std::vector<double> sample_inflation(const Lattice& lattice, const Primitive& p) {
  std::vector<double> inflate(lattice.spec.bodies.size(), 0.0);
  std::vector<double> reach(lattice.spec.bodies.size(), 0.0);
  for (std::size_t b = 0; b < reach.size(); ++b) {
    const BodyShape& s = lattice.spec.bodies[b];
    reach[b] = std::hypot(std::max(s.front, s.rear), 0.5 * s.width);
  }
  for (std::size_t i = 1; i < p.z.size(); ++i) {
    const auto a = body_poses(lattice, p.z[i - 1]), c = body_poses(lattice, p.z[i]);
    for (std::size_t b = 0; b < inflate.size() && b < a.size(); ++b) {
      const double step = std::hypot(c[b][0] - a[b][0], c[b][1] - a[b][1]) +
                          reach[b] * std::abs(std::remainder(c[b][2] - a[b][2], 2.0 * std::numbers::pi));
      inflate[b] = std::max(inflate[b], 0.5 * 1.05 * step + 1e-6);
    }
  }
  return inflate;
}

Rect make_rect(const std::array<std::array<double, 2>, 4>& c, double dx, double dy) {
  Rect r;
  r.xmin = r.ymin = 1e300;
  r.xmax = r.ymax = -1e300;
  for (const auto& p : c) {
    r.corners.push_back({p[0] + dx, p[1] + dy});
    r.xmin = std::min(r.xmin, p[0] + dx);
    r.xmax = std::max(r.xmax, p[0] + dx);
    r.ymin = std::min(r.ymin, p[1] + dy);
    r.ymax = std::max(r.ymax, p[1] + dy);
  }
  return r;
}

HeadingClasses heading_classes(const LatticeSpec& spec) {
  HeadingClasses c;
  const int H = static_cast<int>(spec.headings.size());
  c.representative.assign(static_cast<std::size_t>(H), -1);
  c.to_rep.resize(static_cast<std::size_t>(H));
  for (int k = 0; k < H; ++k) {
    for (const Symmetry& g : all_symmetries()) {
      const int image = g.heading(spec, k);
      if (c.representative[static_cast<std::size_t>(k)] < 0 || image < c.representative[static_cast<std::size_t>(k)]) {
        c.representative[static_cast<std::size_t>(k)] = image;
        c.to_rep[static_cast<std::size_t>(k)] = g;
      }
    }
  }
  for (int k = 0; k < H; ++k) {
    const Symmetry& g = c.to_rep[static_cast<std::size_t>(k)];
    std::vector<int> hm, sm;
    for (int h = 0; h < H; ++h) hm.push_back(g.heading(spec, h));
    for (int v = 0; v < static_cast<int>(spec.vertex_curvatures.size()); ++v) sm.push_back(g.state(spec, v));
    c.heading_map.push_back(std::move(hm));
    c.state_map.push_back(std::move(sm));
  }
  return c;
}

}  // namespace

struct PlannerData {
  plan_detail::HeadingClasses classes;
  std::vector<std::vector<int>> starts;               // by heading * V + state
  std::vector<std::vector<std::vector<plan_detail::Rect>>> rects;  // [primitive][sample][body] at the origin
  std::vector<std::array<double, 4>> swept_box;       // [primitive]: box around all its bodies
};

std::size_t Planner::table_index(int dx, int dy, int heading, int state) const {
  const int R = options_.heuristic_radius, W = 2 * R + 1;
  const int V = static_cast<int>(lattice_.spec.vertex_curvatures.size());
  return ((static_cast<std::size_t>(dx + R) * static_cast<std::size_t>(W) + static_cast<std::size_t>(dy + R)) *
              lattice_.spec.headings.size() + static_cast<std::size_t>(heading)) * static_cast<std::size_t>(V) +
         static_cast<std::size_t>(state);
}

Planner::Planner(const Lattice& lattice, PlanOptions options) : lattice_(lattice), options_(options) {
  const auto t0 = std::chrono::steady_clock::now();
  const LatticeSpec& spec = lattice.spec;
  const int H = static_cast<int>(spec.headings.size());
  const int V = static_cast<int>(spec.vertex_curvatures.size());
  // rho: the least cost per metre of semitrailer displacement; every path of primitives costs at
  // least rho times its end-to-end distance (triangle inequality), so rho |d| is admissible.
  rho_ = std::numeric_limits<double>::infinity();
  for (const auto& p : lattice.primitives) {
    const double d = std::hypot(p.end.ix, p.end.iy) * spec.resolution;
    if (d > 0) rho_ = std::min(rho_, p.cost / d);
  }
  if (!std::isfinite(rho_)) rho_ = 0.0;
  data_ = std::make_shared<PlannerData>();
  data_->classes = heading_classes(spec);
  data_->starts.resize(static_cast<std::size_t>(H * V));
  for (const auto& p : lattice.primitives) data_->starts[static_cast<std::size_t>(p.start.heading * V + p.start.state)].push_back(p.id);
  data_->rects.resize(lattice.primitives.size());
  data_->swept_box.resize(lattice.primitives.size());
  for (const auto& p : lattice.primitives) {
    auto& pr = data_->rects[static_cast<std::size_t>(p.id)];
    auto& box = data_->swept_box[static_cast<std::size_t>(p.id)];
    box = {1e300, 1e300, -1e300, -1e300};
    // Between two samples a point of body b travels at most |d axle| + r_b |d theta| (r_b: its
    // farthest corner from the axle), so every intermediate body lies within half of that of the
    // body at one of the two samples: each sample's rectangle is grown by half the largest such
    // step (5 % over the chord, which underestimates the arc by a second-order term).
    const std::vector<double> inflate = sample_inflation(lattice, p);
    for (const auto& z : p.z) {
      std::vector<Rect> bodies;
      for (const auto& c : body_rectangles(lattice, z, inflate)) {
        bodies.push_back(make_rect(c, 0.0, 0.0));
        box = {std::min(box[0], bodies.back().xmin), std::min(box[1], bodies.back().ymin),
               std::max(box[2], bodies.back().xmax), std::max(box[3], bodies.back().ymax)};
      }
      pr.push_back(std::move(bodies));
    }
  }
  // The look-up table: Dijkstra in free space from (0, 0, k, v) for every representative
  // heading k, over the vertices within heuristic_radius cells.
  const int R = options_.heuristic_radius;
  const int W = 2 * R + 1;
  table_.assign(static_cast<std::size_t>(H), {});
  // Every start heading gets its own table: a loaded lattice need not be closed under the
  // symmetries (reduction or editing can break that), and an admissible heuristic may not assume it.
  for (int k = 0; k < H; ++k) {
    table_[static_cast<std::size_t>(k)].resize(static_cast<std::size_t>(V));
    for (int v = 0; v < V; ++v) {
      // Dijkstra in double; the table keeps floats, each rounded down (admissible).
      const std::size_t size = static_cast<std::size_t>(W) * static_cast<std::size_t>(W) * static_cast<std::size_t>(H * V);
      std::vector<double> exact(size, std::numeric_limits<double>::infinity());
      using Item = std::pair<double, std::size_t>;
      std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
      const std::size_t s = table_index(0, 0, k, v);
      exact[s] = 0.0;
      open.push({0.0, s});
      while (!open.empty()) {
        const auto [d, i] = open.top();
        open.pop();
        if (d > exact[i]) continue;
        const int st = static_cast<int>(i % static_cast<std::size_t>(V));
        const int hd = static_cast<int>((i / static_cast<std::size_t>(V)) % static_cast<std::size_t>(H));
        const std::size_t cell = i / static_cast<std::size_t>(V * H);
        const int dx = static_cast<int>(cell / static_cast<std::size_t>(W)) - R;
        const int dy = static_cast<int>(cell % static_cast<std::size_t>(W)) - R;
        for (int pid : data_->starts[static_cast<std::size_t>(hd * V + st)]) {
          const Primitive& p = lattice.primitives[static_cast<std::size_t>(pid)];
          const int nx = dx + p.end.ix, ny = dy + p.end.iy;
          if (nx * nx + ny * ny > R * R) continue;
          const std::size_t j = table_index(nx, ny, p.end.heading, p.end.state);
          const double nd = d + p.cost;
          if (nd < exact[j]) {
            exact[j] = nd;
            open.push({nd, j});
          }
        }
      }
      std::vector<float>& dist = table_[static_cast<std::size_t>(k)][static_cast<std::size_t>(v)];
      dist.assign(size, kUnreached);
      for (std::size_t i = 0; i < size; ++i) {
        if (!std::isfinite(exact[i])) continue;
        float f = static_cast<float>(exact[i]);
        if (static_cast<double>(f) > exact[i]) f = std::nextafter(f, 0.0F);
        dist[i] = f;
      }
    }
  }
  seconds_table_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double Planner::heuristic(const Vertex& from, const Vertex& to) const {
  const double res = lattice_.spec.resolution;
  const int dxi = to.ix - from.ix, dyi = to.iy - from.iy;  // in range: scenarios are bounded (kMaxCells)
  const double dist = std::hypot(dxi, dyi) * res;
  const double euclid = rho_ * dist;
  const int R = options_.heuristic_radius;
  if (std::hypot(dxi, dyi) > R) return euclid;
  const float t = table_[static_cast<std::size_t>(from.heading)][static_cast<std::size_t>(from.state)]
                        [table_index(dxi, dyi, to.heading, to.state)];
  // The table is exact for paths that stay within the radius R; a path that leaves it reaches
  // a vertex at distance > R res and comes back, so it costs at least rho (2 R res - |d|).
  const double outside = rho_ * (2.0 * R * res - dist);
  const double within = t == kUnreached ? outside : std::min(static_cast<double>(t), outside);
  return std::max(euclid, within);
}

namespace {

struct Key {
  int ix, iy, heading, state, last, dir, dwell;
  bool operator==(const Key&) const = default;
};
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    std::size_t h = static_cast<std::size_t>(k.ix) * 73856093u ^ static_cast<std::size_t>(k.iy) * 19349663u;
    h ^= (static_cast<std::size_t>(k.heading) << 1) * 83492791u ^ static_cast<std::size_t>(k.state) * 2654435761u;
    h ^= static_cast<std::size_t>(k.last + 1) * 1000003u ^ static_cast<std::size_t>(k.dir + 1) * 7919u ^
         static_cast<std::size_t>(k.dwell) * 104729u;
    return h;
  }
};

Vertex nearest_vertex(const LatticeSpec& spec, const Pose& p) {
  Vertex v{static_cast<int>(std::lround(p.x / spec.resolution)), static_cast<int>(std::lround(p.y / spec.resolution)), 0, 0};
  double best = 1e300;
  for (int k = 0; k < static_cast<int>(spec.headings.size()); ++k) {
    const double e = std::abs(wrap_angle(spec.heading_angle(k) - p.theta));
    if (e < best) {
      best = e;
      v.heading = k;
    }
  }
  return v;
}

}  // namespace

PlanResult Planner::plan(const Scenario& sc, const Constraints& constraints) const {
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const LatticeSpec& spec = lattice_.spec;
  const double res = spec.resolution;
  PlanResult out;
  // Grid cells are ints and their squares are taken in doubles: 10^7 cells is far from overflow.
  for (const auto& [key, value] : {std::pair{"start.x", sc.start.x}, std::pair{"start.y", sc.start.y},
                                   std::pair{"goal.x", sc.goal.x}, std::pair{"goal.y", sc.goal.y}}) {
    if (!(std::abs(value / res) <= 1e7)) {
      throw InputError("<scenario>", key, std::to_string(value),
                       "must lie within 10^7 grid cells (" + std::to_string(1e7 * res) + " m) of the origin");
    }
  }
  // Workspace: the scenario's bounds, or the box around start, goal and obstacles plus 40 m.
  std::array<double, 4> bounds{};
  if (sc.bounds) {
    bounds = *sc.bounds;
  } else {
    bounds = {std::min(sc.start.x, sc.goal.x), std::min(sc.start.y, sc.goal.y), std::max(sc.start.x, sc.goal.x),
              std::max(sc.start.y, sc.goal.y)};
    for (const auto& o : sc.obstacles) {
      for (const auto& p : o) {
        bounds = {std::min(bounds[0], p[0]), std::min(bounds[1], p[1]), std::max(bounds[2], p[0]), std::max(bounds[3], p[1])};
      }
    }
    bounds = {bounds[0] - 40, bounds[1] - 40, bounds[2] + 40, bounds[3] + 40};
  }
  struct ObstacleBox {
    const Polygon* poly;
    double xmin, ymin, xmax, ymax;
  };
  std::vector<ObstacleBox> obstacles;
  Polygon scratch;
  scratch.reserve(4);
  for (const auto& o : sc.obstacles) {
    ObstacleBox b{&o, 1e300, 1e300, -1e300, -1e300};
    for (const auto& p : o) {
      b.xmin = std::min(b.xmin, p[0]);
      b.xmax = std::max(b.xmax, p[0]);
      b.ymin = std::min(b.ymin, p[1]);
      b.ymax = std::max(b.ymax, p[1]);
    }
    obstacles.push_back(b);
  }
  auto rect_free = [&](const Rect& r0, double dx, double dy) {
    if (r0.xmin + dx < bounds[0] || r0.xmax + dx > bounds[2] || r0.ymin + dy < bounds[1] || r0.ymax + dy > bounds[3]) return false;
    for (const auto& o : obstacles) {
      if (r0.xmax + dx < o.xmin || r0.xmin + dx > o.xmax || r0.ymax + dy < o.ymin || r0.ymin + dy > o.ymax) continue;
      Polygon& moved = scratch;  // reused: no allocation per test
      moved.assign(r0.corners.begin(), r0.corners.end());
      for (auto& p : moved) {
        p[0] += dx;
        p[1] += dy;
      }
      if (convex_intersect(moved, *o.poly)) return false;
    }
    return true;
  };
  std::unordered_map<long long, bool> edge_free;  // (cell, primitive) -> collision free
  auto primitive_free = [&](int ix, int iy, int pid) {
    const long long key = ((static_cast<long long>(ix) + (1 << 20)) << 42) ^ ((static_cast<long long>(iy) + (1 << 20)) << 20) ^ pid;
    const auto it = edge_free.find(key);
    if (it != edge_free.end()) return it->second;
    // Whole-primitive box first: inside the bounds and apart from every obstacle's box means
    // free without looking at the samples (most edges in open space).
    const auto& box = data_->swept_box[static_cast<std::size_t>(pid)];
    const double bx0 = box[0] + ix * res, by0 = box[1] + iy * res, bx1 = box[2] + ix * res, by1 = box[3] + iy * res;
    if (bx0 >= bounds[0] && by0 >= bounds[1] && bx1 <= bounds[2] && by1 <= bounds[3] &&
        std::none_of(obstacles.begin(), obstacles.end(), [&](const ObstacleBox& o) {
          return !(bx1 < o.xmin || bx0 > o.xmax || by1 < o.ymin || by0 > o.ymax);
        })) {
      edge_free.emplace(key, true);
      return true;
    }
    bool ok = true;
    for (const auto& sample : data_->rects[static_cast<std::size_t>(pid)]) {
      for (const auto& r : sample) {
        if (!rect_free(r, ix * res, iy * res)) {
          ok = false;
          break;
        }
      }
      if (!ok) break;
    }
    edge_free.emplace(key, ok);
    return ok;
  };

  const Vertex start = nearest_vertex(spec, sc.start);
  std::vector<Vertex> goals{nearest_vertex(spec, sc.goal)};
  if (sc.goal_position_tolerance > 0 || sc.goal_heading_tolerance > 0) {
    const int r = static_cast<int>(std::ceil(sc.goal_position_tolerance / res));
    for (int dx = -r; dx <= r; ++dx) {
      for (int dy = -r; dy <= r; ++dy) {
        const int ix = goals[0].ix + dx, iy = goals[0].iy + dy;
        if (std::hypot(ix * res - sc.goal.x, iy * res - sc.goal.y) > sc.goal_position_tolerance) continue;
        for (int k = 0; k < static_cast<int>(spec.headings.size()); ++k) {
          if (std::abs(wrap_angle(spec.heading_angle(k) - sc.goal.theta)) > sc.goal_heading_tolerance) continue;
          const Vertex g{ix, iy, k, 0};
          if (!(g == goals[0])) goals.push_back(g);
        }
      }
    }
  }
  // The start must be free: a plan from inside an obstacle means nothing.
  {
    Eigen::VectorXd z0 = vertex_vector(lattice_.vehicle, spec, start.ix * res, start.iy * res, spec.heading_angle(start.heading), 0);
    for (const auto& c : body_rectangles(lattice_, z0)) {
      if (!rect_free(make_rect(c, 0.0, 0.0), 0.0, 0.0)) {
        out.reason = "the start configuration collides with an obstacle or leaves the bounds";
        out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return out;
      }
    }
  }
  auto h_of = [&](const Vertex& v) {
    if (!options_.use_heuristic) return 0.0;
    double best = std::numeric_limits<double>::infinity();
    for (const auto& g : goals) best = std::min(best, heuristic(v, g));
    return best;
  };
  auto is_goal = [&](const Vertex& v) {
    return std::any_of(goals.begin(), goals.end(), [&](const Vertex& g) { return g == v; });
  };

  std::vector<bool> allowed(lattice_.primitives.size(), !constraints.allowed.has_value());
  if (constraints.allowed) {
    for (int id : *constraints.allowed) allowed[static_cast<std::size_t>(id)] = true;
  }
  std::unordered_set<long long> forbidden;
  for (const auto& f : constraints.forbidden) forbidden.insert(static_cast<long long>(f[0]) * 1000003LL + f[1]);
  // The last primitive matters only when it opens some forbidden succession: other ids are
  // folded into -1, which keeps the state space small without losing optimality.
  std::vector<bool> opens(lattice_.primitives.size(), false);
  for (const auto& f : constraints.forbidden) opens[static_cast<std::size_t>(f[0])] = true;
  const bool track_last = !constraints.forbidden.empty();
  const int dwell = constraints.min_dwell;

  struct Node {
    Key key;
    double g;
    int parent;
    int primitive;
  };
  std::vector<Node> nodes;
  nodes.reserve(1 << 16);
  std::unordered_map<Key, int, KeyHash> index;
  index.reserve(1 << 16);
  // (f, -g, node): among equal f the deeper node first, which shortens plateaus of equal f.
  using Item = std::tuple<double, double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const Key k0{start.ix, start.iy, start.heading, start.state, -1, 0, dwell};
  nodes.push_back({k0, 0.0, -1, -1});
  index[k0] = 0;
  open.push({h_of(start), 0.0, 0});
  int found = -1;
  while (!open.empty()) {
    const auto [f, neg_g, ni] = open.top();
    (void)neg_g;
    open.pop();
    const Node cur = nodes[static_cast<std::size_t>(ni)];
    const Vertex cv{cur.key.ix, cur.key.iy, cur.key.heading, cur.key.state};
    if (f > cur.g + h_of(cv) + 1e-9) continue;  // stale entry
    if (is_goal(cv)) {
      found = ni;
      break;
    }
    if (++out.expansions > options_.max_expansions) {
      out.reason = "expansion limit reached (" + std::to_string(options_.max_expansions) + ")";
      break;
    }
    for (int pid : data_->starts[static_cast<std::size_t>(cur.key.heading * static_cast<int>(spec.vertex_curvatures.size()) + cur.key.state)]) {
      if (!allowed[static_cast<std::size_t>(pid)]) continue;
      if (track_last && cur.key.last >= 0 && forbidden.count(static_cast<long long>(cur.key.last) * 1000003LL + pid)) continue;
      const Primitive& p = lattice_.primitives[static_cast<std::size_t>(pid)];
      int ndir = 0, ndwell = 0;
      if (dwell > 0) {
        // After a change of direction at least min_dwell primitives before the next change.
        if (cur.key.dir != 0 && p.direction != cur.key.dir) {
          if (cur.key.dwell < dwell) continue;
          ndwell = 1;
        } else {
          ndwell = std::min(cur.key.dwell + 1, dwell);
        }
        ndir = p.direction;
      }
      const Key nk{cur.key.ix + p.end.ix, cur.key.iy + p.end.iy, p.end.heading, p.end.state, track_last && opens[static_cast<std::size_t>(pid)] ? pid : -1, ndir, ndwell};
      const double ng = cur.g + p.cost;
      const auto it = index.find(nk);
      if (it != index.end() && nodes[static_cast<std::size_t>(it->second)].g <= ng) continue;
      if (!primitive_free(cur.key.ix, cur.key.iy, pid)) continue;
      const Vertex nv{nk.ix, nk.iy, nk.heading, nk.state};
      if (it == index.end()) {
        index[nk] = static_cast<int>(nodes.size());
        nodes.push_back({nk, ng, ni, pid});
        open.push({ng + h_of(nv), -ng, static_cast<int>(nodes.size() - 1)});
      } else {
        // A better path to a known node (also a closed one: the heuristic is admissible but not
        // necessarily consistent, so closed nodes are reopened).
        Node& n = nodes[static_cast<std::size_t>(it->second)];
        n.g = ng;
        n.parent = ni;
        n.primitive = pid;
        open.push({ng + h_of(nv), -ng, it->second});
      }
    }
  }
  if (found >= 0) {
    out.found = true;
    out.cost = nodes[static_cast<std::size_t>(found)].g;
    for (int i = found; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent) {
      const Node& n = nodes[static_cast<std::size_t>(i)];
      out.vertices.push_back({n.key.ix, n.key.iy, n.key.heading, n.key.state});
      if (n.primitive >= 0) out.primitives.push_back(n.primitive);
    }
    std::reverse(out.vertices.begin(), out.vertices.end());
    std::reverse(out.primitives.begin(), out.primitives.end());
  } else if (out.reason.empty()) {
    out.reason = "no plan: the goal is unreachable from the start within the bounds (" + std::to_string(out.expansions) +
                 " expansions)";
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.cpu_seconds = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  out.seconds_heuristic = seconds_table_;
  return out;
}

}  // namespace trailercert::lattice
