// The hybrid system on hand-built switched systems: the succession graph and its rules, the cycle
// lower bound, the Lyapunov LMIs, pruning, the hybrid certificate (tests/hybrid/test_hybrid_lattice.cpp
// has the tests on the default lattice).
#include <chrono>
#include <cmath>
#include <iostream>
#include <functional>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "trailercert/hybrid.hpp"
#include "trailercert/lattices.hpp"
#include "trailercert/check.hpp"
#include "trailercert/models.hpp"

namespace hy = trailercert::hybrid;
namespace lat = trailercert::lattice;
using trailercert::VehicleGeometry;

namespace {

const std::string kVehicles = TRAILERCERT_VEHICLES_DIR;
const std::string kSource = TRAILERCERT_SOURCE_DIR;

const VehicleGeometry& truck() {
  static const VehicleGeometry v = trailercert::load_vehicle(kVehicles + "/truck-dolly-trailer.yaml");
  return v;
}

}  // namespace

namespace {

// Two modes on one vertex, each stable, their alternation unstable.
hy::SwitchedSystem two_map_system(int direction2) {
  hy::SwitchedSystem sys;
  sys.states = 2;
  Eigen::MatrixXd Phi1(2, 2);
  Phi1 << 0.3, 2.0, 0.0, 0.3;
  const Eigen::MatrixXd Phi2 = Phi1.transpose();
  sys.class_names = {"shared"};
  sys.modes.push_back({1, 1, 0, 0, 0, 1.0, Phi1, 1e-12});
  sys.modes.push_back({2, direction2, 0, 0, 0, 1.0, Phi2, 1e-12});
  return sys;
}

double spectral_radius(const Eigen::MatrixXd& M) { return Eigen::EigenSolver<Eigen::MatrixXd>(M).eigenvalues().cwiseAbs().maxCoeff(); }

// Largest norm over every admitted sequence of `length` modes (brute force over the rules).
double worst_product_norm(const hy::SwitchedSystem& sys, const hy::Constraints& c, int length) {
  double worst = 0.0;
  std::function<void(int, int, int, const Eigen::MatrixXd&)> walk = [&](int last, int run, int left, const Eigen::MatrixXd& prod) {
    if (left == 0) {
      worst = std::max(worst, prod.norm());
      return;
    }
    for (std::size_t j = 0; j < sys.modes.size(); ++j) {
      const hy::Mode& mj = sys.modes[j];
      if (!hy::allowed(c, mj.id)) continue;
      int next = 1;
      if (last >= 0) {
        const hy::Mode& mi = sys.modes[static_cast<std::size_t>(last)];
        if (mi.end_vertex != mj.start_vertex || hy::forbidden(c, mi.id, mj.id)) continue;
        if (mi.direction != mj.direction) {
          if (c.min_dwell > 0 && run < c.min_dwell) continue;
        } else {
          next = std::min(run + 1, std::max(c.min_dwell, 1));
        }
      } else {
        next = std::max(c.min_dwell, 1);
      }
      walk(static_cast<int>(j), next, left - 1, mj.Phi * prod);
    }
  };
  walk(-1, 0, length, Eigen::MatrixXd::Identity(sys.states, sys.states));
  return worst;
}

}  // namespace

TEST(Switched, CycleLowerBoundFindsTheUnstableAlternation) {
  const hy::SwitchedSystem sys = two_map_system(1);
  const hy::CycleBound lb = hy::cycle_lower_bound(sys, {}, 3);
  const double expected = std::sqrt(spectral_radius(sys.modes[1].Phi * sys.modes[0].Phi));
  EXPECT_NEAR(lb.rho, expected, 1e-12);
  EXPECT_GT(lb.rho, 1.0);
  EXPECT_EQ(lb.modes.size(), 2u);
  hy::Constraints c;
  c.forbidden.push_back({1, 2});
  EXPECT_NEAR(hy::cycle_lower_bound(sys, c, 3).rho, 0.3, 1e-12);  // only 1 1 1 ... and 2 2 2 ... repeat
}

TEST(Switched, GraphFollowsThePlannerRules) {
  hy::SwitchedSystem sys = two_map_system(-1);
  sys.class_names = {"forward", "backward"};
  sys.modes[1].lyapunov_class = 1;
  hy::Constraints c;
  c.min_dwell = 3;
  const hy::Graph g = hy::succession_graph(sys, c);
  // Nodes (class, run 1..3) for both; same-direction edges run r -> min(r + 1, 3) (3 each), changes only from run 3.
  EXPECT_EQ(g.nodes.size(), 6u);
  EXPECT_EQ(g.edges.size(), 8u);
  for (const hy::Graph::Edge& e : g.edges) {
    const auto& a = g.nodes[static_cast<std::size_t>(e.from)];
    const auto& b = g.nodes[static_cast<std::size_t>(e.to)];
    if (a.direction != b.direction) {
      EXPECT_EQ(a.run, 3);
      EXPECT_EQ(b.run, 1);
    } else {
      EXPECT_EQ(b.run, std::min(a.run + 1, 3));
    }
  }
}

// The test: two stable maps whose product is unstable; the bad succession is found and
// forbidden, the constrained system certified, and every admitted product of 12 maps contracts.
TEST(Prune, ForbidsTheBadSuccessionOfTwoStableMaps) {
  const hy::SwitchedSystem sys = two_map_system(1);
  const hy::Pruning pr = hy::prune(sys);
  EXPECT_FALSE(pr.before.stable());
  EXPECT_GT(pr.before.lower.rho, 1.0);
  ASSERT_TRUE(pr.certified) << pr.reason;
  ASSERT_EQ(pr.constraints.forbidden.size(), 1u);
  EXPECT_EQ(pr.constraints.min_dwell, 0);  // one direction: dwell cannot help
  EXPECT_LT(pr.certificate.rho, 1.0);
  EXPECT_LT(worst_product_norm(pr.system, pr.constraints, 12), 0.2);
  EXPECT_GT(worst_product_norm(pr.system, {}, 12), 1e3);
  // The emitted hybrid certificate is accepted by the independent checker.
  const std::string text = hy::hybrid_certificate_json(pr, truck(), {}, "hand-built", "0", "test").dump();
  const trailercert::check::Result r = trailercert::check::check_certificate(text, "hand-built");
  EXPECT_EQ(r.verdict, trailercert::check::Verdict::valid) << r.Summary();
}

TEST(Prune, FindsTheMinimumDwellWhenTheDirectionsDiffer) {
  const hy::SwitchedSystem sys = two_map_system(-1);  // one class for both: prune splits it
  const hy::Pruning pr = hy::prune(sys);
  ASSERT_TRUE(pr.certified) << pr.reason;
  EXPECT_TRUE(pr.constraints.forbidden.empty());
  EXPECT_GE(pr.constraints.min_dwell, 2);
  // The dwell found is needed: one less is not certified (and not stable for 2 -> 1 alternation).
  hy::Constraints fewer = pr.constraints;
  fewer.min_dwell -= 1;
  EXPECT_FALSE(hy::graph_lyapunov(pr.system, hy::succession_graph(pr.system, fewer), {}, 0.999).feasible);
  EXPECT_LT(worst_product_norm(sys, pr.constraints, 12), 1.0);
}

