// Tests of trailercert::lq: the thesis examples 4.2.5 and 4.3.3, the truck–dolly–trailer error
// model the project certifies, random systems, and every error path.
#include "trailercert/lq.hpp"

#include <cmath>
#include <iostream>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

namespace {

using Eigen::Index;
using Eigen::MatrixXd;
using trailercert::lq::CareSolution;
using trailercert::lq::Failure;
using trailercert::lq::LqError;
using trailercert::lq::Options;
using trailercert::lq::solve_care;
using trailercert::lq::solve_lyapunov;

MatrixXd diag(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Index>(values.size()));
  Index i = 0;
  for (double x : values) v(i++) = x;
  return v.asDiagonal();
}

double min_eigenvalue(const MatrixXd& S) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

double spectral_abscissa(const MatrixXd& A) { return Eigen::EigenSolver<MatrixXd>(A, false).eigenvalues().real().maxCoeff(); }

// The cost matrix ∫₀^∞ e^{Aᵀt} W e^{At} dt from matrix exponentials only (no Lyapunov solver):
// Van Loan's block exponential gives the integral over one step h, then doubling
// P_{2T} = P_T + Φ_Tᵀ P_T Φ_T, Φ_{2T} = Φ_T².
MatrixXd cost_integral(const MatrixXd& A, const MatrixXd& W) {
  const Index n = A.rows();
  const double h = 0.05;
  MatrixXd M(2 * n, 2 * n);
  M << -A.transpose(), W, MatrixXd::Zero(n, n), A;
  const MatrixXd F = (M * h).exp();
  MatrixXd Phi = F.bottomRightCorner(n, n);
  MatrixXd P = Phi.transpose() * F.topRightCorner(n, n);
  for (int k = 0; k < 80 && Phi.norm() > 1e-20; ++k) {
    P += Phi.transpose() * P * Phi;
    Phi = Phi * Phi;
  }
  return 0.5 * (P + P.transpose());
}

// Properties every CARE solution must have, independent of how it was computed.
void expect_valid(const CareSolution& s, const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                  double residual_bound) {
  const MatrixXd G = B * R.llt().solve(B.transpose());
  const MatrixXd res = A.transpose() * s.P + s.P * A - s.P * G * s.P + Q;
  EXPECT_LE(res.norm() / std::max(1.0, s.P.norm()), residual_bound * 10);  // recomputed here, not trusted
  EXPECT_LE(s.residual, residual_bound);
  EXPECT_LE((s.P - s.P.transpose()).norm(), 1e-14 * std::max(1.0, s.P.norm()));
  EXPECT_GE(min_eigenvalue(s.P), -1e-9 * std::max(1.0, s.P.norm()));
  EXPECT_LE((s.K + R.llt().solve(B.transpose() * s.P)).norm(), 1e-12 * std::max(1.0, s.K.norm()));
  EXPECT_LT(spectral_abscissa(A + B * s.K), 0.0);
  EXPECT_LT(s.closed_loop_eigenvalues.real().maxCoeff(), 0.0);
}

// Thesis 4.2.5, (4.26) at v = 1, κ = 0: the gain (4.27).
TEST(Care, ThesisExample425BicycleTrajectoryTracking) {
  MatrixXd A = MatrixXd::Zero(3, 3);
  A(1, 2) = 1;
  MatrixXd B = MatrixXd::Zero(3, 2);
  B(0, 0) = 1;
  B(2, 1) = 1;
  const MatrixXd Q = diag({1, 1, 10}), R = diag({10, 40});
  const CareSolution s = solve_care(A, B, Q, R);
  MatrixXd K_thesis(2, 3);
  K_thesis << -0.3162, 0, 0, 0, -0.1581, -0.7525;
  std::cout << "4.2.5 K =\n" << s.K << "\nresidual " << s.residual << ", Newton steps " << s.newton_steps << "\n";
  EXPECT_LE((s.K - K_thesis).cwiseAbs().maxCoeff(), 5e-5);
  // Decoupled closed forms: scalar integrator and double integrator.
  EXPECT_NEAR(s.K(0, 0), -1 / std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(s.K(1, 1), -std::sqrt(1 / 40.0), 1e-12);
  EXPECT_NEAR(s.K(1, 2), -std::sqrt((10 + 2 * std::sqrt(40.0)) / 40), 1e-12);
  expect_valid(s, A, B, Q, R, 1e-12);
}

// Thesis 4.3.3, (4.44) at κ0 = 0: K_LQ = −[0.22, 0.70] as printed.
TEST(Care, ThesisExample433BicyclePathFollowing) {
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  const MatrixXd Q = MatrixXd::Identity(2, 2) / 20, R = MatrixXd::Identity(1, 1);
  const CareSolution s = solve_care(A, B, Q, R);
  std::cout << "4.3.3 K = " << s.K << ", residual " << s.residual << "\n";
  // The thesis truncates to two digits: the exact gain is −[0.2236, 0.7051], so "0.70" is
  // 0.7051 cut, not rounded (rounding would print 0.71); compare the way it was printed.
  EXPECT_EQ(std::floor(-100 * s.K(0, 0)), 22);
  EXPECT_EQ(std::floor(-100 * s.K(0, 1)), 70);
  const double q = 1.0 / 20;
  EXPECT_NEAR(s.K(0, 0), -std::sqrt(q), 1e-10);
  EXPECT_NEAR(s.K(0, 1), -std::sqrt(2 * std::sqrt(q) + q), 1e-10);
  expect_valid(s, A, B, Q, R, 1e-12);
}

// The truck–dolly–trailer straight-path error model, driven backwards (A = −A0, B = −B0).
struct Truck {
  MatrixXd A, B;
  Truck() {
    const double L2 = 3.9, L3 = 8.0, M1 = 1.7;
    MatrixXd A0(4, 4), B0(4, 1);
    A0 << 0, 1, 0, 0, 0, 0, 1 / L3, 0, 0, 0, -1 / L3, 1 / L2, 0, 0, 0, -1 / L2;
    B0 << 0, 0, -M1 / L2, (L2 + M1) / L2;
    A = -A0;
    B = -B0;
  }
};

class TruckCare : public ::testing::TestWithParam<int> {};

TEST_P(TruckCare, StabilizingOptimalAndMatchesTheCostIntegral) {
  const Truck t;
  MatrixXd Q, R;
  switch (GetParam()) {
    case 0: Q = MatrixXd::Identity(4, 4), R = MatrixXd::Identity(1, 1); break;
    case 1: Q = diag({2, 0.5, 1, 0.1}), R = MatrixXd::Constant(1, 1, 0.3); break;
    default: Q = diag({1, 0, 0, 0}), R = MatrixXd::Constant(1, 1, 5); break;  // singular Q, observable via x1
  }
  const CareSolution s = solve_care(t.A, t.B, Q, R);
  std::cout << s.FullReport();
  EXPECT_LE(s.residual, 1e-10);
  expect_valid(s, t.A, t.B, Q, R, 1e-10);
  EXPECT_GT(min_eigenvalue(s.P), 0.0);  // (A, Q^½) observable here, so P ≻ 0
  const MatrixXd Acl = t.A + t.B * s.K, W = Q + s.K.transpose() * R * s.K;
  const MatrixXd P_exp = cost_integral(Acl, W);
  EXPECT_LE((P_exp - s.P).norm(), 1e-9 * s.P.norm()) << "P =\n" << s.P << "\ncost integral =\n" << P_exp;
  EXPECT_LE((solve_lyapunov(Acl, W) - s.P).norm(), 1e-9 * s.P.norm());
  // Optimality: any other stabilizing gain costs at least as much, for every initial state.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 5; ++k) {
    MatrixXd K2 = s.K;
    for (Index j = 0; j < K2.cols(); ++j) K2(0, j) += 0.05 * normal(rng) * (1 + std::abs(s.K(0, j)));
    if (spectral_abscissa(t.A + t.B * K2) >= 0) continue;
    const MatrixXd P2 = solve_lyapunov(t.A + t.B * K2, Q + K2.transpose() * R * K2);
    EXPECT_GE(min_eigenvalue(0.5 * (P2 + P2.transpose()) - s.P), -1e-9 * s.P.norm());
    EXPECT_GT(P2.trace(), s.P.trace());
  }
}

INSTANTIATE_TEST_SUITE_P(QR, TruckCare, ::testing::Values(0, 1, 2));

TEST(Care, RandomStabilizableSystems) {
  std::mt19937 rng(20240611);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> pick_n(1, 6), pick_m(1, 3);
  auto random = [&](Index r, Index c) { return MatrixXd(MatrixXd::NullaryExpr(r, c, [&] { return normal(rng); })); };
  int solved = 0;
  double worst_residual = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Index n = pick_n(rng), m = pick_m(rng);
    const Index p = std::uniform_int_distribution<Index>(1, n)(rng);  // rank of Q, often singular
    const MatrixXd A = random(n, n), B = random(n, m), C = random(p, n), N = random(m, m);
    const MatrixXd Q = C.transpose() * C, R = N.transpose() * N + 0.5 * MatrixXd::Identity(m, m);
    ASSERT_TRUE(trailercert::lq::is_stabilizable(A, B)) << "trial " << trial;
    ASSERT_TRUE(trailercert::lq::is_detectable(A, C)) << "trial " << trial;
    const CareSolution s = solve_care(A, B, Q, R);
    expect_valid(s, A, B, Q, R, 1e-10);
    worst_residual = std::max(worst_residual, s.residual);
    // The Newton–Kleinman fixed point: the Lyapunov equation of the returned gain gives P back.
    const MatrixXd P_next = solve_lyapunov(A + B * s.K, Q + s.K.transpose() * R * s.K);
    EXPECT_LE((P_next - s.P).norm(), 1e-8 * std::max(1.0, s.P.norm())) << "trial " << trial;
    // The sign function alone already lands near the same P (the refinement only polishes).
    Options raw;
    raw.max_newton_steps = 0;
    raw.residual_tolerance = 1e-4;
    const CareSolution s0 = solve_care(A, B, Q, R, raw);
    EXPECT_EQ(s0.newton_steps, 0);
    EXPECT_LE((s0.P - s.P).norm(), 1e-5 * std::max(1.0, s.P.norm())) << "trial " << trial;
    ++solved;
  }
  std::cout << "random systems solved: " << solved << ", worst residual " << worst_residual << "\n";
  EXPECT_EQ(solved, 60);
}

TEST(Care, StableUnreachableModeIsFine) {
  // PBH only tests Re λ ≥ 0: the mode at −1 needs no input.
  const MatrixXd A = diag({-1, 1}), B = (MatrixXd(2, 1) << 0, 1).finished();
  const MatrixXd Q = MatrixXd::Identity(2, 2), R = MatrixXd::Identity(1, 1);
  const CareSolution s = solve_care(A, B, Q, R);
  expect_valid(s, A, B, Q, R, 1e-12);
  EXPECT_NEAR(s.P(0, 0), 0.5, 1e-12);              // −2p + 1 = 0 for the uncontrolled mode
  EXPECT_NEAR(s.P(1, 1), 1 + std::sqrt(2.0), 1e-12);  // 2p − p² + 1 = 0
}

TEST(Care, ZeroCostOnStableSystemGivesZero) {
  const MatrixXd A = diag({-1, -2}), B = MatrixXd::Ones(2, 1);
  const CareSolution s = solve_care(A, B, MatrixXd::Zero(2, 2), MatrixXd::Identity(1, 1));
  EXPECT_LE(s.P.norm(), 1e-14);
  EXPECT_LE(s.K.norm(), 1e-14);
}

Failure failure_of(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                   std::string* message = nullptr) {
  try {
    solve_care(A, B, Q, R);
  } catch (const LqError& e) {
    if (message) *message = e.what();
    return e.failure();
  }
  ADD_FAILURE() << "solve_care did not throw";
  return Failure::numerical;
}

TEST(CareErrors, NotStabilizable) {
  const MatrixXd A = diag({0.25, -1}), B = (MatrixXd(2, 1) << 0, 1).finished();
  std::string message;
  EXPECT_EQ(failure_of(A, B, MatrixXd::Identity(2, 2), MatrixXd::Identity(1, 1), &message), Failure::not_stabilizable);
  EXPECT_NE(message.find("not stabilizable"), std::string::npos) << message;
  EXPECT_NE(message.find("0.25"), std::string::npos) << message;
  EXPECT_FALSE(trailercert::lq::is_stabilizable(A, B));
  // An uncontrollable pair of complex modes on the imaginary axis.
  MatrixXd A2 = MatrixXd::Zero(3, 3);
  A2(0, 1) = 2;
  A2(1, 0) = -2;
  A2(2, 2) = 1;
  const MatrixXd B2 = (MatrixXd(3, 1) << 0, 0, 1).finished();
  EXPECT_EQ(failure_of(A2, B2, MatrixXd::Identity(3, 3), MatrixXd::Identity(1, 1), &message), Failure::not_stabilizable);
  EXPECT_NE(message.find("2i"), std::string::npos) << message;
}

TEST(CareErrors, NotDetectable) {
  const MatrixXd A = diag({0.5, -1}), B = MatrixXd::Identity(2, 2);
  std::string message;
  EXPECT_EQ(failure_of(A, B, diag({0, 1}), MatrixXd::Identity(2, 2), &message), Failure::not_detectable);
  EXPECT_NE(message.find("0.5"), std::string::npos) << message;
  EXPECT_FALSE(trailercert::lq::is_detectable(A, (MatrixXd(1, 2) << 0, 1).finished()));
  EXPECT_TRUE(trailercert::lq::is_detectable(A, (MatrixXd(1, 2) << 1, 0).finished()));
  // Double integrator observed only through the velocity: the position mode at 0 is invisible.
  MatrixXd A2(2, 2), B2(2, 1);
  A2 << 0, 1, 0, 0;
  B2 << 0, 1;
  EXPECT_EQ(failure_of(A2, B2, diag({0, 1}), MatrixXd::Identity(1, 1)), Failure::not_detectable);
}

TEST(CareErrors, BadWeightsAndDimensions) {
  const MatrixXd A = diag({1, 2}), B = MatrixXd::Identity(2, 2), Q = MatrixXd::Identity(2, 2);
  std::string message;
  EXPECT_EQ(failure_of(A, B, Q, diag({1, -1}), &message), Failure::r_not_positive_definite);
  EXPECT_NE(message.find("R"), std::string::npos);
  EXPECT_EQ(failure_of(A, B, Q, MatrixXd::Zero(2, 2)), Failure::r_not_positive_definite);
  EXPECT_EQ(failure_of(A, B, Q, (MatrixXd(2, 2) << 1, 0.5, 0, 1).finished()), Failure::r_not_positive_definite);
  EXPECT_EQ(failure_of(A, B, diag({1, -1}), MatrixXd::Identity(2, 2)), Failure::q_not_positive_semidefinite);
  EXPECT_EQ(failure_of(A, B, (MatrixXd(2, 2) << 1, 1, 0, 1).finished(), MatrixXd::Identity(2, 2)),
            Failure::q_not_positive_semidefinite);
  EXPECT_EQ(failure_of(A, MatrixXd::Identity(3, 2), Q, MatrixXd::Identity(2, 2), &message), Failure::bad_dimensions);
  EXPECT_NE(message.find("3x2"), std::string::npos) << message;
  EXPECT_EQ(failure_of(A, B, Q, MatrixXd::Identity(1, 1)), Failure::bad_dimensions);
  EXPECT_EQ(failure_of(A, B, MatrixXd::Identity(3, 3), MatrixXd::Identity(2, 2)), Failure::bad_dimensions);
  EXPECT_EQ(failure_of(MatrixXd::Identity(2, 3), B, Q, MatrixXd::Identity(2, 2)), Failure::bad_dimensions);
  EXPECT_EQ(failure_of(MatrixXd(0, 0), MatrixXd(0, 1), MatrixXd(0, 0), MatrixXd::Identity(1, 1)),
            Failure::bad_dimensions);
  MatrixXd An = A;
  An(0, 1) = std::nan("");
  EXPECT_EQ(failure_of(An, B, Q, MatrixXd::Identity(2, 2)), Failure::non_finite_input);
}

TEST(CareErrors, HamiltonianEigenvaluesOnTheImaginaryAxis) {
  // Reachable only through a 1e-12 input: H has eigenvalues ±1e-12, numerically on the axis.
  std::string message;
  EXPECT_EQ(failure_of(MatrixXd::Zero(1, 1), MatrixXd::Constant(1, 1, 1e-12), MatrixXd::Identity(1, 1),
                       MatrixXd::Identity(1, 1), &message),
            Failure::hamiltonian_has_imaginary_eigenvalues);
  EXPECT_NE(message.find("imaginary axis"), std::string::npos) << message;
}

TEST(Options, IsValidNamesTheField) {
  std::string why;
  EXPECT_TRUE(Options{}.IsValid(&why));
  Options o;
  o.residual_tolerance = -1e-9;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("residual_tolerance"), std::string::npos) << why;
  EXPECT_NE(why.find("-1e-09"), std::string::npos) << why;
  o = Options{};
  o.rank_tolerance = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("rank_tolerance"), std::string::npos) << why;
  o = Options{};
  o.max_newton_steps = -3;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_newton_steps"), std::string::npos) << why;
  EXPECT_THROW(solve_care(MatrixXd::Identity(1, 1), MatrixXd::Identity(1, 1), MatrixXd::Identity(1, 1),
                          MatrixXd::Identity(1, 1), o),
               std::invalid_argument);
}

TEST(Options, FailureNamesAreDistinct) {
  const Failure all[] = {Failure::bad_dimensions, Failure::non_finite_input, Failure::r_not_positive_definite,
                         Failure::q_not_positive_semidefinite, Failure::not_stabilizable, Failure::not_detectable,
                         Failure::hamiltonian_has_imaginary_eigenvalues, Failure::numerical};
  for (Failure a : all)
    for (Failure b : all) EXPECT_EQ(a == b, to_string(a) == to_string(b));
  EXPECT_EQ(to_string(Failure::not_stabilizable), "not-stabilizable");
}

TEST(Lyapunov, ResidualOnRandomStableMatrices) {
  std::mt19937 rng(42);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 40; ++trial) {
    const Index n = 1 + trial % 8;
    MatrixXd A = MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
    A -= (spectral_abscissa(A) + 0.1 + 0.5 * std::abs(normal(rng))) * MatrixXd::Identity(n, n);
    MatrixXd Q = MatrixXd::NullaryExpr(n, n, [&] { return normal(rng); });
    if (trial % 2 == 0) Q = Q * Q.transpose();  // the symmetric case the CARE uses; odd: general Q
    const MatrixXd X = solve_lyapunov(A, Q);
    const double scale = Q.norm() + 2 * A.norm() * X.norm();
    EXPECT_LE((A.transpose() * X + X * A + Q).norm(), 1e-13 * scale) << "trial " << trial;
    if (trial % 2 == 0) {
      EXPECT_LE((X - X.transpose()).norm(), 1e-12 * X.norm());
      EXPECT_GE(min_eigenvalue(X), -1e-12 * X.norm());  // A Hurwitz, Q ⪰ 0 ⇒ X ⪰ 0
    }
  }
}

TEST(Lyapunov, SingularAndBadDimensions) {
  try {
    solve_lyapunov(diag({1, -1}), MatrixXd::Identity(2, 2));  // 1 and −1: A and −Aᵀ share 1
    ADD_FAILURE() << "no throw";
  } catch (const LqError& e) {
    EXPECT_EQ(e.failure(), Failure::numerical);
  }
  try {
    solve_lyapunov(MatrixXd::Identity(2, 2), MatrixXd::Identity(3, 3));
    ADD_FAILURE() << "no throw";
  } catch (const LqError& e) {
    EXPECT_EQ(e.failure(), Failure::bad_dimensions);
  }
}

}  // namespace
