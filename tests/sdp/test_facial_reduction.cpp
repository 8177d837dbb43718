// Facial reduction (src/facial_reduction.hpp, Settings::facial_reduction): the face that a
// zero-cost semidefinite constraint certifies, the reduced data against Vᵀ Fⱼ V formed densely,
// and solves on the face against solves of the problem as given, each result checked on the
// original problem's data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "facial_reduction.hpp"  // src/
#include "sdp_test_support.hpp"
#include "trailercert/sdp.hpp"

namespace trailercert::sdp {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using testing::add_dense;
using testing::combine;
using testing::graph_partition;
using testing::inner_products;
using testing::min_eigenvalue;
using testing::worst_of;

MatrixXd random_symmetric(std::mt19937& rng, int n) {
  std::normal_distribution<double> normal;
  MatrixXd F(n, n);
  for (int a = 0; a < n * n; ++a) F.data()[a] = normal(rng);
  return 0.5 * (F + F.transpose());
}

// V of a face: the basis of null(Fᵢ) on its block, n × |N| (the identity on N, R on P).
MatrixXd basis(const detail::FaceBlock& face, int n) {
  MatrixXd V = MatrixXd::Zero(n, static_cast<Eigen::Index>(face.kept.size()));
  for (std::size_t a = 0; a < face.kept.size(); ++a) V(face.kept[a], static_cast<Eigen::Index>(a)) = 1.0;
  for (std::size_t p = 0; p < face.pivots.size(); ++p)
    for (std::size_t c = 0; c < face.coupled.size(); ++c)
      V(face.pivots[p], face.coupled[c]) = face.R(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(c));
  return V;
}

// Blocks PSD 6, LP 3, PSD 4 and four constraints with random data, but for F₁ (c₁ = 0): L Lᵀ of
// rank 2 on the first block's coordinates 0–3 and 2 on the LP block's coordinate 1.
Problem mixed_blocks(unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Problem p;
  p.num_variables = 4;
  p.blocks = {{BlockKind::psd, 6}, {BlockKind::lp, 3}, {BlockKind::psd, 4}};
  p.c = VectorXd(4);
  for (int i = 0; i < 4; ++i) p.c[i] = i == 0 ? 0.0 : normal(rng);
  MatrixXd L = MatrixXd::Zero(6, 2);
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 2; ++k) L(r, k) = normal(rng);
  add_dense(p, 1, 0, L * L.transpose());
  p.add(1, 1, 1, 1, 2.0);
  for (int j = 0; j <= 4; ++j) {
    if (j == 1) continue;
    add_dense(p, j, 0, random_symmetric(rng, 6));
    add_dense(p, j, 1, random_symmetric(rng, 3).diagonal().asDiagonal().toDenseMatrix());
    add_dense(p, j, 2, random_symmetric(rng, 4));
  }
  return p;
}

TEST(FacialReduction, TheReducedDataAreTheCongruenceOnTheFace) {
  const Problem p = mixed_blocks(3);
  const auto face = detail::find_face_reduction(p);
  ASSERT_TRUE(face.has_value());
  EXPECT_EQ(face->variable, 0);
  EXPECT_EQ(face->sign, 1.0);
  EXPECT_EQ(face->rank, 3);  // 2 on the PSD block, 1 on the LP block
  ASSERT_EQ(face->faces.size(), 2u);
  const Problem& q = face->reduced;
  ASSERT_TRUE(q.validate().empty()) << q.validate();
  EXPECT_EQ(q.num_variables, 3);
  ASSERT_EQ(q.blocks.size(), 3u);
  EXPECT_EQ(q.blocks[0].dim, 4);
  EXPECT_EQ(q.blocks[1].dim, 2);
  EXPECT_EQ(q.blocks[1].kind, BlockKind::lp);
  EXPECT_EQ(q.blocks[2].dim, 4);
  EXPECT_EQ(q.c[0], p.c[1]);
  // F₁ V = 0 on both faces; the pivots lie in F₁'s support.
  const auto F1 = combine(p, [](int i) { return i == 1 ? 1.0 : 0.0; });
  std::vector<MatrixXd> V(3);
  for (const detail::FaceBlock& f : face->faces) {
    V[static_cast<std::size_t>(f.block)] = basis(f, p.blocks[static_cast<std::size_t>(f.block)].dim);
    EXPECT_LE((F1[static_cast<std::size_t>(f.block)] * V[static_cast<std::size_t>(f.block)]).norm(), 1e-12 * F1[static_cast<std::size_t>(f.block)].norm())
        << "block " << f.block;
    if (f.block == 0)
      for (int pivot : f.pivots) EXPECT_LT(pivot, 4);  // within F₁'s support
    else
      EXPECT_EQ(f.pivots, std::vector<int>{1});
  }
  V[2] = MatrixXd::Identity(4, 4);
  // Every other F̂ⱼ (j renumbered past x₁) is Vᵀ Fⱼ V.
  for (int j = 0; j <= 4; ++j) {
    if (j == 1) continue;
    const int reduced = j == 0 ? 0 : j - 1;
    const auto F = combine(p, [&](int i) { return i == j ? 1.0 : 0.0; });
    const auto Fh = combine(q, [&](int i) { return i == reduced ? 1.0 : 0.0; });
    for (std::size_t k = 0; k < 3; ++k) {
      const MatrixXd expected = V[k].transpose() * F[k] * V[k];
      EXPECT_LE((Fh[k] - expected).norm(), 1e-12 * (1 + expected.norm())) << "F" << j << ", block " << k;
    }
  }
}

TEST(FacialReduction, OnlyAZeroCostSemidefiniteConstraintCertifiesAFace) {
  Problem p = mixed_blocks(5);
  p.c[0] = 0.5;  // a cost: ⟨F₁, Y⟩ = 0.5 says nothing about a face
  EXPECT_FALSE(detail::find_face_reduction(p).has_value());
  // One 2×2 block, c = (0, 1), and F₁ as given.
  auto with_f1 = [](std::initializer_list<Entry> f1) {
    Problem q;
    q.num_variables = 2;
    q.blocks = {{BlockKind::psd, 2}};
    q.c = VectorXd::Ones(2);
    q.c[0] = 0.0;
    for (const Entry& e : f1) q.add(1, 0, e.row, e.col, e.value);
    return q;
  };
  // F₁ indefinite with a positive diagonal, or with diagonal entries of both signs.
  for (const Problem& q : {with_f1({{1, 0, 0, 0, 1.0}, {1, 0, 1, 1, 1.0}, {1, 0, 0, 1, 2.0}}),
                           with_f1({{1, 0, 0, 0, 1.0}, {1, 0, 1, 1, -1.0}})}) {
    Problem r = q;
    r.add(2, 0, 0, 0, 1.0);
    r.add(2, 0, 1, 1, 1.0);
    EXPECT_FALSE(detail::find_face_reduction(r).has_value());
  }
  // A semidefinite F₁ certifies one.
  Problem q = with_f1({{1, 0, 0, 0, 1.0}});
  q.add(2, 0, 0, 0, 1.0);
  q.add(2, 0, 1, 1, 1.0);
  EXPECT_TRUE(detail::find_face_reduction(q).has_value());
  // But not when the face leaves another constraint without data (F₂ inside F₁'s range).
  q = with_f1({{1, 0, 0, 0, 1.0}});
  q.add(2, 0, 0, 0, 3.0);
  q.add(0, 0, 1, 1, 1.0);
  EXPECT_FALSE(detail::find_face_reduction(q).has_value());
}

// The solve on the face against the solve as given, on problems like SDPLIB's gpp (⟨J, Y⟩ = 0):
// the same optimum, the lifted solution checked on the original data, in fewer iterations.
TEST(FacialReduction, GraphPartitionsSolvedOnTheFaceMatchTheProblemAsGiven) {
  int on_face = 0, as_given = 0;
  for (auto [n, seed] : {std::pair{30, 2u}, std::pair{50, 5u}}) {
    SCOPED_TRACE(::testing::Message() << "n = " << n);
    const Problem p = graph_partition(n, seed);
    Settings s;
    s.precision = Precision::standard;
    const Result r = solve(p, s);
    s.facial_reduction = false;
    const Result plain = solve(p, s);
    EXPECT_EQ(r.info.facial_reductions, 1);
    EXPECT_EQ(plain.info.facial_reductions, 0);
    ASSERT_EQ(r.info.status, Status::solved) << r.info.FullReport();
    EXPECT_LE(worst_of(plain.info.dimacs), 1e-7) << plain.info.FullReport();
    EXPECT_NEAR(r.info.primal_objective, plain.info.primal_objective, 1e-6 * (1 + std::fabs(plain.info.primal_objective)));
    // Checked on the original data: the errors again, ⟨J, Y⟩ = 0, Y and Z in their cones.
    const auto& x = r.solution.x;
    EXPECT_LE(worst_of(dimacs_errors(p, x, r.solution.Z, r.solution.Y)), 1e-8);
    const VectorXd products = inner_products(p, r.solution.Y);
    EXPECT_LE(std::fabs(products[1]), 1e-9 * n);
    EXPECT_LE((products.tail(n) - p.c.tail(n)).norm(), 1e-8);
    EXPECT_GE(min_eigenvalue(r.solution.Y), -1e-12);
    const auto Z = combine(p, [&](int i) { return i == 0 ? -1.0 : x[i - 1]; });
    EXPECT_GE(min_eigenvalue(Z), -1e-8) << "x1 = " << x[0];
    on_face += r.info.iterations;
    as_given += plain.info.iterations;
  }
  EXPECT_LT(on_face, as_given);
  std::printf("graph partitions n = 30, 50, double: %d iterations on the face, %d as given\n", on_face, as_given);
}

// F₁ ⪯ 0 on two LP coordinates and, first, definite on a whole PSD block too: Y's block is 0 and
// leaves the problem, and so do those coordinates of the LP block; x₁ < 0 makes Z ⪰ 0 again.  A
// problem with a strictly feasible x₀ (Z(x₀) = I, x₀₁ = −5) and a dual point Y₀ that is zero on
// that block and those coordinates only.  Second, F₁ on the LP coordinates alone: then their bound
// on x₁ is the only one and binds, and Z is 0 at one of them.
TEST(FacialReduction, ANegativeConstraintRemovesItsBlockAndLpCoordinates) {
  for (bool on_psd_block : {true, false}) {
    SCOPED_TRACE(on_psd_block ? "F1 on a PSD block and the LP block" : "F1 on the LP block");
    std::mt19937 rng(17);
    std::normal_distribution<double> normal;
    Problem p;
    const int m = 5;
    p.num_variables = m;
    p.blocks = {{BlockKind::psd, 3}, {BlockKind::psd, 4}, {BlockKind::lp, 3}};
    MatrixXd M(3, 3);
    for (int a = 0; a < 9; ++a) M.data()[a] = normal(rng);
    const MatrixXd F1 = on_psd_block ? MatrixXd(-(M * M.transpose() + MatrixXd::Identity(3, 3))) : MatrixXd::Zero(3, 3);
    add_dense(p, 1, 0, F1);
    p.add(1, 2, 0, 0, -8.0);
    p.add(1, 2, 1, 1, -5.0);
    VectorXd x0(m);
    for (int i = 0; i < m; ++i) x0[i] = normal(rng);
    x0[0] = -5.0;  // Z at x₁ = 0 is then far from PSD: the lift needs x₁ < 0
    MatrixXd G(4, 4);
    for (int a = 0; a < 16; ++a) G.data()[a] = normal(rng);
    const MatrixXd Y0 = G * G.transpose() + MatrixXd::Identity(4, 4);  // on block 2; 0 on block 1
    MatrixXd H3(3, 3);
    for (int a = 0; a < 9; ++a) H3.data()[a] = normal(rng);
    const MatrixXd Y0_first = on_psd_block ? MatrixXd::Zero(3, 3) : MatrixXd(H3 * H3.transpose() + MatrixXd::Identity(3, 3));
    const VectorXd y0_lp = (VectorXd(3) << 0.0, 0.0, 2.0).finished();
    // F₀ = Σ x₀ⱼFⱼ − I, so that Z(x₀) = I.
    std::vector<MatrixXd> F0 = {x0[0] * F1 - MatrixXd::Identity(3, 3), -MatrixXd::Identity(4, 4), -MatrixXd::Identity(3, 3)};
    F0[2](0, 0) += x0[0] * -8.0;
    F0[2](1, 1) += x0[0] * -5.0;
    p.c = VectorXd::Zero(m);
    for (int j = 2; j <= m; ++j) {
      const MatrixXd A = random_symmetric(rng, 3), B = random_symmetric(rng, 4);
      const MatrixXd D = random_symmetric(rng, 3).diagonal().asDiagonal();
      add_dense(p, j, 0, A);
      add_dense(p, j, 1, B);
      add_dense(p, j, 2, D);
      F0[0] += x0[j - 1] * A;
      F0[1] += x0[j - 1] * B;
      F0[2] += x0[j - 1] * D;
      p.c[j - 1] = (A.array() * Y0_first.array()).sum() + (B.array() * Y0.array()).sum() + D.diagonal().dot(y0_lp);
    }
    for (int k = 0; k < 3; ++k) add_dense(p, 0, k, F0[static_cast<std::size_t>(k)]);
    const auto face = detail::find_face_reduction(p);
    ASSERT_TRUE(face.has_value());
    EXPECT_EQ(face->sign, -1.0);
    EXPECT_EQ(face->rank, on_psd_block ? 5 : 2);
    ASSERT_EQ(face->reduced.blocks.size(), on_psd_block ? 2u : 3u);
    EXPECT_EQ(face->reduced.blocks.back().kind, BlockKind::lp);
    EXPECT_EQ(face->reduced.blocks.back().dim, 1);
    const Result r = solve(p);
    Settings s;
    s.facial_reduction = false;
    const Result plain = solve(p, s);
    ASSERT_EQ(r.info.status, Status::solved) << r.info.FullReport();
    ASSERT_EQ(plain.info.status, Status::solved) << plain.info.FullReport();
    EXPECT_EQ(r.info.facial_reductions, 1);
    EXPECT_EQ(r.info.message.find("facial reduction tried"), std::string::npos) << r.info.message;  // the face's result
    EXPECT_NEAR(r.info.primal_objective, plain.info.primal_objective, 1e-7 * (1 + std::fabs(plain.info.primal_objective)));
    if (on_psd_block) {
      EXPECT_EQ(r.solution.Y[0], MatrixXd::Zero(3, 3));
    }
    EXPECT_EQ(r.solution.Y[2](0, 0), 0.0);
    EXPECT_EQ(r.solution.Y[2](1, 1), 0.0);
    EXPECT_NEAR(r.solution.Y[2](2, 2), plain.solution.Y[2](2, 2), 1e-6 * (1 + plain.solution.Y[2](2, 2)));
    EXPECT_LT(r.solution.x[0], 0.0);
    EXPECT_LE(worst_of(dimacs_errors(p, r.solution.x, r.solution.Z, r.solution.Y)), 1e-8);
    const auto Z = combine(p, [&](int i) { return i == 0 ? -1.0 : r.solution.x[i - 1]; });
    EXPECT_GE(min_eigenvalue(Z), -1e-9);
    // Z's kept LP coordinate is the face's (Vᵀ Z V = Ẑ).
    EXPECT_NEAR(r.solution.Z[2](2, 2), Z[2](2, 2), 1e-8 * (1 + std::fabs(Z[2](2, 2))));
    if (!on_psd_block) {  // the LP bound binds: Z is 0 on one of the two coordinates (to rounding), ≥ 0 on both
      const double binding = std::min(Z[2](0, 0), Z[2](1, 1));
      EXPECT_GE(binding, -1e-12 * (1 + std::fabs(r.solution.x[0])));
      EXPECT_LE(binding, 1e-12 * (1 + std::fabs(r.solution.x[0])) * 10);
    }
  }
}

// A time limit that the solve on the face reaches: its status, lifted, with the face counted;
// the limit is not handed out again to a solve of the problem as given.
TEST(FacialReduction, ATimeLimitOnTheFaceEndsTheSolve) {
  const Problem p = graph_partition(50, 5u);
  Settings s;
  s.time_limit_seconds = 1e-6;
  const Result r = solve(p, s);
  EXPECT_EQ(r.info.status, Status::time_limit) << r.info.FullReport();
  EXPECT_EQ(r.info.facial_reductions, 1);
  EXPECT_EQ(r.solution.x.size(), p.num_variables);
  ASSERT_EQ(r.solution.Y.size(), 1u);
  EXPECT_EQ(r.solution.Y[0].rows(), 50);
}

// A second face inside the first: ⟨J, Y⟩ = 0 and ⟨uuᵀ, Y⟩ = 0 with u = e₁ − e₂ (vertices 1 and 2
// on one side).  Only the first is reduced (one face per solve: each lift rounds the errors
// again, and the x it sets grows like 1/δ where the optimum is not attained); on the face, whose
// Y still has no interior, the solve goes on as for a problem given so.
TEST(FacialReduction, AFaceInsideTheFaceIsSolvedAsItIs) {
  const int n = 30;
  Problem p = graph_partition(n, 9u);
  p.num_variables += 1;
  p.c.conservativeResize(p.num_variables);
  p.c[p.num_variables - 1] = 0.0;
  p.add(p.num_variables, 0, 0, 0, 1.0);
  p.add(p.num_variables, 0, 1, 1, 1.0);
  p.add(p.num_variables, 0, 0, 1, -1.0);
  std::ostringstream log;
  Settings s;
  s.verbosity = 1;
  const Result r = solve(p, s, &log);
  s.verbosity = 0;
  s.facial_reduction = false;
  const Result plain = solve(p, s);
  EXPECT_EQ(r.info.facial_reductions, 1);
  const std::string text = log.str(), reduced = "facial reduction: ";
  EXPECT_EQ(text.find(reduced), text.rfind(reduced)) << text;  // once
  ASSERT_TRUE(r.info.status == Status::solved || r.info.status == Status::solved_inaccurate) << r.info.FullReport();
  EXPECT_LE(worst_of(r.info.dimacs), 1e-7) << r.info.FullReport();
  EXPECT_LE(worst_of(plain.info.dimacs), 1e-6) << plain.info.FullReport();
  EXPECT_NEAR(r.info.primal_objective, plain.info.primal_objective, 1e-6 * (1 + std::fabs(plain.info.primal_objective)));
  const VectorXd products = inner_products(p, r.solution.Y);
  EXPECT_LE(std::fabs(products[1]), 1e-9 * n);
  EXPECT_LE(std::fabs(products[p.num_variables]), 1e-7);
  EXPECT_LE(worst_of(dimacs_errors(p, r.solution.x, r.solution.Z, r.solution.Y)), 1e-7);
  std::printf("a face inside the face: %s, largest error %.2e in %d iterations (as given: %s, %.2e in %d)\n",
              to_string(r.info.status).c_str(), worst_of(r.info.dimacs), r.info.iterations,
              to_string(plain.info.status).c_str(), worst_of(plain.info.dimacs), plain.info.iterations);
}

// Random problems with a face: blocks of order 1–6 (a quarter of them LP), 2–7 constraints; F₁
// (c₁ = 0) is ±L Lᵀ of random rank and sparsity on each block it touches; the others random;
// x₀ strictly feasible (Z(x₀) = I) and a dual point Y₀ ≻ 0 on null(F₁).  On the face the status
// is never worse than as given (solved < solved-inaccurate < the rest), the objectives agree
// where both are solved, and the lifted Y is PSD with ⟨F₁, Y⟩ = 0.  (300 seeds, by hand: on the
// face 157 of 172 reduced ones `solved`, as given 118.)
TEST(FacialReduction, RandomFacesAreNeverWorseThanTheProblemAsGiven) {
  auto rank_of = [](Status s) { return s == Status::solved ? 0 : s == Status::solved_inaccurate ? 1 : 2; };
  int reduced = 0, solved_on_face = 0, solved_as_given = 0;
  const int seeds = 100;
  for (int seed = 0; seed < seeds; ++seed) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::normal_distribution<double> normal;
    std::uniform_int_distribution<int> pick(0, 1 << 20);
    Problem p;
    const int nb = 1 + pick(rng) % 3, m = 2 + pick(rng) % 6;
    for (int k = 0; k < nb; ++k)
      p.blocks.push_back({pick(rng) % 4 == 0 ? BlockKind::lp : BlockKind::psd, 1 + pick(rng) % 6});
    p.num_variables = m;
    p.c = VectorXd::Zero(m);
    const double sign = pick(rng) % 2 ? 1.0 : -1.0;
    VectorXd x0(m);
    for (int i = 0; i < m; ++i) x0[i] = normal(rng);
    std::vector<MatrixXd> F1, Y0, F0;
    for (int k = 0; k < nb; ++k) {
      const int n = p.blocks[static_cast<std::size_t>(k)].dim;
      const bool lp = p.blocks[static_cast<std::size_t>(k)].kind == BlockKind::lp;
      MatrixXd F = MatrixXd::Zero(n, n);
      if (pick(rng) % 3 != 0) {
        const int r = 1 + pick(rng) % n;
        MatrixXd L = MatrixXd::Zero(n, r);
        for (int a = 0; a < n; ++a)
          if (pick(rng) % 3 != 0)
            for (int b = 0; b < r; ++b) L(a, b) = normal(rng);
        F = L * L.transpose();
        if (lp) F = F.diagonal().asDiagonal();
      }
      // Y₀: a positive definite matrix on null(F) (an LP block: the coordinates F misses).
      const Eigen::SelfAdjointEigenSolver<MatrixXd> es(F);
      MatrixXd Q(n, 0);
      for (int a = 0; a < n; ++a)
        if (std::fabs(es.eigenvalues()[a]) <= 1e-9 * (1 + es.eigenvalues().cwiseAbs().maxCoeff())) {
          Q.conservativeResize(n, Q.cols() + 1);
          Q.col(Q.cols() - 1) = es.eigenvectors().col(a);
        }
      const MatrixXd H = random_symmetric(rng, static_cast<int>(Q.cols()));
      MatrixXd Y = Q * (H * H + MatrixXd::Identity(Q.cols(), Q.cols())) * Q.transpose();
      if (lp) {
        Y = Y.diagonal().asDiagonal();
        for (int a = 0; a < n; ++a)
          if (F(a, a) > 0) Y(a, a) = 0.0;
      }
      add_dense(p, 1, k, sign * F);
      F1.push_back(sign * F);
      Y0.push_back(Y);
      F0.push_back(x0[0] * sign * F - MatrixXd::Identity(n, n));
    }
    for (int j = 2; j <= m; ++j)
      for (int k = 0; k < nb; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        MatrixXd A = random_symmetric(rng, p.blocks[kk].dim);
        if (p.blocks[kk].kind == BlockKind::lp) A = A.diagonal().asDiagonal();
        add_dense(p, j, k, A);
        F0[kk] += x0[j - 1] * A;
        p.c[j - 1] += (A.array() * Y0[kk].array()).sum();
      }
    for (int k = 0; k < nb; ++k) add_dense(p, 0, k, F0[static_cast<std::size_t>(k)]);
    const Result r = solve(p);
    if (r.info.facial_reductions == 0) continue;
    ++reduced;
    Settings s;
    s.facial_reduction = false;
    const Result plain = solve(p, s);
    solved_on_face += r.info.status == Status::solved;
    solved_as_given += plain.info.status == Status::solved;
    EXPECT_LE(rank_of(r.info.status), rank_of(plain.info.status)) << r.info.FullReport() << plain.info.FullReport();
    if (r.info.status == Status::solved && plain.info.status == Status::solved) {
      EXPECT_NEAR(r.info.primal_objective, plain.info.primal_objective, 1e-6 * (1 + std::fabs(plain.info.primal_objective)));
    }
    EXPECT_GE(min_eigenvalue(r.solution.Y), -1e-12);
    EXPECT_LE(std::fabs(inner_products(p, r.solution.Y)[1]), 1e-9 * (1 + testing::max_abs(r.solution.Y)));
  }
  EXPECT_GE(reduced, 45);  // 53: a lift that goes wrong falls back, and the seed is not counted
  EXPECT_GE(solved_on_face, solved_as_given);
  std::printf("random faces: %d of %d seeds reduced; solved on the face %d, as given %d\n", reduced, seeds,
              solved_on_face, solved_as_given);
}

// Z = x₁e₂e₂ᵀ − e₁e₁ᵀ = diag(−1, x₁): no x makes it PSD.  The face (Y ⊥ e₂) keeps the
// certificate Y = e₁e₁ᵀ, lifted with ⟨F₁, Y⟩ = 0.
TEST(FacialReduction, APrimalInfeasibilityCertificateIsLiftedFromTheFace) {
  Problem p;
  p.num_variables = 1;
  p.blocks = {{BlockKind::psd, 2}};
  p.c = VectorXd::Zero(1);
  p.add(1, 0, 1, 1, 1.0);
  p.add(0, 0, 0, 0, 1.0);
  const Result r = solve(p);
  ASSERT_EQ(r.info.status, Status::primal_infeasible) << r.info.FullReport();
  EXPECT_EQ(r.info.facial_reductions, 1);
  const auto& Y = r.solution.primal_infeasibility_certificate;
  ASSERT_EQ(Y.size(), 1u);
  EXPECT_GE(min_eigenvalue(Y), -1e-12);
  const VectorXd products = inner_products(p, Y);
  EXPECT_NEAR(products[0], 1.0, 1e-9);
  EXPECT_LE(std::fabs(products[1]), 1e-12);
  EXPECT_LE(r.solution.certificate_residual, 1e-8);
}

// min −x₂ over Z = diag(x₁, x₂) ⪰ 0 is unbounded.  On the face (Y ⊥ e₁) too; its certificate is
// not lifted: the problem as given is solved instead, to its own certificate.
TEST(FacialReduction, ADualInfeasibleFaceFallsBackToTheProblemAsGiven) {
  Problem p;
  p.num_variables = 2;
  p.blocks = {{BlockKind::psd, 2}};
  p.c = VectorXd::Zero(2);
  p.c[1] = -1.0;
  p.add(1, 0, 0, 0, 1.0);
  p.add(2, 0, 1, 1, 1.0);
  ASSERT_TRUE(detail::find_face_reduction(p).has_value());
  std::ostringstream log;
  Settings s;
  s.verbosity = 1;
  const Result r = solve(p, s, &log);
  ASSERT_EQ(r.info.status, Status::dual_infeasible) << r.info.FullReport();
  EXPECT_EQ(r.info.facial_reductions, 0);
  EXPECT_NE(r.info.message.find("facial reduction tried"), std::string::npos) << r.info.message;
  EXPECT_NE(log.str().find("facial reduction given up"), std::string::npos) << log.str();
  const VectorXd& x = r.solution.dual_infeasibility_certificate;
  EXPECT_NEAR(p.c.dot(x), -1.0, 1e-9);
  EXPECT_GE(min_eigenvalue(combine(p, [&](int i) { return i == 0 ? 0.0 : x[i - 1]; })), -1e-8);
}

}  // namespace
}  // namespace trailercert::sdp
