// The whole certify job: the default truck is certified in both directions, the certificate's
// claims hold in double precision, the JSON carries the keys other tools rely on with exact
// hex floats, and a parameter set that is too wide ends "not certified".  Each test runs the
// full pipeline (LDI proof, SDP, exact check): 0.6 to 3 s in Release, but 40 s to 2.5 min
// under ASan + UBSan, so these are their own executable, labelled `slow`.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <Eigen/Eigenvalues>

#include "certify_test_support.hpp"
#include "trailercert/certify.hpp"

namespace trailercert {
namespace {

using test::load;

double parse_hex(const nlohmann::json& j) { return std::strtod(j.get<std::string>().c_str(), nullptr); }

Eigen::MatrixXd parse_matrix(const nlohmann::json& rows) {
  Eigen::MatrixXd M(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows[0].size()));
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) M(i, j) = parse_hex(rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]);
  }
  return M;
}

TEST(Certify, DefaultTruckBackwardAndItsCertificate) {
  const VehicleGeometry v = load("truck-dolly-trailer.yaml");
  CertifyOptions o;
  o.monte_carlo_runs = 4;
  const CertifyResult r = certify(v, o);
  ASSERT_TRUE(r.certified) << r.reason;
  EXPECT_EQ(r.ldi.varying().size(), 10U);
  EXPECT_EQ(r.ldi.vertices.size(), 1024U);
  EXPECT_LT(r.design.objective, 1e-6);           // K = K_LQ: the LQ gain is already robust here
  EXPECT_LT((r.K - r.K_lq).norm(), 1e-5);
  EXPECT_EQ(r.run.end, sim::RunEnd::reached_end);
  EXPECT_EQ(r.open_loop_run.end, sim::RunEnd::left_domain);
  EXPECT_EQ(r.monte_carlo.V_grew + r.monte_carlo.left_domain, 0);

  const nlohmann::json c = certificate_json(r, "test");
  for (const char* key : {"vehicle", "direction", "parameter_set", "ldi", "controller", "lyapunov", "decay_rate", "margins", "solver", "tool"}) {
    EXPECT_TRUE(c.contains(key)) << key;
  }
  EXPECT_EQ(c["direction"], "backward");
  EXPECT_FALSE(c.contains("checked"));  // every certificate that certify() keeps has been checked
  EXPECT_EQ(r.check.verdict, check::Verdict::valid) << r.check.Summary();
  EXPECT_EQ(nlohmann::json::parse(r.certificate)["ldi"], c["ldi"]);  // the checked text is this document
  EXPECT_EQ(parse_hex(c["parameter_set"]["max_curvature"]), r.set.max_curvature);  // exact round trip
  const Eigen::MatrixXd K = parse_matrix(c["controller"]["K"]);
  const Eigen::MatrixXd P = parse_matrix(c["lyapunov"]["P"]);
  EXPECT_EQ(K, r.K);
  EXPECT_EQ(P, r.P);
  const double eps = parse_hex(c["decay_rate"]);
  const double margin_v = parse_hex(c["margins"]["vertices"]);
  const double margin_p = parse_hex(c["margins"]["lyapunov"]);
  EXPECT_GT(margin_v, parse_hex(c["margins"]["perturbation_bound"]));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues()(0), margin_p);
  ASSERT_EQ(c["ldi"]["vertices"].size(), 1024U);
  for (const auto& vertex : c["ldi"]["vertices"]) {
    const Eigen::MatrixXd Acl = parse_matrix(vertex["A"]) + parse_matrix(vertex["B"]) * K;
    const Eigen::MatrixXd M = -(Acl.transpose() * P + P * Acl + 2.0 * eps * P);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues()(0), margin_v);
  }
  EXPECT_EQ(c["ldi"]["proof"]["boxes"].size(), r.ldi.proof.leaves.size());
}

TEST(Certify, DefaultTruckForward) {
  CertifyOptions o;
  o.direction = 1;
  o.simulate = false;
  const CertifyResult r = certify(load("truck-dolly-trailer.yaml"), o);
  EXPECT_TRUE(r.certified) << r.reason;
}

TEST(Certify, TooWideAParameterSetIsNotCertified) {
  const VehicleGeometry v = load("truck-dolly-trailer.yaml");
  CertifyOptions o;
  o.simulate = false;
  o.decay_rate = 2.0;  // faster than any gain achieves over the whole LDI
  const CertifyResult fast = certify(v, o);
  EXPECT_FALSE(fast.certified);
  EXPECT_NE(fast.reason.find("infeasib"), std::string::npos) << fast.reason;

  o.decay_rate = 0.01;
  o.joint_band = 0.8;  // nominal joint angles reach pi/2: the model is unbounded there
  o.max_curvature = 0.11;
  const CertifyResult wide = certify(v, o);
  EXPECT_FALSE(wide.certified);
  EXPECT_NE(wide.reason.find("unbounded"), std::string::npos) << wide.reason;
}

// Straight lines only (kappa-bar = 0): certified, and the figure-eight demonstration is skipped
// instead of failing.
TEST(Certify, StraightPathsOnly) {
  CertifyOptions o;
  o.max_curvature = 0.0;
  o.monte_carlo_runs = 2;
  const CertifyResult r = certify(load("truck-dolly-trailer.yaml"), o);
  EXPECT_TRUE(r.certified) << r.reason;
  EXPECT_TRUE(r.run.distance.empty());
}

}  // namespace
}  // namespace trailercert
