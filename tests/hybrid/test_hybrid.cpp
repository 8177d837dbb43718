// The hybrid system: parameter extents of primitives, transition maps (finite differences of the
// nonlinear model, the composition property), the succession graph and its rules, the cycle
// lower bound, the Lyapunov LMIs, pruning on hand-built switched systems, the constraints file.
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

// The default lattice (1.2 s to build), once per process.
const lat::Lattice& default_lattice() {
  static const lat::Lattice l = [] {
    const lat::LatticeSpec spec = lat::load_spec(kSource + "/lattices/specs/default.yaml");
    return lat::build_lattice(truck(), spec, {});
  }();
  return l;
}

hy::ControllerCertificate backward() {
  return hy::read_controller_certificate(kSource + "/certificates/examples/truck-dolly-trailer-backward.json");
}
hy::ControllerCertificate forward() {
  return hy::read_controller_certificate(kSource + "/certificates/examples/truck-dolly-trailer-forward.json");
}

}  // namespace

// The proved extent contains the samples and every point of a dense re-integration of the
// nominal (RK4 from each sample with 32 steps per interval).
TEST(Extent, ProvedEnclosureContainsSamplesAndDenseReintegration) {
  const lat::Lattice& l = default_lattice();
  const double limit = trailercert::equilibrium_curvature_limit(l.vehicle);
  int representable = 0;
  for (const lat::Primitive& p : l.primitives) {
    const hy::PrimitiveExtent e = hy::primitive_extent(l.vehicle, p);
    representable += e.representable ? 1 : 0;
    for (std::size_t i = 0; i < e.proved_max.size(); ++i) EXPECT_GE(e.proved_max[i], e.sample_max[i]);
    if (p.id % 16 != 5) continue;  // the dense check on a sixteenth of them
    for (std::size_t k = 0; k + 1 < p.s.size(); ++k) {
      Eigen::VectorXd z = p.z[k];
      const double h = (p.s[k + 1] - p.s[k]) / 32;
      for (int i = 0; i < 32; ++i) {
        const Eigen::VectorXd k1 = lat::primitive_rates(l.vehicle, p.direction, z, p.u[k]);
        const Eigen::VectorXd k2 = lat::primitive_rates(l.vehicle, p.direction, z + 0.5 * h * k1, p.u[k]);
        const Eigen::VectorXd k3 = lat::primitive_rates(l.vehicle, p.direction, z + 0.5 * h * k2, p.u[k]);
        const Eigen::VectorXd k4 = lat::primitive_rates(l.vehicle, p.direction, z + h * k3, p.u[k]);
        z += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
        const std::vector<double> q = hy::primitive_parameters(l.vehicle, p.direction, z, limit);
        for (std::size_t j = 0; j < q.size(); ++j) {
          if (std::isfinite(q[j])) {
            EXPECT_LE(std::abs(q[j]), e.proved_max[j]) << p.id << " interval " << k;
          }
        }
      }
    }
  }
  // The default lattice turns more sharply than any circular equilibrium: only primitives whose
  // curvature stays below the equilibrium limit (straight ones, lane changes) are representable.
  EXPECT_GE(representable, 32);
  EXPECT_LT(representable, static_cast<int>(l.primitives.size()));
}

// Liouville: det Phi = exp(integral of trace(A + B K)) along the nominal; and the map converges
// under step refinement within its own error estimate.
TEST(TransitionMap, LiouvilleAndConvergence) {
  const lat::Lattice& l = default_lattice();
  const hy::ControllerCertificate f = forward();
  for (int id : {1, 5, 21, 140}) {
    // The first eight sample intervals: over a whole turn det Phi is about e^-60, too small for
    // its logarithm to be computed accurately from the entries.
    lat::Primitive p = l.primitives[static_cast<std::size_t>(id)];
    p.s.resize(9);
    p.z.resize(9);
    p.u.resize(9);
    p.length = p.s.back();
    double estimate = 0.0;
    const Eigen::MatrixXd Phi = hy::transition_map(l.vehicle, p, f.K, {}, &estimate);
    const Eigen::MatrixXd fine = hy::transition_map(l.vehicle, p, f.K, {64});
    EXPECT_LT((Phi - fine).cwiseAbs().maxCoeff(), estimate + 1e-13) << id;
    // trace(A + B K) on a fine grid of the nominal (RK4 from each sample), Simpson's rule.
    double integral = 0.0;
    for (std::size_t k = 0; k + 1 < p.s.size(); ++k) {
      const int m = 16;
      const double h = (p.s[k + 1] - p.s[k]) / m;
      Eigen::VectorXd z = p.z[k];
      std::vector<double> tr;
      auto trace_at = [&](const Eigen::VectorXd& zz) {
        const std::vector<double> e = trailercert::error_jacobian_entries<double>(l.vehicle, p.direction, hy::nominal_point(l.vehicle, p.direction, zz));
        double t = 0.0;
        for (int i = 0; i < 4; ++i) t += e[static_cast<std::size_t>(i * 5)] + e[static_cast<std::size_t>(16 + i)] * f.K(i);
        return t;
      };
      for (int i = 0; i <= m; ++i) {
        tr.push_back(trace_at(z));
        if (i == m) break;
        const Eigen::VectorXd k1 = lat::primitive_rates(l.vehicle, p.direction, z, p.u[k]);
        const Eigen::VectorXd k2 = lat::primitive_rates(l.vehicle, p.direction, z + 0.5 * h * k1, p.u[k]);
        const Eigen::VectorXd k3 = lat::primitive_rates(l.vehicle, p.direction, z + 0.5 * h * k2, p.u[k]);
        const Eigen::VectorXd k4 = lat::primitive_rates(l.vehicle, p.direction, z + h * k3, p.u[k]);
        z += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      for (int i = 0; i < m; i += 2) integral += h / 3.0 * (tr[i] + 4 * tr[i + 1] + tr[i + 2]);
    }
    EXPECT_NEAR(std::log(Phi.determinant()), integral, 1e-6) << id;
  }
}

// Along a straight primitive the linearization is constant: Phi = exp((A0 + B0 K) S).
TEST(TransitionMap, StraightPrimitiveIsTheMatrixExponential) {
  const lat::Lattice& l = default_lattice();
  const hy::ControllerCertificate b = backward();
  const lat::Primitive& p = l.primitives[149];
  ASSERT_EQ(p.direction, -1);
  const std::vector<double> e = trailercert::error_jacobian_entries<double>(l.vehicle, -1, {0.0, {0.0, 0.0}, {0.0, 0.0}});
  Eigen::MatrixXd Acl(4, 4);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) Acl(r, c) = e[static_cast<std::size_t>(r * 4 + c)] + e[static_cast<std::size_t>(16 + r)] * b.K(c);
  }
  // exp by scaling and squaring of a Taylor series
  Eigen::MatrixXd M = Acl * (p.length / 1024.0), E = Eigen::MatrixXd::Identity(4, 4), term = E;
  for (int k = 1; k < 20; ++k) {
    term = term * M / k;
    E += term;
  }
  for (int i = 0; i < 10; ++i) E = E * E;
  EXPECT_LT((hy::transition_map(l.vehicle, p, b.K) - E).cwiseAbs().maxCoeff(), 1e-10);
}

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
  EXPECT_FALSE(hy::graph_lyapunov(sys, hy::succession_graph(sys, fewer), {}, 0.999).feasible);
  EXPECT_LT(worst_product_norm(sys, pr.constraints, 12), 1.0);
}

TEST(Prune, ConstraintsFileIsWhatThePlannerReads) {
  const lat::Lattice& l = default_lattice();
  hy::SwitchedSystem sys;
  sys.states = 4;
  for (const lat::Primitive& p : l.primitives) sys.modes.push_back({p.id, p.direction, 0, 0, 0, p.length, Eigen::MatrixXd::Identity(4, 4), 0.0});
  hy::Constraints c;
  c.allowed = std::vector<int>{0, 1, 2, 21, 149};
  c.forbidden = {{21, 149}, {149, 21}};
  c.min_dwell = 4;
  const nlohmann::json j = hy::constraints_json(c, sys);
  EXPECT_EQ(j.at("format"), "trailercert-constraints");
  const lat::Constraints back = lat::parse_constraints(j.dump(), "test", l);
  EXPECT_EQ(*back.allowed, *c.allowed);
  EXPECT_EQ(back.forbidden, c.forbidden);
  EXPECT_EQ(back.min_dwell, 4);
}

TEST(Controllers, RefusedWhenTheVehicleOrTheDirectionsDoNotMatch) {
  const lat::Lattice& l = default_lattice();
  hy::ControllerCertificate b = backward();
  EXPECT_THROW(hy::lattice_switched_system(l, {b}), trailercert::InputError);  // forward primitives have no controller
  hy::ControllerCertificate f = forward();
  f.vehicle.truck.wheelbase += 0.1;
  EXPECT_THROW(hy::lattice_switched_system(l, {b, f}), trailercert::InputError);
  EXPECT_THROW(hy::lattice_switched_system(l, {b, b}), trailercert::InputError);
  EXPECT_THROW(hy::read_controller_certificate(kSource + "/README.md"), trailercert::InputError);
}
