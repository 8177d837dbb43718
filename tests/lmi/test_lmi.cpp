// The modeling layer: the compiled sdp::Problem entry by entry, expression algebra against dense
// computation at random points, the checks that throw, and a small solve with a known optimum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include "trailercert/lmi.hpp"

namespace trailercert::lmi {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd random_matrix(std::mt19937& rng, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> normal;
  MatrixXd m(r, c);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

using Key = std::tuple<int, int, int, int, double>;
std::vector<Key> sorted_entries(const sdp::Problem& p) {
  std::vector<Key> out;
  for (const sdp::Entry& e : p.entries) out.emplace_back(e.matrix, e.block, e.row, e.col, e.value);
  std::sort(out.begin(), out.end());
  return out;
}

// minimize x + y + 3  s.t.  [[x, 1], [1, y]] − 0.5·I ⪰ 0,  x − y − 2 ⪰ 0.
// With u = x − ½, v = y − ½: uv ≥ 1, u − v ≥ 2 → v = √2 − 1, u = √2 + 1, optimum 2√2 + 4.
struct Tiny {
  Program prog;
  MatrixVariable x, y;
  Tiny() {
    x = prog.scalar("x");
    y = prog.scalar("y");
    MatrixXd ones(1, 1);
    ones << 1.0;
    prog.add_psd(block({{x, ones}, {ones, y}}), 0.5, "2x2");
    prog.add_psd(x - y - 2.0 * AffineMatrix::identity(1), 0.0, "x - y >= 2");
    prog.minimize(x + y + 3.0 * AffineMatrix::identity(1));
  }
};

TEST(Compile, TinyProgramEntriesByHand) {
  Tiny t;
  const sdp::Problem p = t.prog.compile();
  EXPECT_EQ(p.num_variables, 2);
  ASSERT_EQ(p.blocks.size(), 2u);
  EXPECT_EQ(p.blocks[0].kind, sdp::BlockKind::psd);
  EXPECT_EQ(p.blocks[0].dim, 2);
  EXPECT_EQ(p.blocks[1].dim, 1);
  ASSERT_EQ(p.c.size(), 2);
  EXPECT_EQ(p.c[0], 1.0);
  EXPECT_EQ(p.c[1], 1.0);
  EXPECT_TRUE(p.validate().empty()) << p.validate();
  // F₀ = −(G₀ − margin·I): block 0 G₀ = [[0,1],[1,0]], margin ½; block 1 G₀ = −2.
  std::vector<Key> expected = {
      {0, 0, 0, 0, 0.5}, {0, 0, 0, 1, -1.0}, {0, 0, 1, 1, 0.5}, {0, 1, 0, 0, 2.0},
      {1, 0, 0, 0, 1.0}, {1, 1, 0, 0, 1.0},  {2, 0, 1, 1, 1.0}, {2, 1, 0, 0, -1.0}};
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(sorted_entries(p), expected);
  // Written in the SDP solver's own order — block, matrix (F₀ first), col, row — so that
  // neither Problem::validate nor the solver's setup has to sort them.
  EXPECT_TRUE(std::is_sorted(p.entries.begin(), p.entries.end(), [](const sdp::Entry& a, const sdp::Entry& b) {
    return std::tie(a.block, a.matrix, a.col, a.row) < std::tie(b.block, b.matrix, b.col, b.row);
  }));
}

TEST(Solve, TinyProgramKnownOptimum) {
  Tiny t;
  const Solution s = t.prog.solve();
  ASSERT_EQ(s.status, sdp::Status::solved) << s.message;
  EXPECT_NEAR(s.objective, 2.0 * std::sqrt(2.0) + 4.0, 1e-6);
  EXPECT_NEAR(s.scalar_value(t.x), std::sqrt(2.0) + 1.5, 1e-5);
  EXPECT_NEAR(s.scalar_value(t.y), std::sqrt(2.0) - 0.5, 1e-5);
  ASSERT_EQ(s.constraint_min_eigenvalues.size(), 2u);
  for (double e : s.constraint_min_eigenvalues) EXPECT_GT(e, -1e-7);
}

TEST(Solve, InfeasibleProgramNamesTheConflict) {
  Program prog;
  const MatrixVariable x = prog.scalar("x");
  prog.add_psd(x, 1.0, "x >= 1");
  prog.add_psd(-x, 0.0, "x <= 0");
  prog.add_psd(AffineMatrix::identity(3) + 0.0 * x * MatrixXd::Identity(3, 3), 0.0, "idle");
  const Solution s = prog.solve();
  EXPECT_EQ(s.status, sdp::Status::primal_infeasible);
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(std::isnan(s.objective));
  EXPECT_NE(s.message.find("infeasibility certificate"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("'x >= 1'"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("'x <= 0'"), std::string::npos) << s.message;
}

TEST(Variables, LayoutAndNames) {
  Program prog;
  const MatrixVariable S = prog.symmetric(3, "S");
  const MatrixVariable Y = prog.full(2, 3, "Y");
  const MatrixVariable t = prog.scalar("t");
  EXPECT_EQ(prog.num_variables(), 6 + 6 + 1);
  EXPECT_EQ(S.first_index(), 0);
  EXPECT_EQ(S.count(), 6);
  EXPECT_TRUE(S.symmetric());
  EXPECT_EQ(Y.first_index(), 6);
  EXPECT_EQ(t.first_index(), 12);
  EXPECT_EQ(prog.variable_name(1), "S(0,1)");
  EXPECT_EQ(prog.variable_name(7), "Y(1,0)");  // column-major
  EXPECT_EQ(prog.variable_name(12), "t");
  VectorXd x = VectorXd::LinSpaced(13, 1.0, 13.0);
  MatrixXd Sx(3, 3);
  Sx << 1, 2, 3, 2, 4, 5, 3, 5, 6;  // the upper triangle row by row
  EXPECT_EQ(S.evaluate(x), Sx);
  MatrixXd Yx(2, 3);
  Yx << 7, 9, 11, 8, 10, 12;
  EXPECT_EQ(Y.evaluate(x), Yx);
  EXPECT_EQ(t.evaluate(x)(0, 0), 13.0);
  EXPECT_THROW(static_cast<void>(S.evaluate(x.head(3))), std::invalid_argument);
}

TEST(Algebra, IdentitiesAtRandomPoints) {
  std::mt19937 rng(20240611);
  for (int trial = 0; trial < 20; ++trial) {
    Program prog;
    const MatrixVariable S = prog.symmetric(3, "S");
    const MatrixVariable Y = prog.full(2, 3, "Y");
    const MatrixVariable t = prog.scalar("t");
    const MatrixXd A = random_matrix(rng, 3, 3), B = random_matrix(rng, 3, 2),
                   C = random_matrix(rng, 2, 2), D = random_matrix(rng, 4, 3);
    const VectorXd x = random_matrix(rng, prog.num_variables(), 1);
    const MatrixXd Sx = S.evaluate(x), Yx = Y.evaluate(x);
    const double tx = t.evaluate(x)(0, 0);
    const double tol = 1e-12;

    EXPECT_TRUE((A * S).evaluate(x).isApprox(A * Sx, tol));
    EXPECT_TRUE((S * A).evaluate(x).isApprox(Sx * A, tol));
    EXPECT_TRUE((D * S * A.transpose()).evaluate(x).isApprox(D * Sx * A.transpose(), tol));
    const AffineMatrix X = A * S + B * Y;
    EXPECT_TRUE(X.evaluate(x).isApprox(A * Sx + B * Yx, tol));
    EXPECT_TRUE(X.transpose().evaluate(x).isApprox((A * Sx + B * Yx).transpose(), tol));
    EXPECT_TRUE(transpose(X.transpose()).evaluate(x).isApprox(X.evaluate(x), tol));
    EXPECT_TRUE((X + X.transpose()).is_symmetric());
    EXPECT_FALSE(X.is_symmetric());
    EXPECT_TRUE((C * Y - Y * A).evaluate(x).isApprox(C * Yx - Yx * A, tol));
    EXPECT_TRUE((-(2.5 * S) + A - S * 0.5).evaluate(x).isApprox(-3.0 * Sx + A, tol));
    EXPECT_TRUE((t * A).evaluate(x).isApprox(tx * A, tol));   // a 1×1 factor scales
    EXPECT_TRUE((A * t).evaluate(x).isApprox(tx * A, tol));

    // Block assembly equals the dense assembly; stacks are its special cases.
    const AffineMatrix M = block({{S, Y.transpose()}, {Y, t * C}});
    MatrixXd Md(5, 5);
    Md << Sx, Yx.transpose(), Yx, tx * C;
    EXPECT_EQ(M.rows(), 5);
    EXPECT_TRUE(M.evaluate(x).isApprox(Md, tol));
    MatrixXd V(5, 3);
    V << Sx, Yx;
    EXPECT_TRUE(vstack({S, Y}).evaluate(x).isApprox(V, tol));
    EXPECT_TRUE(hstack({S, Y.transpose()}).evaluate(x).isApprox(Md.topRows(3), tol));
  }
}

TEST(Algebra, DuplicatesMergeAndCancel) {
  Program prog;
  const MatrixVariable S = prog.symmetric(2, "S");
  const AffineMatrix twice = S + S;
  ASSERT_EQ(twice.terms().size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(twice.terms()[k].coefficient, 2.0 * S.terms()[k].coefficient);
  AffineMatrix e = AffineMatrix::zero(2, 2);
  e.add_term(1, MatrixXd::Ones(2, 2));
  e.add_term(1, MatrixXd::Ones(2, 2));
  e.add_term(0, MatrixXd::Identity(2, 2));
  ASSERT_EQ(e.terms().size(), 2u);
  EXPECT_EQ(e.terms()[0].index, 0);  // kept sorted
  EXPECT_EQ(e.terms()[1].coefficient, 2.0 * MatrixXd::Ones(2, 2));
  // B = 0 contributes no terms at all.
  EXPECT_TRUE((MatrixXd::Zero(2, 2) * S).terms().empty());
  // A cancelled term compiles to no entries.
  Program p2;
  const MatrixVariable s2 = p2.symmetric(2, "S");
  p2.add_psd(s2 - s2 + AffineMatrix::identity(2), 0.0);
  EXPECT_EQ(p2.compile().entries.size(), 2u);  // the two diagonal entries of F₀
}

TEST(Checks, AsymmetricAndNonSquareConstraintsThrow) {
  std::mt19937 rng(7);
  Program prog;
  const MatrixVariable S = prog.symmetric(3, "S");
  const MatrixVariable Y = prog.full(2, 3, "Y");
  const MatrixXd A = random_matrix(rng, 3, 3);
  EXPECT_THROW(prog.add_psd(A * S), std::invalid_argument);             // a coefficient
  EXPECT_THROW(prog.add_psd(S + A), std::invalid_argument);             // the constant
  EXPECT_THROW(prog.add_psd(Y), std::invalid_argument);                 // not square
  EXPECT_THROW(prog.add_psd(S, -1.0), std::invalid_argument);           // negative margin
  EXPECT_THROW(prog.add_psd(S, std::nan("")), std::invalid_argument);
  EXPECT_THROW(prog.minimize(S), std::invalid_argument);                // not 1×1
  // Asymmetry at the rounding level is accepted; the compiled entries are symmetrized.
  MatrixXd tiny = MatrixXd::Zero(3, 3);
  tiny(0, 1) = 1e-14;
  EXPECT_NO_THROW(prog.add_psd(S + AffineMatrix::identity(3) + tiny));
  EXPECT_EQ(prog.constraints().size(), 1u);
  // A variable of another program.
  Program other;
  const MatrixVariable big = other.symmetric(6, "Q");
  EXPECT_THROW(prog.add_psd(big.transpose() * MatrixXd::Identity(6, 6)), std::invalid_argument);
}

TEST(Checks, DimensionMismatchNamesBothShapes) {
  Program prog;
  const MatrixVariable S = prog.symmetric(3, "S");
  const MatrixVariable Y = prog.full(2, 3, "Y");
  const auto message = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "(no exception)";
  };
  std::string m = message([&] { static_cast<void>(S + Y); });
  EXPECT_NE(m.find("3x3"), std::string::npos) << m;
  EXPECT_NE(m.find("2x3"), std::string::npos) << m;
  m = message([&] { static_cast<void>(MatrixXd::Ones(2, 2) * S); });
  EXPECT_NE(m.find("2x2"), std::string::npos) << m;
  EXPECT_NE(m.find("3x3"), std::string::npos) << m;
  m = message([&] { static_cast<void>(Y * MatrixXd::Ones(2, 4)); });
  EXPECT_NE(m.find("2x3"), std::string::npos) << m;
  EXPECT_NE(m.find("2x4"), std::string::npos) << m;
  m = message([&] { static_cast<void>(block({{S, Y}, {Y, S}})); });
  EXPECT_NE(m.find("2x3"), std::string::npos) << m;
  m = message([&] { static_cast<void>(vstack({S, Y.transpose()})); });
  EXPECT_NE(m.find("3x2"), std::string::npos) << m;
  EXPECT_NE(m.find("3x3"), std::string::npos) << m;
}

}  // namespace
}  // namespace trailercert::lmi
