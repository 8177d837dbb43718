// The thesis's LMI problems: example 4.3.3 (the bicycle's path-following LDI with the LQ gain),
// analysis of a fixed gain, the largest decay rate, the best-conditioned Lyapunov matrix and an
// infeasible LDI.  The 1,024-vertex box LDI for scale is in test_problems_slow.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "lmi_test_support.hpp"
#include "trailercert/lmi.hpp"

namespace trailercert::lmi {
namespace {

using Eigen::MatrixXd;
using test::max_eig;
using test::min_eig;
using test::min_of;
using test::print;

// (4.46)-(4.47): A₁ straight path, A₂ at |κ₀| = κmax = 0.3, B = (0, 1) for both.
std::vector<Vertex> example_433() {
  const double kappa = 0.3;
  MatrixXd A1(2, 2), A2(2, 2), B(2, 1);
  A1 << 0, 1, 0, 0;
  A2 << 0, 1, -kappa * kappa, 0;
  B << 0, 1;
  return {{A1, B}, {A2, B}};
}

// The LQ gain for R = 1, Q = q·I on the double integrator: K = −[√q, √(2√q + q)], q = 1/20.
MatrixXd k_lq() {
  const double q = 1.0 / 20.0;
  MatrixXd K(1, 2);
  K << -std::sqrt(q), -std::sqrt(2.0 * std::sqrt(q) + q);
  return K;
}

TEST(Example433, NearestGainIsTheLqGain) {
  const auto V = example_433();
  const MatrixXd K = k_lq();
  const Design d = synthesize_near_gain(V, K, 0.2);
  print("4.3.3 (4.49)", d);
  ASSERT_TRUE(d.feasible) << d.message;
  EXPECT_EQ(d.status, sdp::Status::solved);
  EXPECT_LE(d.objective, 1e-5);           // ‖Y − K_LQ S‖ = 0, as the thesis reports
  EXPECT_LT((d.K - K).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_EQ(d.P, d.P.transpose());
  EXPECT_LT((d.P * d.S - MatrixXd::Identity(2, 2)).norm(), 1e-9);
  EXPECT_GE(min_eig(d.S), 1.0 - 1e-7);  // S ⪰ I (4.50)
  ASSERT_EQ(d.vertex_margins.size(), 2u);
  for (double m : d.vertex_margins) EXPECT_GT(m, 0.0);  // P = S⁻¹ satisfies (4.13) at ε = 0.2
  EXPECT_TRUE(d.message.empty()) << d.message;
}

// The printed P (4.51) has two digits.  It satisfies (4.13) with K_LQ for both vertices at the
// thesis's ε = 0.2 with a clear margin, so the rounding does not matter here.
TEST(Example433, ThesisLyapunovMatrixSatisfiesTheLmi) {
  MatrixXd P(2, 2);
  P << 0.16, 0.17, 0.17, 0.63;
  EXPECT_GT(min_eig(P), 0.0);
  const std::vector<double> m = vertex_margins(example_433(), k_lq(), P, 0.2);
  std::cout << "[thesis P] eigenvalues of P " << min_eig(P) << " " << max_eig(P)
            << "; vertex margins at eps 0.2: " << m[0] << " " << m[1] << "\n";
  for (double v : m) EXPECT_GT(v, 0.0);
}

TEST(Analyze, LqGainOnExample433) {
  Options options;
  options.margin = 1e-4;
  const Design d = analyze(example_433(), k_lq(), 0.2, options);
  print("4.3.3 analyze", d);
  ASSERT_TRUE(d.feasible) << d.message;
  EXPECT_EQ(d.K, k_lq());
  EXPECT_GE(min_eig(d.P), 1.0 - 1e-7);                   // P ⪰ I
  EXPECT_NEAR(d.objective, max_eig(d.P), 1e-5);           // t = λmax(P) at the optimum
  for (double m : d.vertex_margins) EXPECT_GE(m, options.margin * (1.0 - 1e-3));
  // The LQ gain is not good for every ε: at 0.4 the closed loop's own decay rate (Re λ = −0.35
  // at κ = 0) leaves no common P.
  const Design fast = analyze(example_433(), k_lq(), 0.4, options);
  EXPECT_FALSE(fast.feasible);
  EXPECT_EQ(fast.status, sdp::Status::primal_infeasible);
  EXPECT_NE(fast.message.find("analyze"), std::string::npos) << fast.message;
  EXPECT_THROW(analyze(example_433(), MatrixXd::Zero(2, 1), 0.2), std::invalid_argument);
}

TEST(Synthesize, FeasibleGainSatisfiesTheVertexLmis) {
  const Design d = synthesize(example_433(), 0.2);
  print("4.3.3 (4.14)", d);
  ASSERT_TRUE(d.feasible) << d.message;
  EXPECT_GE(min_eig(d.S), 1.0 - 1e-7);
  EXPECT_LT((d.K - d.Y * d.P).norm(), 1e-12);
  for (double m : d.vertex_margins) EXPECT_GT(m, 0.0);
}

// A single stable vertex with B = 0: the decay rate of V = xᵀPx can be anything below
// −max Re λ(A) and nothing above it (Lyapunov), so bisection must find −max Re λ(A).
TEST(MaxDecayRate, SingleStableVertexIsTheSpectralAbscissa) {
  MatrixXd A(2, 2);
  A << -1.0, 2.0, 0.0, -3.0;  // non-normal, so S = I alone would not do
  const std::vector<Vertex> V = {{A, MatrixXd::Zero(2, 1)}};
  const double tol = 1e-3;
  const Design d = max_decay_rate(V, {}, 0.0, 5.0, tol);
  print("single vertex max decay", d);
  ASSERT_TRUE(d.feasible) << d.message;
  EXPECT_LE(d.decay_rate, 1.0);
  EXPECT_GE(d.decay_rate, 1.0 - 2.0 * tol);
  for (double m : d.vertex_margins) EXPECT_GT(m, 0.0);
  EXPECT_FALSE(synthesize(V, 1.0 + 0.05, {}).feasible);
}

// Example 4.3.3: the varying entry −κ₀² is in the range of B (matched), so high gain buys any
// decay rate; within [0, 5] the answer is the upper end.  Feasibility is monotone in ε.
TEST(MaxDecayRate, Example433IsMonotoneAndReachesTheUpperEnd) {
  const auto V = example_433();
  const Design d = max_decay_rate(V, {}, 0.0, 5.0, 1e-2);
  print("4.3.3 max decay", d);
  ASSERT_TRUE(d.feasible) << d.message;
  EXPECT_EQ(d.decay_rate, 5.0);
  EXPECT_NE(d.message.find("upper end"), std::string::npos);
  for (double eps : {0.1, 1.0, 2.5}) EXPECT_TRUE(synthesize(V, eps).feasible) << eps;
}

// A finite answer with B ≠ 0: the third state is stable at −0.7 and uncontrollable, which caps
// the decay rate at 0.7 whatever K does; the controllable part is example 4.3.3's.
TEST(MaxDecayRate, UncontrollableModeCapsTheRate) {
  std::vector<Vertex> V;
  for (const Vertex& v : example_433()) {
    MatrixXd A = MatrixXd::Zero(3, 3), B = MatrixXd::Zero(3, 1);
    A.topLeftCorner(2, 2) = v.A;
    A(2, 2) = -0.7;
    A(0, 2) = 0.2;  // drives the controllable part, is not driven by it
    B.topRows(2) = v.B;
    V.push_back({A, B});
  }
  const double tol = 2e-3;
  const Design d = max_decay_rate(V, {}, 0.0, 3.0, tol);
  print("capped max decay", d);
  ASSERT_TRUE(d.feasible) << d.message;
  EXPECT_LT(d.decay_rate, 0.7);
  EXPECT_GT(d.decay_rate, 0.7 - 0.05);  // the high gains the edge needs cost accuracy
  for (double m : d.vertex_margins) EXPECT_GT(m, 0.0);
  EXPECT_TRUE(synthesize(V, d.decay_rate - 0.05).feasible);
  EXPECT_FALSE(synthesize(V, 0.8).feasible);
}

TEST(MinConditionNumber, Example433) {
  const Design d = min_condition_number(example_433(), 0.2);
  print("4.3.3 min condition", d);
  ASSERT_TRUE(d.feasible) << d.message;
  EXPECT_GE(d.objective, 1.0);
  EXPECT_GE(min_eig(d.S), 1.0 - 1e-7);                         // I ⪯ S
  EXPECT_LE(max_eig(d.S), d.objective * (1.0 + 1e-7) + 1e-7);  // S ⪯ t·I
  EXPECT_NEAR(d.objective, max_eig(d.S) / min_eig(d.S), 1e-4);  // optimal: tight on both sides
  for (double m : d.vertex_margins) EXPECT_GT(m, 0.0);
  // The best conditioning needs no more than what (4.14) alone found.
  const Design any = synthesize(example_433(), 0.2);
  ASSERT_TRUE(any.feasible);
  EXPECT_LE(d.objective, max_eig(any.S) / min_eig(any.S) * (1.0 + 1e-6));
}

// The hull contains ẋ = 0.1·x with no input: no Lyapunov function can decrease along it.
TEST(Infeasible, UnstableUncontrollableVertex) {
  const std::vector<Vertex> V = {{0.1 * MatrixXd::Identity(2, 2), MatrixXd::Zero(2, 1)},
                                 {-MatrixXd::Identity(2, 2), MatrixXd::Zero(2, 1)}};
  for (const Design& d : {synthesize(V, 0.1), min_condition_number(V, 0.1),
                          synthesize_near_gain(V, MatrixXd::Zero(1, 2), 0.1)}) {
    EXPECT_FALSE(d.feasible);
    EXPECT_EQ(d.status, sdp::Status::primal_infeasible);
    EXPECT_FALSE(d.message.empty());
    EXPECT_NE(d.message.find("infeasibility certificate"), std::string::npos) << d.message;
    EXPECT_NE(d.message.find("decay rate 0.1"), std::string::npos) << d.message;
  }
  const Design d = max_decay_rate(V, {}, 0.0, 1.0, 1e-3);
  EXPECT_FALSE(d.feasible);
  EXPECT_NE(d.message.find("eps_lo"), std::string::npos) << d.message;
  std::cout << "[infeasible] " << d.message << "\n";
}

TEST(Checks, BadVerticesThrow) {
  MatrixXd A = MatrixXd::Zero(2, 2), B = MatrixXd::Zero(2, 1);
  EXPECT_THROW(synthesize({}, 0.1), std::invalid_argument);
  EXPECT_THROW(synthesize({{A, B}, {MatrixXd::Zero(3, 3), B}}, 0.1), std::invalid_argument);
  EXPECT_THROW(synthesize({{A, MatrixXd::Zero(3, 1)}}, 0.1), std::invalid_argument);
  EXPECT_THROW(synthesize({{A, B}}, std::nan("")), std::invalid_argument);
  EXPECT_THROW(max_decay_rate({{A, B}}, {}, 1.0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace trailercert::lmi
