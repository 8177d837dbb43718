// The lattice module: primitives (dynamics, bounds, vertices, reversal, symmetry, cache,
// failures), reduction, A* optimality against exhaustive Dijkstra, constraints, files.
#include <cmath>
#include <algorithm>
#include <filesystem>
#include <functional>
#include <unistd.h>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "trailercert/lattices.hpp"
#include "trailercert/models.hpp"

namespace {

namespace fs = std::filesystem;
namespace lat = trailercert::lattice;
using trailercert::InputError;

const std::string kData = TRAILERCERT_LATTICE_TEST_DATA;
const std::string kTruck = std::string(TRAILERCERT_VEHICLES_DIR) + "/truck-dolly-trailer.yaml";

double wrap(double a) { return std::remainder(a, 2 * std::numbers::pi); }

// The tiny lattice, solved once per process (about 0.1 s in Release) and cached for the other
// test processes (see tests/lattices/CMakeLists.txt).
const lat::Lattice& tiny() {
  static const lat::Lattice l = [] {
    const auto v = trailercert::load_vehicle(kTruck);
    const auto spec = lat::load_spec(kData + "/tiny.yaml");
    lat::BuildReport report;
    lat::BuildOptions options;
    options.cache_dir = TRAILERCERT_LATTICE_TEST_CACHE;
    lat::Lattice built = lat::build_lattice(v, spec, options, &report);
    EXPECT_TRUE(report.failures.empty());
    return built;
  }();
  return l;
}

int heading_of(const lat::LatticeSpec& spec, int a, int b) {
  for (std::size_t i = 0; i < spec.headings.size(); ++i) {
    if (spec.headings[i][0] == a && spec.headings[i][1] == b) return static_cast<int>(i);
  }
  return -1;
}

const lat::Primitive* find(const lat::Lattice& l, int dir, const lat::Vertex& start, const lat::Vertex& end) {
  for (const auto& p : l.primitives) {
    if (p.direction == dir && p.start == start && p.end == end) return &p;
  }
  return nullptr;
}

TEST(Primitives, DynamicsBoundsAndVertices) {
  const lat::Lattice& l = tiny();
  // 5 maneuvers; the straight ones have orbits of 4 or 8, the turns of 8, all doubled by reversal.
  ASSERT_GE(l.primitives.size(), 60u);
  const double amax = l.vehicle.truck.max_steering_angle;
  for (const auto& p : l.primitives) {
    SCOPED_TRACE("primitive " + std::to_string(p.id));
    const lat::Validation v = lat::validate_primitive(l, p);
    EXPECT_TRUE(v.ok) << v.reason;
    EXPECT_LT(v.endpoint_error, l.spec.validation_tolerance);
    EXPECT_LT(v.max_sample_deviation, l.spec.validation_tolerance);  // dynamics residual
    EXPECT_LE(v.max_bound_violation, 1e-6);
    EXPECT_EQ(p.start.ix, 0);
    EXPECT_EQ(p.start.iy, 0);
    // The sample fixed by the OCP sits exactly on its vertex; the other within the tolerance.
    const Eigen::VectorXd zs = lat::vertex_vector(l.vehicle, l.spec, 0, 0, l.spec.heading_angle(p.start.heading), p.start.state);
    const Eigen::VectorXd ze = lat::vertex_vector(l.vehicle, l.spec, p.end.ix * l.spec.resolution, p.end.iy * l.spec.resolution,
                                                  l.spec.heading_angle(p.end.heading), p.end.state);
    Eigen::VectorXd ds = p.z.front() - zs, de = p.z.back() - ze;
    ds(2) = wrap(ds(2));
    de(2) = wrap(de(2));
    EXPECT_LT(std::max(ds.lpNorm<Eigen::Infinity>(), de.lpNorm<Eigen::Infinity>()), l.spec.validation_tolerance);
    EXPECT_LT(std::min(ds.lpNorm<Eigen::Infinity>(), de.lpNorm<Eigen::Infinity>()), 1e-9);
    for (std::size_t k = 0; k < p.z.size(); ++k) {
      EXPECT_LE(std::abs(p.z[k](5)), amax);
      EXPECT_LE(std::abs(p.z[k](3)), l.spec.max_joint_angle);
      EXPECT_LE(std::abs(p.z[k](4)), l.spec.max_joint_angle);
    }
    EXPECT_GE(p.cost, p.length - 1e-9);  // running cost >= 1 per metre
  }
}

TEST(Ocp, StraightLineIsTheAnalyticOptimum) {
  // From (0, 0, 0) to (7, 0, 0), all straight: alpha = omega = u = 0 is feasible and the running
  // cost is >= 1 per metre with equality only there, so S = 7 and J = 7.
  const auto v = trailercert::load_vehicle(kTruck);
  const auto spec = lat::load_spec(kData + "/tiny.yaml");
  const Eigen::VectorXd z0 = lat::vertex_vector(v, spec, 0, 0, 0, 0);
  const Eigen::VectorXd z1 = lat::vertex_vector(v, spec, 7, 0, 0, 0);
  const lat::OcpResult r = lat::solve_ocp(v, spec, z0, z1, false);
  ASSERT_TRUE(r.solved) << r.status;
  EXPECT_NEAR(r.length, 7.0, 1e-6);
  EXPECT_NEAR(r.cost, 7.0, 1e-6);
  for (const auto& z : r.z) EXPECT_NEAR(z(5), 0.0, 1e-6);
  // A 45 degree turn with a free end: the end heading and shape are met, the position is free.
  const Eigen::VectorXd zt = lat::vertex_vector(v, spec, 0, 0, std::numbers::pi / 4, 0);
  const lat::OcpResult t = lat::solve_ocp(v, spec, z0, zt, true);
  ASSERT_TRUE(t.solved) << t.status;
  EXPECT_NEAR(t.z.back()(2), std::numbers::pi / 4, 1e-9);
  EXPECT_NEAR(t.z.back()(3), 0.0, 1e-9);
  EXPECT_GT(t.z.back()(0), 5.0);
  EXPECT_GT(t.z.back()(1), 1.0);
  EXPECT_GT(t.iterations, 0);
}

TEST(Primitives, CurvedVertexStatesMirrorAndValidate) {
  // Vertex states at circular equilibria kappa = +-0.05: the mirror maps one onto the other.
  const auto v = trailercert::load_vehicle(kTruck);
  auto spec = lat::load_spec(kData + "/tiny.yaml");
  spec.vertex_curvatures = {0.0, 0.05, -0.05};
  spec.backward = false;
  spec.maneuvers = {lat::Maneuver{0, 2, std::nullopt, 0, 1}};
  lat::BuildReport report;
  const lat::Lattice l = lat::build_lattice(v, spec, {}, &report);
  ASSERT_TRUE(report.failures.empty());
  ASSERT_EQ(l.primitives.size(), 8u);
  const auto eq = trailercert::circular_equilibrium(v, 0.05);
  ASSERT_TRUE(eq.has_value());
  for (const auto& p : l.primitives) {
    const lat::Validation val = lat::validate_primitive(l, p);
    EXPECT_TRUE(val.ok) << val.reason;
    EXPECT_EQ(p.start.state, 0);
    ASSERT_NE(p.end.state, 0);
    const double sign = p.end.state == 1 ? 1.0 : -1.0;
    // A left turn (end heading counter-clockwise of the start) ends in the left equilibrium.
    const double turn = wrap(l.spec.heading_angle(p.end.heading) - l.spec.heading_angle(p.start.heading));
    EXPECT_GT(turn * sign, 0.0) << p.id;
    EXPECT_NEAR(p.z.back()(5), sign * std::atan(0.05 * v.truck.wheelbase), 1e-9);
    EXPECT_NEAR(p.z.back()(3), sign * eq->joints[0], 1e-9);
  }
}

TEST(Primitives, BackwardIsTheExactTimeReversal) {
  const lat::Lattice& l = tiny();
  int checked = 0;
  for (const auto& b : l.primitives) {
    if (b.direction > 0) continue;
    const lat::Primitive* f = find(l, +1, {0, 0, b.end.heading, b.end.state}, {-b.end.ix, -b.end.iy, b.start.heading, b.start.state});
    ASSERT_NE(f, nullptr) << "backward primitive " << b.id << " has no forward twin";
    EXPECT_EQ(b.cost, f->cost);
    EXPECT_EQ(b.length, f->length);
    const std::size_t M = b.z.size();
    ASSERT_EQ(M, f->z.size());
    for (std::size_t k = 0; k < M; ++k) {
      const Eigen::VectorXd& fz = f->z[M - 1 - k];
      const Eigen::VectorXd& bz = b.z[k];
      double worst = 0.0;
      for (Eigen::Index i = 0; i < 7; ++i) {
        double expect = fz(i);
        if (i == 0) expect -= f->end.ix * l.spec.resolution;
        if (i == 1) expect -= f->end.iy * l.spec.resolution;
        if (i == 6) expect = -expect;  // omega
        const double d = i == 2 ? wrap(bz(i) - expect) : bz(i) - expect;
        worst = std::max(worst, std::abs(d));
      }
      EXPECT_LT(worst, 1e-12);
      EXPECT_NEAR(b.s[k], f->length - f->s[M - 1 - k], 1e-12);
      if (k + 1 < M) {
        EXPECT_EQ(b.u[k], f->u[M - 2 - k]);
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked * 2, static_cast<int>(l.primitives.size()));
}

TEST(Primitives, MirrorAndRotationImagesExist) {
  const lat::Lattice& l = tiny();
  for (const auto& p : l.primitives) {
    const auto& hs = l.spec.headings[static_cast<std::size_t>(p.start.heading)];
    const auto& he = l.spec.headings[static_cast<std::size_t>(p.end.heading)];
    const lat::Primitive* m = find(l, p.direction, {0, 0, heading_of(l.spec, hs[0], -hs[1]), 0},
                                   {p.end.ix, -p.end.iy, heading_of(l.spec, he[0], -he[1]), 0});
    const lat::Primitive* r = find(l, p.direction, {0, 0, heading_of(l.spec, -hs[1], hs[0]), 0},
                                   {-p.end.iy, p.end.ix, heading_of(l.spec, -he[1], he[0]), 0});
    ASSERT_NE(m, nullptr) << p.id;
    ASSERT_NE(r, nullptr) << p.id;
    EXPECT_EQ(m->cost, p.cost);
    EXPECT_EQ(r->cost, p.cost);
    // The mirror negates y, theta, the joint angles and the steering.
    EXPECT_NEAR(m->z.back()(1), -p.z.back()(1), 1e-9);
    EXPECT_NEAR(m->z[m->z.size() / 2](5), -p.z[p.z.size() / 2](5), 1e-12);
  }
}

TEST(Primitives, CacheHitSkipsIpopt) {
  const fs::path dir = fs::temp_directory_path() / ("trailercert-lattice-cache-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const auto v = trailercert::load_vehicle(kTruck);
  auto spec = lat::load_spec(kData + "/tiny.yaml");
  spec.maneuvers.resize(2);
  lat::BuildOptions o;
  o.cache_dir = dir;
  lat::BuildReport first, second;
  const lat::Lattice a = lat::build_lattice(v, spec, o, &first);
  const lat::Lattice b = lat::build_lattice(v, spec, o, &second);
  EXPECT_GT(first.iterations.size(), 0u);
  EXPECT_EQ(first.cache_hits, 0);
  EXPECT_EQ(second.iterations.size(), 0u);  // no Ipopt run
  EXPECT_EQ(second.cache_hits, static_cast<int>(first.iterations.size()));
  ASSERT_EQ(a.primitives.size(), b.primitives.size());
  for (std::size_t i = 0; i < a.primitives.size(); ++i) {
    EXPECT_EQ(a.primitives[i].cost, b.primitives[i].cost);
    EXPECT_EQ(a.primitives[i].z, b.primitives[i].z);  // bit for bit
  }
  // A different cost weight is a different OCP: a miss.
  spec.weights.omega = 5.0;
  lat::BuildReport third;
  (void)lat::build_lattice(v, spec, o, &third);
  EXPECT_EQ(third.cache_hits, 0);
  fs::remove_all(dir);
}

TEST(Primitives, InfeasibleManeuverIsReportedWithIpoptStatus) {
  const auto v = trailercert::load_vehicle(kTruck);
  auto spec = lat::load_spec(kData + "/tiny.yaml");
  spec.backward = false;
  spec.maneuvers = {lat::Maneuver{0, 0, std::array<int, 2>{2, 3}, 0, 0}};  // 3 m sideways in 2 m
  lat::BuildReport report;
  const lat::Lattice l = lat::build_lattice(v, spec, {}, &report);
  ASSERT_EQ(report.failures.size(), 1u);
  EXPECT_NE(report.failures[0].status, "SUCCESS");
  EXPECT_FALSE(report.failures[0].status.empty());
  EXPECT_TRUE(l.primitives.empty());
}

// A hand-made lattice (no Ipopt): straight primitives along +x of 1, 2 and 3 cells.
lat::Lattice synthetic(double cost3) {
  lat::Lattice l;
  l.vehicle = trailercert::load_vehicle(kTruck);
  l.spec = lat::load_spec(kData + "/tiny.yaml");
  auto add = [&](int cells, double cost) {
    lat::Primitive p;
    p.direction = 1;
    p.start = {0, 0, 0, 0};
    p.end = {cells, 0, 0, 0};
    p.cost = cost;
    p.length = cells;
    p.orbit = static_cast<int>(l.primitives.size());
    for (int k = 0; k <= 1; ++k) {
      Eigen::VectorXd z = Eigen::VectorXd::Zero(7);
      z(0) = k * cells;
      p.z.push_back(z);
      p.s.push_back(k * cells);
      p.u.push_back(0.0);
    }
    p.id = static_cast<int>(l.primitives.size());
    l.primitives.push_back(p);
  };
  add(1, 1.0);
  add(2, 2.0);
  add(3, cost3);
  return l;
}

TEST(Reduction, DropsPrimitivesReplacedWithinEta) {
  lat::Lattice a = synthetic(3.0);
  EXPECT_EQ(lat::reduce_lattice(a, 1.0), 2);  // 2 = 1 + 1 and 3 = 1 + 1 + 1 at equal cost
  ASSERT_EQ(a.primitives.size(), 1u);
  EXPECT_EQ(a.primitives[0].end.ix, 1);
  lat::Lattice b = synthetic(2.5);  // 3 cells for 2.5 < 3 = three unit steps
  EXPECT_EQ(lat::reduce_lattice(b, 1.1), 1);  // only the 2-cell one goes
  lat::Lattice c = synthetic(2.5);
  EXPECT_EQ(lat::reduce_lattice(c, 1.25), 2);  // three unit steps: 3 <= 1.25 * 2.5
  EXPECT_EQ(c.primitives.size(), 1u);
}

TEST(Reduction, DefaultLatticeReductionKeepsSymmetry) {
  lat::Lattice l = tiny();
  const std::size_t before = l.primitives.size();
  const int removed = lat::reduce_lattice(l, 1.5);
  EXPECT_EQ(before - l.primitives.size(), static_cast<std::size_t>(removed));
  // The kept set is still closed under the mirror.
  for (const auto& p : l.primitives) {
    const auto& hs = l.spec.headings[static_cast<std::size_t>(p.start.heading)];
    const auto& he = l.spec.headings[static_cast<std::size_t>(p.end.heading)];
    EXPECT_NE(find(l, p.direction, {0, 0, heading_of(l.spec, hs[0], -hs[1]), 0},
                   {p.end.ix, -p.end.iy, heading_of(l.spec, he[0], -he[1]), 0}), nullptr);
  }
}

lat::Scenario random_map(std::mt19937& rng) {
  lat::Scenario sc;
  sc.start = {0, 0, 0};
  sc.goal = {36, 6, 0};
  sc.goal_position_tolerance = 4.0;
  sc.goal_heading_tolerance = 0.8;
  sc.bounds = std::array<double, 4>{-14, -26, 60, 26};
  std::uniform_real_distribution<double> x(5, 45), y(-24, 24), size(1, 4);
  for (int i = 0; i < 4; ++i) {
    const double cx = x(rng), cy = y(rng), s = size(rng);
    if (std::abs(cy) < 4 && (cx < 25)) continue;  // keep the start area free
    sc.obstacles.push_back({{cx - s, cy - s}, {cx + s, cy - s}, {cx + s, cy + s}, {cx - s, cy + s}});
  }
  return sc;
}

TEST(Planner, AStarEqualsExhaustiveDijkstraOnRandomMaps) {
  const lat::Lattice& l = tiny();
  const lat::Planner astar(l);
  lat::PlanOptions o;
  o.use_heuristic = false;
  const lat::Planner dijkstra(l, o);
  std::mt19937 rng(20261213);
  int found = 0;
  for (int trial = 0; trial < 4; ++trial) {
    const lat::Scenario sc = random_map(rng);
    const lat::PlanResult a = astar.plan(sc);
    const lat::PlanResult d = dijkstra.plan(sc);
    ASSERT_EQ(a.found, d.found) << trial;
    if (!a.found) continue;
    ++found;
    EXPECT_NEAR(a.cost, d.cost, 1e-9) << trial;
    EXPECT_LE(a.expansions, d.expansions);
    // The plan is connected: each primitive starts where the previous one ended.
    ASSERT_EQ(a.vertices.size(), a.primitives.size() + 1);
    double sum = 0;
    for (std::size_t i = 0; i < a.primitives.size(); ++i) {
      const auto& p = l.primitives[static_cast<std::size_t>(a.primitives[i])];
      EXPECT_EQ(a.vertices[i].heading, p.start.heading);
      EXPECT_EQ(a.vertices[i + 1].ix, a.vertices[i].ix + p.end.ix);
      EXPECT_EQ(a.vertices[i + 1].iy, a.vertices[i].iy + p.end.iy);
      sum += p.cost;
    }
    EXPECT_NEAR(sum, a.cost, 1e-9);
    EXPECT_LE(astar.heuristic(a.vertices.front(), a.vertices.back()), a.cost + 1e-9);  // admissible
  }
  EXPECT_GE(found, 2);
}

TEST(Planner, HeuristicIsAdmissibleInFreeSpace) {
  const lat::Lattice& l = tiny();
  const lat::Planner astar(l);
  lat::PlanOptions o;
  o.use_heuristic = false;
  const lat::Planner dijkstra(l, o);
  // From every start heading class (the table is built for representatives and mapped by
  // symmetry), to random goals: the heuristic never exceeds the true cost, and A* is optimal.
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> cell(-20, 20), heading(0, 7);
  int checked = 0;
  for (int trial = 0; trial < 24; ++trial) {
    lat::Scenario sc;
    const int h0 = 2 * (trial % 8);  // the tiny lattice reaches the even headings
    sc.start = {0, 0, l.spec.heading_angle(h0)};
    const int h = 2 * heading(rng);
    sc.goal = {static_cast<double>(cell(rng)), static_cast<double>(cell(rng)), l.spec.heading_angle(h)};
    sc.bounds = std::array<double, 4>{-36, -36, 36, 36};
    const lat::PlanResult d = dijkstra.plan(sc);
    if (!d.found) continue;
    ++checked;
    EXPECT_LE(astar.heuristic(d.vertices.front(), d.vertices.back()), d.cost + 1e-9) << trial;
    const lat::PlanResult a = astar.plan(sc);
    ASSERT_TRUE(a.found) << trial;
    EXPECT_NEAR(a.cost, d.cost, 1e-9) << trial;
  }
  EXPECT_GE(checked, 12);
}

TEST(Planner, UnreachableGoalIsReported) {
  const lat::Lattice& l = tiny();
  const lat::Planner planner(l);
  lat::Scenario sc;
  sc.start = {0, 0, 0};
  sc.goal = {40, 0, 0};
  sc.bounds = std::array<double, 4>{-14, -20, 60, 20};
  sc.obstacles.push_back({{30, -20}, {32, -20}, {32, 20}, {30, 20}});  // a wall across the road
  const lat::PlanResult r = planner.plan(sc);
  EXPECT_FALSE(r.found);
  EXPECT_NE(r.reason.find("unreachable"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.primitives.empty());
}

TEST(Planner, CollisionsAndBodies) {
  const lat::Lattice& l = tiny();
  const Eigen::VectorXd z = lat::vertex_vector(l.vehicle, l.spec, 0, 0, 0, 0);
  const auto rects = lat::body_rectangles(l, z);
  ASSERT_EQ(rects.size(), 3u);
  // Straight vehicle along +x: the truck's axle at L3 + L2 + M1 = 13.6 m ahead of the trailer's.
  EXPECT_NEAR(rects[0][0][0], 8.0 + 3.9 + 1.7 + 5.9, 1e-12);
  EXPECT_NEAR(rects[2][1][0], -2.0, 1e-12);
  const lat::Polygon square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(lat::convex_intersect(square, {{0.5, 0.5}, {2, 0.5}, {2, 2}}));
  EXPECT_FALSE(lat::convex_intersect(square, {{1.1, 0}, {2, 0}, {2, 1}}));
  EXPECT_TRUE(lat::convex_intersect(square, {{1.2, 0.5}, {0.5, 1.2}, {1.5, 1.5}}));   // contains the corner (1, 1)
  EXPECT_FALSE(lat::convex_intersect(square, {{1.6, 0.5}, {0.5, 1.6}, {1.5, 1.5}}));  // only the diagonal axis separates
}

TEST(Planner, ConstraintsAreObeyedAndPlansStayOptimalAmongThem) {
  const lat::Lattice& l = tiny();
  const lat::Planner astar(l);
  lat::PlanOptions o;
  o.use_heuristic = false;
  const lat::Planner dijkstra(l, o);
  // Turn around in a narrow box: needs direction changes.
  lat::Scenario sc;
  sc.start = {0, 0, 0};
  sc.goal = {0, 0, std::numbers::pi / 2};
  sc.goal_position_tolerance = 3;
  sc.bounds = std::array<double, 4>{-16, -22, 42, 30};
  const lat::PlanResult free = astar.plan(sc);
  ASSERT_TRUE(free.found) << free.reason;
  // Forbid the first succession of the free plan, and all uses of its most used primitive pair.
  ASSERT_GE(free.primitives.size(), 2u);
  lat::Constraints c;
  c.forbidden.push_back({free.primitives[0], free.primitives[1]});
  c.min_dwell = 3;
  const lat::PlanResult cons = astar.plan(sc, c);
  const lat::PlanResult cons_d = dijkstra.plan(sc, c);
  ASSERT_TRUE(cons.found) << cons.reason;
  ASSERT_TRUE(cons_d.found);
  EXPECT_NEAR(cons.cost, cons_d.cost, 1e-9);  // optimal among the plans that obey them
  EXPECT_GE(cons.cost, free.cost - 1e-9);
  EXPECT_NE(cons.primitives, free.primitives);  // the constraint binds: the free plan breaks it
  for (std::size_t i = 1; i < cons.primitives.size(); ++i) {
    EXPECT_FALSE(cons.primitives[i - 1] == c.forbidden[0][0] && cons.primitives[i] == c.forbidden[0][1]);
  }
  // Dwell: every maximal same-direction run between two changes has at least min_dwell primitives.
  std::vector<int> runs;
  for (std::size_t i = 0; i < cons.primitives.size(); ++i) {
    const int d = l.primitives[static_cast<std::size_t>(cons.primitives[i])].direction;
    if (i == 0 || d != l.primitives[static_cast<std::size_t>(cons.primitives[i - 1])].direction) runs.push_back(0);
    ++runs.back();
  }
  for (std::size_t r = 1; r + 1 < runs.size(); ++r) EXPECT_GE(runs[r], c.min_dwell) << "run " << r;
  // Allowed set: only the forward primitives and the straight backward ones.
  lat::Constraints only;
  only.allowed.emplace();
  for (const auto& p : l.primitives) {
    if (p.direction > 0 || p.start.heading == p.end.heading) only.allowed->push_back(p.id);
  }
  const lat::PlanResult a = astar.plan(sc, only);
  const lat::PlanResult ad = dijkstra.plan(sc, only);
  ASSERT_EQ(a.found, ad.found);
  if (a.found) {
    EXPECT_NEAR(a.cost, ad.cost, 1e-9);
    EXPECT_GE(a.cost, free.cost - 1e-9);
    for (int id : a.primitives) EXPECT_NE(std::find(only.allowed->begin(), only.allowed->end(), id), only.allowed->end());
  }
}

// ---------------------------------------------------------------------------------------------
// Files

std::string field_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  return "(no error)";
}

const char* kHeadings = "headings: [[1,0],[2,1],[1,1],[1,2],[0,1],[-1,2],[-1,1],[-2,1],[-1,0],[-2,-1],[-1,-1],[-1,-2],[0,-1],[1,-2],[1,-1],[2,-1]]\n";

TEST(Files, BadSpecsNameTheField) {
  const std::string ok = std::string("resolution: 1\n") + kHeadings + "maneuvers: [{from: 0, to: 1}]\n";
  EXPECT_NO_THROW(lat::parse_spec(ok, "t"));
  EXPECT_EQ(field_of([&] { lat::parse_spec(std::string("resolution: -1\n") + kHeadings + "maneuvers: [{from: 0, to: 1}]\n", "t"); }), "resolution");
  EXPECT_EQ(field_of([&] { lat::parse_spec("resolution: 1\nheadings: [[1,0],[0,1],[-1,0],[0,-1],[1,1],[2,2],[3,3],[4,4]]\nmaneuvers: [{from: 0, to: 1}]\n", "t"); }), "headings[4]");
  EXPECT_EQ(field_of([&] { lat::parse_spec(std::string("resolution: 1\n") + kHeadings + "maneuvers: [{from: 16, to: 1}]\n", "t"); }), "maneuvers[0].from");
  EXPECT_EQ(field_of([&] { lat::parse_spec(std::string("resolution: 1\n") + kHeadings + "maneuvers: [{from: 0, to: 8}]\n", "t"); }), "maneuvers[0].to");
  EXPECT_EQ(field_of([&] { lat::parse_spec(std::string("resolution: 1\n") + kHeadings + "maneuvers: [{from: 0, to: 1}]\nbounds: {max_joint_angle: 2}\n", "t"); }), "bounds.max_joint_angle");
  EXPECT_EQ(field_of([&] { lat::parse_spec(std::string("resolution: 1\n") + kHeadings + "maneuvers: [{from: 0, to: 1}]\nvertex_curvatures: [0, 0.05]\n", "t"); }), "vertex_curvatures[1]");
  EXPECT_EQ(field_of([&] { lat::parse_spec(std::string("resolution: x\n") + kHeadings, "t"); }), "resolution");
  EXPECT_EQ(field_of([&] { lat::parse_spec(ok + "intervls: 30\n", "t"); }), "intervls");  // misspelt: not ignored
  EXPECT_EQ(field_of([&] { lat::parse_spec(std::string("resolution: 1\n") + kHeadings + "maneuvers: [{from: 0, too: 1}]\n", "t"); }), "maneuvers[0].too");
  // Vehicle-dependent rules.
  auto spec = lat::parse_spec(ok + "bounds: {max_joint_angle: 1.5}\n", "t");
  const auto v = trailercert::load_vehicle(kTruck);
  EXPECT_EQ(field_of([&] { lat::validate_spec(spec, v, "t"); }), "bounds.max_joint_angle");
}

TEST(Files, BadScenariosNameTheField) {
  const std::string ok = R"({"start": {"x": 0, "y": 0, "theta": 0}, "goal": {"x": 9, "y": 0, "theta": 0}, "obstacles": [[[1,1],[2,1],[2,2]]]})";
  EXPECT_NO_THROW(lat::parse_scenario(ok, "s"));
  EXPECT_EQ(field_of([] { lat::parse_scenario(R"({"start": {"x": 0, "y": 0, "theta": 0}})", "s"); }), "goal");
  EXPECT_EQ(field_of([] { lat::parse_scenario(R"({"start": {"x": 0, "y": "a", "theta": 0}, "goal": {"x": 0, "y": 0, "theta": 0}})", "s"); }), "start.y");
  EXPECT_EQ(field_of([] { lat::parse_scenario(R"({"start": {"x": 0, "y": 0, "theta": 0}, "goal": {"x": 0, "y": 0, "theta": 0}, "obstacles": [[[0,0],[2,0],[1,0.2],[2,2],[0,2]]]})", "s"); }), "obstacles[0]");
  EXPECT_EQ(field_of([] { lat::parse_scenario(R"({"start": {"x": 0, "y": 0, "theta": 0}, "goal": {"x": 0, "y": 0, "theta": 0}, "bounds": [0, 0, -1, 1]})", "s"); }), "bounds");
  EXPECT_EQ(field_of([] { lat::parse_scenario("{not json", "s"); }), "(document)");
}

TEST(Files, LatticeRoundTripAndBadLattices) {
  const lat::Lattice& l = tiny();
  const std::string text = lat::lattice_to_json(l);
  const lat::Lattice back = lat::lattice_from_json(text, "l");
  ASSERT_EQ(back.primitives.size(), l.primitives.size());
  for (std::size_t i = 0; i < l.primitives.size(); ++i) {
    EXPECT_EQ(back.primitives[i].cost, l.primitives[i].cost);
    EXPECT_EQ(back.primitives[i].end, l.primitives[i].end);
    EXPECT_EQ(back.primitives[i].z.back(), l.primitives[i].z.back());
  }
  EXPECT_EQ(lat::lattice_to_json(back), text);
  auto broken = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    t.replace(pos, from.size(), to);
    return field_of([&] { lat::lattice_from_json(t, "l"); });
  };
  EXPECT_EQ(broken("\"direction\": 1", "\"direction\": 2"), "primitives[0].direction");
  EXPECT_EQ(broken("\"format\": \"trailercert-lattice\"", "\"format\": \"x\""), "format");
  EXPECT_EQ(broken("\"resolution\": 1.0", "\"resolution\": 0"), "spec.resolution");
  EXPECT_EQ(broken("\"alpha\":", "\"alpha_\":"), "primitives[0].end.alpha");
  EXPECT_EQ(broken("\"ix\": 2", "\"ix\": 3"), "primitives[0].end.x3");  // indices and state disagree
}

TEST(Files, BadConstraintsNameTheField) {
  const lat::Lattice& l = tiny();
  const auto c = lat::parse_constraints(R"({"allowed_primitives": [0, 1], "forbidden_successions": [[0, 1]], "min_dwell": 2})", "c", l);
  EXPECT_EQ(c.allowed->size(), 2u);
  EXPECT_EQ(c.forbidden.size(), 1u);
  EXPECT_EQ(c.min_dwell, 2);
  EXPECT_EQ(field_of([&] { lat::parse_constraints(R"({"allowed_primitives": [100000]})", "c", l); }), "allowed_primitives[0]");
  EXPECT_EQ(field_of([&] { lat::parse_constraints(R"({"forbidden_successions": [[0]]})", "c", l); }), "forbidden_successions[0]");
  EXPECT_EQ(field_of([&] { lat::parse_constraints(R"({"min_dwell": -1})", "c", l); }), "min_dwell");
}

TEST(Files, Nav2ExportCarriesTheForwardPrimitives) {
  const lat::Lattice& l = tiny();
  const nlohmann::json j = nlohmann::json::parse(lat::lattice_to_nav2_json(l));
  const nlohmann::json& meta = j["lattice_metadata"];
  EXPECT_EQ(meta["num_of_headings"], l.spec.headings.size());
  const auto forward = std::count_if(l.primitives.begin(), l.primitives.end(), [](const auto& p) { return p.direction > 0; });
  ASSERT_EQ(j["primitives"].size(), static_cast<std::size_t>(forward));
  EXPECT_EQ(meta["number_of_trajectories"], forward);
  // Headings in increasing angle in [0, 2 pi); each primitive's poses are its samples, and its
  // end pose has the end heading of its index.
  const nlohmann::json& angles = meta["heading_angles"];
  for (std::size_t k = 1; k < angles.size(); ++k) EXPECT_LT(angles[k - 1].get<double>(), angles[k].get<double>());
  for (const nlohmann::json& m : j["primitives"]) {
    const lat::Primitive& p = l.primitives[m["trailercert_id"].get<std::size_t>()];
    ASSERT_EQ(m["poses"].size(), p.z.size());
    EXPECT_DOUBLE_EQ(m["poses"].back()[0].get<double>(), p.z.back()(0));
    EXPECT_DOUBLE_EQ(m["poses"].back()[1].get<double>(), p.z.back()(1));
    const double end = angles[m["end_angle_index"].get<std::size_t>()].get<double>();
    EXPECT_NEAR(std::remainder(m["poses"].back()[2].get<double>() - end, 2.0 * std::numbers::pi), 0.0, 1e-9);
    EXPECT_GT(m["trajectory_length"].get<double>(), 0.0);
  }
  // Curved vertex states cannot be carried.
  lat::Lattice curved = l;
  curved.spec.vertex_curvatures.push_back(0.05);
  EXPECT_THROW((void)lat::lattice_to_nav2_json(curved), InputError);
}

TEST(Files, ShippedSpecAndScenariosParse) {
  const std::string root = TRAILERCERT_SOURCE_DIR;
  const auto spec = lat::load_spec(root + "/lattices/specs/default.yaml");
  EXPECT_EQ(spec.headings.size(), 16u);
  lat::validate_spec(spec, trailercert::load_vehicle(kTruck), "default.yaml");
  for (const char* s : {"parking", "two-point-turn", "t-turn"}) {
    EXPECT_NO_THROW(lat::load_scenario(root + "/lattices/scenarios/" + s + ".json")) << s;
  }
}

}  // namespace
