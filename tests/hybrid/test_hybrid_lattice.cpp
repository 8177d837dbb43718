// The hybrid system on the default lattice with the shipped truck certificates: proved parameter
// extents, transition maps (Liouville, the matrix exponential, convergence), the constraints
// file, controllers that do not match, pruning the whole lattice, and closed-loop simulation of
// a plan that needs the constraints.  Label `slow`: the lattice and its maps take seconds.
#include <chrono>
#include <cmath>
#include <iostream>
#include <functional>
#include <algorithm>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "trailercert/hybrid.hpp"
#include "trailercert/lattices.hpp"
#include "trailercert/check.hpp"
#include <nlohmann/json.hpp>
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

// Every parameter of a dense re-integration of p's nominal (m RK4 steps from each sample, with
// the sample's control) lies within the extent's proved bounds.
void expect_dense_nominal_inside(const lat::Lattice& l, const lat::Primitive& p, const hy::PrimitiveExtent& e, int m,
                                 double limit, const std::string& what) {
  for (std::size_t k = 0; k + 1 < p.s.size(); ++k) {
    Eigen::VectorXd z = p.z[k];
    const double h = (p.s[k + 1] - p.s[k]) / m;
    for (int i = 0; i < m; ++i) {
      z = lat::primitive_step(l.vehicle, p.direction, z, p.u[k], h);
      const std::vector<double> q = hy::primitive_parameters(l.vehicle, p.direction, z, limit);
      for (std::size_t j = 0; j < q.size(); ++j) {
        if (std::isfinite(q[j])) {
          EXPECT_LE(std::abs(q[j]), e.proved_max[j]) << p.id << " " << what << " interval " << k;
        }
      }
    }
  }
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
    if (p.id % 16 == 5) expect_dense_nominal_inside(l, p, e, 32, limit, "");  // on a sixteenth of them
  }
  // The default lattice turns more sharply than any circular equilibrium: only primitives whose
  // curvature stays below the equilibrium limit (straight ones, lane changes) are representable.
  EXPECT_GE(representable, 32);
  EXPECT_LT(representable, static_cast<int>(l.primitives.size()));
}

// A turn sampled 3, 6 and 30 times more coarsely (every k-th sample and its control): either the
// Picard test proves an enclosure, which must then contain a dense re-integration from the
// coarse samples, or the primitive is refused as bad input — never an unchecked bound.
TEST(Extent, CoarseSamplesAreEnclosedOrRefused) {
  const lat::Lattice& l = default_lattice();
  const double limit = trailercert::equilibrium_curvature_limit(l.vehicle);
  int proved = 0, refused = 0;
  for (int id : {5, 6, 133}) {
    const lat::Primitive& fine = l.primitives[static_cast<std::size_t>(id)];
    for (int stride : {3, 6, 30}) {
      lat::Primitive p = fine;
      p.s.clear();
      p.z.clear();
      p.u.clear();
      for (std::size_t k = 0; k < fine.s.size(); k += static_cast<std::size_t>(stride)) {
        p.s.push_back(fine.s[k]);
        p.z.push_back(fine.z[k]);
        p.u.push_back(fine.u[k]);
      }
      hy::PrimitiveExtent e;
      try {
        e = hy::primitive_extent(l.vehicle, p);
      } catch (const trailercert::InputError&) {
        ++refused;  // the interval is too long for the enclosure
        continue;
      }
      ++proved;
      expect_dense_nominal_inside(l, p, e, 64, limit, "stride " + std::to_string(stride));
    }
  }
  std::cout << "coarse primitives: " << proved << " enclosed, " << refused << " refused\n";
  EXPECT_GT(proved, 0);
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
        z = lat::primitive_step(l.vehicle, p.direction, z, p.u[k], h);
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

// The whole default lattice with the shipped certificates: not certified without constraints,
// certified with the minimum dwell that pruning finds, the certificate accepted by the checker
// and rejected with one primitive less of dwell.
TEST(DefaultLattice, PruningCertifiesWithAMinimumDwell) {
  const lat::Lattice& l = default_lattice();
  const std::vector<hy::ControllerCertificate> c{backward(), forward()};
  const hy::SwitchedSystem sys = hy::lattice_switched_system(l, c);
  ASSERT_EQ(sys.modes.size(), l.primitives.size());
  for (const hy::Mode& m : sys.modes) EXPECT_LT(m.radius, 1e-6) << m.id;
  const hy::Pruning pr = hy::prune(sys);
  EXPECT_FALSE(pr.before.graph.feasible && pr.before.graph.rho < 0.999);
  EXPECT_LT(pr.before.lower.rho, 1.0);  // no cycle proves instability: the LMIs are what fails
  ASSERT_TRUE(pr.certified) << pr.reason;
  EXPECT_GE(pr.constraints.min_dwell, 2);
  EXPECT_LT(pr.certificate.rho, 0.999);
  nlohmann::json doc = hy::hybrid_certificate_json(pr, l.vehicle, c, "default", "0", "test");
  const auto ok = trailercert::check::check_certificate(doc.dump(), "default");
  EXPECT_EQ(ok.verdict, trailercert::check::Verdict::valid) << ok.Summary();
  doc["constraints"]["min_dwell"] = pr.constraints.min_dwell - 1;
  const auto bad = trailercert::check::check_certificate(doc.dump(), "default, less dwell");
  EXPECT_EQ(bad.verdict, trailercert::check::Verdict::invalid);
  EXPECT_EQ(bad.claim, "edge-lmi") << bad.Summary();
}

// A plan that needs the constraints.  Forward and backward along one straight (primitives 21 and
// 149, 1.4 m each) alternated: the product of their maps has an eigenvalue within 1e-5 of 1, so
// the closed loop makes no progress and the disturbance kicks at the vertices accumulate like a
// random walk.  The same primitives under the pruned min_dwell decay between kicks and stay
// bounded.  Nonlinear closed loop, seeded.
TEST(DefaultLattice, APlanThatNeedsTheConstraints) {
  const lat::Lattice& l = default_lattice();
  const std::vector<hy::ControllerCertificate> c{backward(), forward()};
  const lat::Primitive& f = l.primitives[21];
  const lat::Primitive& b = l.primitives[149];
  ASSERT_EQ(f.direction, 1);
  ASSERT_EQ(b.direction, -1);
  ASSERT_EQ(f.end.heading, b.start.heading);
  const int dwell = 5;
  std::vector<int> alternating, dwelling;
  for (int k = 0; k < 60; ++k) {
    alternating.push_back(k % 2 == 0 ? 21 : 149);
    dwelling.push_back((k / dwell) % 2 == 0 ? 21 : 149);
  }
  hy::PlanSimulationOptions o;
  o.runs = 12;
  o.initial_error = 0.0;
  o.disturbance = 0.005;
  const hy::PlanSimulation without = hy::simulate_plan(l, c, alternating, o);
  const hy::PlanSimulation with = hy::simulate_plan(l, c, dwelling, o);
  EXPECT_EQ(without.diverged, 0);
  EXPECT_EQ(with.diverged, 0);
  auto median_at = [](const hy::PlanSimulation& s, std::size_t k) {
    std::vector<double> v;
    for (const auto& run : s.error_norm) v.push_back(run.at(k));
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::cout << "median |x~| at vertex 15 / 60: alternating " << median_at(without, 15) << " / " << median_at(without, 60)
            << ", min dwell " << dwell << " " << median_at(with, 15) << " / " << median_at(with, 60) << '\n';
  // Without: the error keeps growing (random walk); with: it stays at the disturbance's level.
  EXPECT_GT(median_at(without, 60), 1.8 * median_at(without, 15));
  EXPECT_GT(median_at(without, 60), 2.5 * median_at(with, 60));
  EXPECT_LT(median_at(with, 60), 2.0 * median_at(with, 15));
  const std::string svg = hy::plan_simulation_svg({{"alternating", without}, {"min dwell 5", with}});
  EXPECT_NE(svg.find("<svg"), std::string::npos);
}
