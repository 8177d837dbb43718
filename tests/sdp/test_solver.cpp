// The interior-point solver on problems written here: planted optima, degenerate cases, free
// variables, infeasibility certificates, the dense and sparse Schur paths, settings, statuses.
#include <gtest/gtest.h>

#include <sstream>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <tuple>

#include "iterate.hpp"  // the two precisions' entry points (src/)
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

double worst(const Info& info) { return worst_of(info.dimacs); }

// A random problem with a known optimal pair: Z* and Y* complementary (Z*Y* = 0) in every
// block, F₀ = Σ x*ᵢ Fᵢ − Z*, cᵢ = ⟨Fᵢ, Y*⟩, so the optimum is cᵀx* = ⟨F₀, Y*⟩.
struct Planted {
  Problem problem;
  VectorXd x;
  double optimum = 0;
};

Planted planted(unsigned seed, const std::vector<int>& psd_sizes, int lp_size, int m) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.5, 2.0);
  Planted out;
  Problem& p = out.problem;
  p.num_variables = m;
  for (int n : psd_sizes) p.blocks.push_back({BlockKind::psd, n});
  if (lp_size > 0) p.blocks.push_back({BlockKind::lp, lp_size});
  out.x = VectorXd(m);
  for (int i = 0; i < m; ++i) out.x[i] = normal(rng);
  std::vector<MatrixXd> zstar, ystar;
  for (const Block& b : p.blocks) {
    const int n = b.dim;
    const int rank_z = n / 2;  // Z* has rank n/2, Y* the complementary rank
    MatrixXd Q = MatrixXd::Identity(n, n);
    if (b.kind == BlockKind::psd) {
      MatrixXd G(n, n);
      for (int i = 0; i < n * n; ++i) G.data()[i] = normal(rng);
      Q = Eigen::HouseholderQR<MatrixXd>(G).householderQ();
    }
    VectorXd dz = VectorXd::Zero(n), dy = VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) (i < rank_z ? dz[i] : dy[i]) = uniform(rng);
    zstar.push_back(Q * dz.asDiagonal() * Q.transpose());
    ystar.push_back(Q * dy.asDiagonal() * Q.transpose());
  }
  std::vector<MatrixXd> f0 = zstar;
  for (auto& M : f0) M = -M;
  p.c = VectorXd::Zero(m);
  for (int i = 1; i <= m; ++i)
    for (std::size_t k = 0; k < p.blocks.size(); ++k) {
      const int n = p.blocks[k].dim;
      MatrixXd F(n, n);
      for (int a = 0; a < n * n; ++a) F.data()[a] = normal(rng);
      F = 0.5 * (F + F.transpose()).eval();
      if (p.blocks[k].kind == BlockKind::lp) F = F.diagonal().asDiagonal();
      add_dense(p, i, static_cast<int>(k), F);
      f0[k] += out.x[i - 1] * F;
      p.c[i - 1] += (F.array() * ystar[k].array()).sum();
    }
  for (std::size_t k = 0; k < p.blocks.size(); ++k) add_dense(p, 0, static_cast<int>(k), f0[k]);
  out.optimum = p.c.dot(out.x);
  return out;
}

// Default settings but for the order from which blocks take the HKM direction.
Settings with_hkm_order(int order) {
  Settings s;
  s.hkm_order = order;
  return s;
}

// The planted optimum met: solved, the objective and the errors to 1e-7, the unique x (strict
// complementarity), Y and Z in their cones.
void expect_planted_optimum(const Planted& t, const Result& r) {
  ASSERT_EQ(r.info.status, Status::solved) << r.info.FullReport();
  EXPECT_NEAR(r.info.primal_objective, t.optimum, 1e-7 * (1 + std::fabs(t.optimum)));
  EXPECT_LE(worst(r.info), 1e-7);
  EXPECT_LE((r.solution.x - t.x).lpNorm<Eigen::Infinity>(), 1e-5 * (1 + t.x.lpNorm<Eigen::Infinity>()));
  EXPECT_GE(min_eigenvalue(r.solution.Y), -1e-12);
  EXPECT_GE(min_eigenvalue(r.solution.Z), -1e-12);
}

Settings with_precision(Precision precision) {
  Settings s;
  s.precision = precision;
  return s;
}

// The extended-precision build (src/real.hpp) on its own: the planted optimum on every kind of
// block (a fixed size, svec, Eigen's dynamic kernels, the LP block), to the same bounds as the
// double build; the result says which build produced it.  (Its blocks of order 64 and above
// run the same Eigen kernels as these, with the HKM direction as from order 48, forced here from order 12; a
// 70×70 block took 36 s in the sanitizer build.)
TEST(SdpSolver, ExtendedPrecisionReachesThePlantedOptimum) {
  Planted t = planted(31, {20, 12, 5, 1}, 3, 10);
  const Result r = solve(t.problem, with_precision(Precision::extended));
  expect_planted_optimum(t, r);
  EXPECT_TRUE(r.info.extended_precision);
  const Result d = solve(t.problem, with_precision(Precision::standard));
  expect_planted_optimum(t, d);
  EXPECT_FALSE(d.info.extended_precision);
  // Asked for CHOLMOD, the extended build (which has none) factors the Schur complement densely;
  // and the HKM direction on the two dynamic blocks.
  Settings sparse = with_precision(Precision::extended);
  sparse.linear_solver = LinearSolver::sparse;
  sparse.hkm_order = 12;
  const Result s = solve(t.problem, sparse);
  expect_planted_optimum(t, s);
  EXPECT_FALSE(s.info.sparse_schur);
}

// Precision::automatic with a tolerance that neither precision can meet (1e-17: the returned
// solution is double): the double solve ends short of it, the problem is small, so it is solved
// again in extended precision from the double run's checkpoint, and whichever result has the
// smaller errors is returned — never a worse one than double alone.  With no work allowed for
// the retry (extended_max_work = 0) the result is the double one, as with precision standard.
TEST(SdpSolver, ExtendedPrecisionTakesOverWhereDoubleFallsShort) {
  Planted t = planted(5, {4, 3, 6}, 5, 12);
  Settings s;
  s.tolerance = 1e-17;
  s.precision = Precision::standard;
  const Result d = solve(t.problem, s);
  ASSERT_EQ(d.info.status, Status::solved_inaccurate) << d.info.FullReport();
  EXPECT_FALSE(d.info.extended_precision);
  s.precision = Precision::extended;
  const Result e = solve(t.problem, s);
  EXPECT_TRUE(e.info.extended_precision);
  // On this problem extended precision ends closer to the optimum.
  EXPECT_LE(worst(e.info), worst(d.info));
  s.precision = Precision::automatic;
  s.verbosity = 1;
  std::ostringstream log;
  const Result r = solve(t.problem, s, &log);
  EXPECT_NE(log.str().find("solving again in extended precision, from iteration "), std::string::npos) << log.str();
  EXPECT_LE(worst(r.info), worst(d.info));
  // The choice, as solve() makes it: the retry from the double run's checkpoint, both results
  // scored by the extended evaluator.
  detail::Iterate checkpoint;
  s.verbosity = 0;
  const Result again = detail::standard::solve_in_precision(t.problem, s, nullptr, nullptr, &checkpoint);
  ASSERT_EQ(again.info.dimacs, d.info.dimacs);
  ASSERT_GE(checkpoint.iteration, 0);
  const Result warm = detail::extended::solve_in_precision(t.problem, s, nullptr, &checkpoint, nullptr);
  auto scored = [&](const Result& x) { return worst_of(detail::extended::dimacs_in_precision(t.problem, x.solution)); };
  EXPECT_EQ(r.info.extended_precision, scored(warm) < scored(d));
  EXPECT_EQ(r.info.dimacs, r.info.extended_precision ? warm.info.dimacs : d.info.dimacs);
  if (r.info.extended_precision) {
    EXPECT_NE(r.info.message.find("in extended precision; in double: "), std::string::npos) << r.info.message;
  } else {
    EXPECT_EQ(r.info.dimacs, d.info.dimacs);
    EXPECT_NE(r.info.message.find("extended precision tried: "), std::string::npos) << r.info.message;
  }
  EXPECT_NE(r.info.FullReport().find(r.info.extended_precision ? "extended (long double)" : "double"), std::string::npos);
  s.extended_max_work = 0;
  const Result none = solve(t.problem, s);
  EXPECT_FALSE(none.info.extended_precision);
  EXPECT_EQ(none.info.dimacs, d.info.dimacs);
}

// The retry's warm start (src/iterate.hpp), through the two builds' entry points: the double
// solve records its first iterate with errors ≤ 1e-5; the extended solve started there reaches
// the planted optimum in fewer iterations of its own than from scratch, its count going on from
// the checkpoint's.  A start that does not fit (a block not positive definite, a wrong size) is
// not used: the solve is then the one from scratch, iteration for iteration.
TEST(SdpSolver, TheExtendedRetryStartsFromTheDoubleCheckpoint) {
  Planted t = planted(31, {20, 12, 5, 1}, 3, 10);
  const Settings s;
  detail::Iterate checkpoint;
  const Result d = detail::standard::solve_in_precision(t.problem, s, nullptr, nullptr, &checkpoint);
  expect_planted_optimum(t, d);
  ASSERT_GT(checkpoint.iteration, 0);
  EXPECT_LT(checkpoint.iteration, d.info.iterations);
  EXPECT_LE(checkpoint.err, 1e-5);
  EXPECT_EQ(checkpoint.Y.size(), 4u);
  EXPECT_EQ(checkpoint.lp_y.size(), 3);

  const Result scratch = detail::extended::solve_in_precision(t.problem, s, nullptr, nullptr, nullptr);
  expect_planted_optimum(t, scratch);
  const Result warm = detail::extended::solve_in_precision(t.problem, s, nullptr, &checkpoint, nullptr);
  expect_planted_optimum(t, warm);
  EXPECT_GT(warm.info.iterations, checkpoint.iteration);
  EXPECT_LT(warm.info.iterations - checkpoint.iteration, scratch.info.iterations);

  auto expect_from_scratch = [&](const detail::Iterate& bad) {
    const Result r = detail::extended::solve_in_precision(t.problem, s, nullptr, &bad, nullptr);
    EXPECT_EQ(r.info.iterations, scratch.info.iterations);
    EXPECT_EQ(r.info.dimacs, scratch.info.dimacs);
  };
  detail::Iterate indefinite = checkpoint;
  indefinite.Z[1](3, 3) = -1;
  expect_from_scratch(indefinite);
  detail::Iterate short_x = checkpoint;
  short_x.x.conservativeResize(9);
  expect_from_scratch(short_x);
  detail::Iterate no_lp = checkpoint;
  no_lp.lp_z.resize(0);
  expect_from_scratch(no_lp);
}

// Blocks of order 64 and above take the BLAS/LAPACK route (src/dense_lapack.hpp), 63 Eigen's
// dynamic one: both in one problem, with the planted optimum to meet (both with the HKM direction
// by default, and NT in the end game).
TEST(SdpSolver, LargeBlocksOnBothRoutesReachThePlantedOptimum) {
  Planted t = planted(13, {70, 63}, 3, 8);
  expect_planted_optimum(t, solve(t.problem));
}

// The HKM direction (Settings::hkm_order; by default for blocks of order 48 and above, as in the
// test above) on every kind of block: forced down to order 1, where it also meets the svec blocks
// and the fixed-size kernels of the NT end game it hands over to; the planted optimum either way.
TEST(SdpSolver, TheHkmDirectionReachesThePlantedOptimum) {
  Planted t = planted(31, {70, 12, 5, 1}, 3, 10);
  for (int order : {1, 9, 64, 0}) {
    SCOPED_TRACE(::testing::Message() << "hkm_order = " << order);
    const Result r = solve(t.problem, with_hkm_order(order));
    expect_planted_optimum(t, r);
    EXPECT_LE(r.info.iterations, 30);
  }
}

// Blocks of order 4–8 with dense Fᵢ take the svec form (F̃ᵀ(W ⊛ W)F̃ for their Schur entries,
// F̃ products for A and A*, with the svec length fixed in Release builds); 3 stays on the sparse
// routes, in the same problem.
TEST(SdpSolver, SvecBlocksReachThePlantedOptimum) {
  for (unsigned seed = 21; seed <= 23; ++seed) {
    Planted t = planted(seed, {5, 7, 8, 3, 4}, 2, 15);
    Result r = solve(t.problem);
    ASSERT_EQ(r.info.status, Status::solved) << "seed " << seed << "\n" << r.info.FullReport();
    EXPECT_NEAR(r.info.primal_objective, t.optimum, 1e-7 * (1 + std::fabs(t.optimum))) << seed;
    EXPECT_LE(worst(r.info), 1e-7);
    EXPECT_LE((r.solution.x - t.x).lpNorm<Eigen::Infinity>(), 1e-5 * (1 + t.x.lpNorm<Eigen::Infinity>())) << seed;
    EXPECT_GE(min_eigenvalue(r.solution.Y), -1e-12);
    EXPECT_GE(min_eigenvalue(r.solution.Z), -1e-12);
    // A wrong Schur complement stalls (a mutated W ⊛ W ends in numerical-error) or takes many more steps.
    EXPECT_LE(r.info.iterations, 30) << seed;
  }
}

// The solver groups the entries by (block, variable) itself, and skips that sort when they come
// in order (as synthesis writes them): the same problem with its entries shuffled or sorted must
// give the same iterates, bit for bit, on every kind of block.
TEST(SdpSolver, TheOrderOfTheEntriesDoesNotChangeTheResult) {
  Planted t = planted(31, {8, 5, 3, 1}, 3, 12);
  // The solver's order (as lmi::Program::compile writes): by block, matrix (F₀ first), col, row.
  auto key = [](const Entry& e) { return std::make_tuple(e.block, e.matrix, e.col, e.row); };
  Problem shuffled = t.problem, in_order = t.problem;
  std::mt19937 rng(5);
  std::shuffle(shuffled.entries.begin(), shuffled.entries.end(), rng);
  std::sort(in_order.entries.begin(), in_order.entries.end(),
            [&](const Entry& a, const Entry& b) { return key(a) < key(b); });
  auto same_order = [&](const Problem& p) {
    for (std::size_t i = 0; i < p.entries.size(); ++i)
      if (key(p.entries[i]) != key(t.problem.entries[i])) return false;
    return true;
  };
  ASSERT_FALSE(same_order(shuffled));
  ASSERT_FALSE(same_order(in_order));  // planted() writes variable by variable, not block by block
  const Result a = solve(t.problem);
  ASSERT_EQ(a.info.status, Status::solved) << a.info.FullReport();
  for (const Problem* p : {&shuffled, &in_order}) {
    const Result b = solve(*p);
    EXPECT_EQ(a.info.iterations, b.info.iterations);
    EXPECT_EQ(a.info.primal_objective, b.info.primal_objective);
    // ⟨F₀, Y⟩ is summed over the entries as given, so only its rounding may differ.
    EXPECT_NEAR(a.info.dual_objective, b.info.dual_objective, 1e-14 * (1 + std::fabs(a.info.dual_objective)));
    EXPECT_EQ(a.solution.x, b.solution.x);
    ASSERT_EQ(a.solution.Y.size(), b.solution.Y.size());
    for (std::size_t k = 0; k < a.solution.Y.size(); ++k) {
      EXPECT_EQ(a.solution.Y[k], b.solution.Y[k]) << "block " << k;
      EXPECT_EQ(a.solution.Z[k], b.solution.Z[k]) << "block " << k;
    }
  }
}

// A max-cut relaxation shaped like SDPLIB's mcp problems: maximize ⟨L/4, Y⟩ subject to
// diag(Y) = 1, L the Laplacian of a random graph; Fᵢ = eᵢeᵢᵀ, cᵢ = 1, F₀ = L/4.
Problem max_cut(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Problem p;
  p.num_variables = n;
  p.blocks.push_back({BlockKind::psd, n});
  p.c = VectorXd::Ones(n);
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (uniform(rng) < 0.1) {
        p.add(0, 0, i, j, -0.25);
        ++degree[static_cast<std::size_t>(i)], ++degree[static_cast<std::size_t>(j)];
      }
  for (int i = 0; i < n; ++i) {
    if (degree[static_cast<std::size_t>(i)] > 0) p.add(0, 0, i, i, 0.25 * degree[static_cast<std::size_t>(i)]);
    p.add(i + 1, 0, i, i, 1.0);
  }
  return p;
}

// HKM (the default for this 90×90 block) against NT on the same max-cut problem: the same
// optimum, in at most as many iterations as NT (these are what a broken HKM direction shows:
// without its Mehrotra term SDPLIB's mcp100 took 17 iterations instead of 12, with Lᵧ dropped
// from the τ pivot it ended in numerical-error), and the log says which direction ran and that
// NT took over in the end game.
TEST(SdpSolver, TheHkmDirectionMatchesNtOnMaxCut) {
  const Problem p = max_cut(90, 5u);
  Settings s;
  s.verbosity = 1;
  std::ostringstream hkm_log, nt_log;
  const Result hkm = solve(p, s, &hkm_log);
  s.hkm_order = 0;
  const Result nt = solve(p, s, &nt_log);
  ASSERT_EQ(hkm.info.status, Status::solved) << hkm.info.FullReport() << hkm_log.str();
  ASSERT_EQ(nt.info.status, Status::solved) << nt.info.FullReport();
  EXPECT_LE(worst(hkm.info), 1e-8);
  EXPECT_NEAR(hkm.info.primal_objective, nt.info.primal_objective, 1e-7 * (1 + std::fabs(nt.info.primal_objective)));
  EXPECT_LE(hkm.info.iterations, nt.info.iterations) << hkm_log.str() << nt_log.str();
  const std::string text = hkm_log.str();
  EXPECT_NE(text.find("HKM direction on 1 block(s) of order >= 48"), std::string::npos) << text;
  EXPECT_NE(text.find("end game: tau frozen"), std::string::npos) << text;
  EXPECT_NE(text.find("end game: NT direction on a block of order 90"), std::string::npos) << text;
  EXPECT_EQ(nt_log.str().find("HKM"), std::string::npos) << nt_log.str();
}

// With HKM (forced below its default order) as well: n = 30 with HKM ends at 1.1e-7, the kind of
// miss that made HKM hand over to NT in the end game and keeps it off small blocks by default.
TEST(SdpSolver, ProblemsWithoutInteriorReachFullAccuracy) {
  for (auto [n, seed, hkm] :
       {std::tuple{30, 2u, 0}, std::tuple{50, 4u, 0}, std::tuple{50, 4u, 1}, std::tuple{80, 6u, 64}}) {
    SCOPED_TRACE(::testing::Message() << "n = " << n << ", hkm_order = " << hkm);
    const Problem p = graph_partition(n, seed);
    // NT throughout, or HKM until the end game (64: the default, on n = 80).  As given: facial
    // reduction would take the face away (test_facial_reduction.cpp).
    Settings s = with_hkm_order(hkm);
    s.facial_reduction = false;
    Result r = solve(p, s);
    EXPECT_TRUE(r.info.status == Status::solved || r.info.status == Status::solved_inaccurate) << r.info.FullReport();
    EXPECT_LE(worst(r.info), 1e-7) << r.info.FullReport();
    EXPECT_NEAR(r.info.primal_objective, r.info.dual_objective, 1e-6 * (1 + std::fabs(r.info.primal_objective)));
  }
}

// Separate step lengths for Y and (x, Z) (Settings::separate_step_lengths) on problems whose Y
// has no interior: the same optimum as with one common step, in fewer iterations over the set
// (SDPLIB's gpp100: 45 → 38 single-threaded), each side's normalized residual brought down by
// its own step.
TEST(SdpSolver, SeparateStepLengthsSolveProblemsWithoutInteriorInFewerIterations) {
  int separate_total = 0, common_total = 0;
  for (auto [n, seed] : {std::pair{30, 2u}, std::pair{50, 4u}, std::pair{80, 6u}, std::pair{100, 8u}}) {
    SCOPED_TRACE(::testing::Message() << "n = " << n);
    const Problem p = graph_partition(n, seed);
    // The results, with the default precision (a double run short of 1e-8 is retried), of the
    // problem as given (facial reduction would take the face away).
    Settings s;
    s.facial_reduction = false;
    const Result separate = solve(p, s);
    s.separate_step_lengths = false;
    const Result common = solve(p, s);
    for (const Result* r : {&separate, &common}) {
      EXPECT_TRUE(r->info.status == Status::solved || r->info.status == Status::solved_inaccurate) << r->info.FullReport();
      EXPECT_LE(worst(r->info), 1e-7) << r->info.FullReport();
    }
    EXPECT_NEAR(separate.info.primal_objective, common.info.primal_objective,
                1e-6 * (1 + std::fabs(common.info.primal_objective)));
    // The iterations, of the double runs alone (a retry's count would mix in its own).
    s.precision = Precision::standard;
    common_total += solve(p, s).info.iterations;
    s.separate_step_lengths = true;
    separate_total += solve(p, s).info.iterations;
  }
  EXPECT_LT(separate_total, common_total);
  std::printf("graph partitions n = 30..100, double: %d iterations with separate steps, %d with common ones\n",
              separate_total, common_total);
}

// An end game that ends short of inaccurate_tolerance is abandoned: the solver goes back to
// the iterate where it froze τ and goes on with the embedding, the end game barred.  Here it is
// started far too early (end_game_tolerance 1e-2), and inaccurate_tolerance is set to the
// tolerance so that the 1.1e-7 it reaches counts as a failure.  Going back must cost nothing:
// the run goes on past the failed end game, and the best iterate of both parts is returned, so
// the result is no worse than without going back.
TEST(SdpSolver, AFailedEndGameIsAbandonedAndItsBestIterateKept) {
  const Problem p = graph_partition(30, 2u);
  Settings s;
  s.facial_reduction = false;  // the course below is the one of the problem as given
  s.end_game_tolerance = 1e-2;
  s.verbosity = 1;
  // The double solve's own course: the automatic retry in extended precision (which solves this
  // one, 5.9e-9 in 46 iterations) would add its own freeze to the log.
  s.precision = Precision::standard;
  // The common step's course, which the numbers above describe: with the end game this early,
  // separate steps (Settings::separate_step_lengths) are taken only in the first iterations,
  // and the run that goes back ends elsewhere (2.3e-7).
  s.separate_step_lengths = false;
  std::ostringstream kept_log;
  const Result kept = solve(p, s, &kept_log);
  EXPECT_EQ(kept_log.str().find("end game abandoned"), std::string::npos) << kept_log.str();
  s.inaccurate_tolerance = s.tolerance;
  std::ostringstream log;
  const Result r = solve(p, s, &log);
  EXPECT_NE(log.str().find("end game: tau frozen"), std::string::npos) << log.str();
  EXPECT_NE(log.str().find("end game abandoned"), std::string::npos) << log.str();
  // Barred after that: τ is frozen exactly once.
  const std::string text = log.str(), frozen = "end game: tau frozen";
  int freezes = 0;
  for (auto at = text.find(frozen); at != std::string::npos; at = text.find(frozen, at + frozen.size())) ++freezes;
  EXPECT_EQ(freezes, 1) << text;
  EXPECT_GT(r.info.iterations, kept.info.iterations);
  EXPECT_LE(worst(r.info), worst(kept.info)) << r.info.FullReport() << log.str();
  EXPECT_LE(worst(r.info), 2e-7) << r.info.FullReport();
  EXPECT_TRUE(r.solution.x.allFinite());
}

// A new last variable repeats variable 1 (same Fᵢ, same cost): the Schur complement is singular.
Problem with_duplicated_first_variable(const Problem& original) {
  Problem p = original;
  const int m = ++p.num_variables;
  p.c.conservativeResize(m);
  p.c[m - 1] = p.c[0];
  for (const Entry& e : original.entries)
    if (e.matrix == 1) p.entries.push_back({m, e.block, e.row, e.col, e.value});
  return p;
}

TEST(SdpSolver, PlantedOptimaAreFound) {
  for (unsigned seed = 1; seed <= 6; ++seed) {
    Planted t = planted(seed, {4, 3, 6}, 5, 12);
    Result r = solve(t.problem);
    ASSERT_EQ(r.info.status, Status::solved) << "seed " << seed << "\n" << r.info.FullReport();
    EXPECT_NEAR(r.info.primal_objective, t.optimum, 1e-7 * (1 + std::fabs(t.optimum))) << seed;
    EXPECT_NEAR(r.info.dual_objective, t.optimum, 1e-7 * (1 + std::fabs(t.optimum))) << seed;
    EXPECT_LE(worst(r.info), 1e-7);
    // With strict complementarity the planted x is the unique optimum.
    EXPECT_LE((r.solution.x - t.x).lpNorm<Eigen::Infinity>(), 1e-5 * (1 + t.x.lpNorm<Eigen::Infinity>())) << seed;
    // Independent check of the returned matrices.
    EXPECT_GE(min_eigenvalue(r.solution.Y), -1e-12);
    EXPECT_GE(min_eigenvalue(r.solution.Z), -1e-12);
    VectorXd ay = inner_products(t.problem, r.solution.Y);
    EXPECT_LE((ay.tail(12) - t.problem.c).norm(), 1e-7 * (1 + t.problem.c.lpNorm<Eigen::Infinity>()));
  }
}

TEST(SdpSolver, DenseAndSparseSchurComplementsAgree) {
  // Many small blocks, each coupling two of many variables: a sparse Schur complement.
  Problem p;
  const int nb = 400, m = 401;
  p.num_variables = m;
  p.c = VectorXd::Zero(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < nb; ++k) {
    p.blocks.push_back({BlockKind::psd, 2});
    // [[1 + x_k, x_{k+1}], [x_{k+1}, 1 − x_k]] ⪰ 0 …  i.e. x_k² + x_{k+1}² ≤ 1 (a disc)
    p.add(0, k, 0, 0, -1.0);
    p.add(0, k, 1, 1, -1.0);
    p.add(k + 1, k, 0, 0, 1.0);
    p.add(k + 1, k, 1, 1, -1.0);
    p.add(k + 2, k, 0, 1, 1.0);
  }
  for (int i = 0; i < m; ++i) p.c[i] = u(rng);
  Settings dense, sparse;
  dense.linear_solver = LinearSolver::dense;
  sparse.linear_solver = LinearSolver::sparse;
  Result a = solve(p, dense), b = solve(p, sparse);
  ASSERT_EQ(a.info.status, Status::solved) << a.info.FullReport();
  ASSERT_EQ(b.info.status, Status::solved) << b.info.FullReport();
  EXPECT_FALSE(a.info.sparse_schur);
  EXPECT_TRUE(b.info.sparse_schur);
  EXPECT_NEAR(a.info.primal_objective, b.info.primal_objective, 1e-7 * (1 + std::fabs(a.info.primal_objective)));
  Settings automatic;
  EXPECT_TRUE(solve(p, automatic).info.sparse_schur) << "a chain of 2x2 blocks should pick CHOLMOD";
}

TEST(SdpSolver, NoConstraintsFeasibleAndInfeasible) {
  Problem p;
  p.num_variables = 0;
  p.c = VectorXd(0);
  p.blocks = {{BlockKind::psd, 2}};
  p.add(0, 0, 0, 0, -1.0);  // Z = −F₀ = I ⪰ 0: feasible, objective 0
  p.add(0, 0, 1, 1, -2.0);
  Result r = solve(p);
  EXPECT_EQ(r.info.status, Status::solved) << r.info.FullReport();
  EXPECT_NEAR(r.info.primal_objective, 0.0, 1e-12);
  EXPECT_NEAR(r.info.dual_objective, 0.0, 1e-7);

  p.entries.clear();
  p.add(0, 0, 0, 0, 1.0);  // Z = −diag(1, −1): not PSD, no x to fix it
  p.add(0, 0, 1, 1, -1.0);
  for (int hkm : {0, 1}) {  // NT's direction and HKM's
    r = solve(p, with_hkm_order(hkm));
    ASSERT_EQ(r.info.status, Status::primal_infeasible) << hkm << "\n" << r.info.FullReport();
    const auto& Y = r.solution.primal_infeasibility_certificate;
    EXPECT_GE(min_eigenvalue(Y), -1e-12);
    EXPECT_NEAR(inner_products(p, Y)[0], 1.0, 1e-9);
  }
}

TEST(SdpSolver, ZeroObjectiveIsAFeasibilityProblem) {
  Planted t = planted(11, {3, 3}, 0, 4);
  t.problem.c.setZero();
  Result r = solve(t.problem);
  ASSERT_EQ(r.info.status, Status::solved) << r.info.FullReport();
  EXPECT_GE(min_eigenvalue(combine(t.problem, [&](int i) { return i == 0 ? -1.0 : r.solution.x[i - 1]; })), -1e-7);
  EXPECT_NEAR(r.info.primal_objective, 0.0, 1e-12);
}

TEST(SdpSolver, DuplicatedConstraintsNeedRegularization) {
  Planted t = planted(5, {4, 2}, 3, 6);
  Result r = solve(with_duplicated_first_variable(t.problem));
  ASSERT_EQ(r.info.status, Status::solved) << r.info.FullReport();
  EXPECT_NEAR(r.info.primal_objective, t.optimum, 1e-7 * (1 + std::fabs(t.optimum)));
  EXPECT_NEAR(r.solution.x[0] + r.solution.x[6], t.x[0], 1e-4);  // only the sum is determined
}

TEST(SdpSolver, SparseSchurComplementIsRegularizedToo) {
  // The duplicated variable makes M singular; CHOLMOD's simplicial LDLᵀ would accept the
  // resulting non-positive pivot, so the solver must notice and regularize.
  Planted t = planted(5, {4, 2}, 3, 6);
  Settings sparse;
  sparse.linear_solver = LinearSolver::sparse;
  Result r = solve(with_duplicated_first_variable(t.problem), sparse);
  ASSERT_EQ(r.info.status, Status::solved) << r.info.FullReport();
  EXPECT_TRUE(r.info.sparse_schur);
  EXPECT_NEAR(r.info.primal_objective, t.optimum, 1e-7 * (1 + std::fabs(t.optimum)));
}

TEST(SdpSolver, OneByOneBlocksMatchTheLpBlock) {
  // min x1 + 2 x2  s.t.  x1 ≥ 1, x2 ≥ −1, x1 + x2 ≥ 2   (optimum 1 at x = (3, −1))
  auto build = [](bool as_lp) {
    Problem p;
    p.num_variables = 2;
    p.c = Eigen::Vector2d(1.0, 2.0);
    if (as_lp) p.blocks = {{BlockKind::lp, 3}};
    else p.blocks = {{BlockKind::psd, 1}, {BlockKind::psd, 1}, {BlockKind::psd, 1}};
    auto at = [&](int i) { return as_lp ? std::make_pair(0, i) : std::make_pair(i, 0); };
    auto [b0, r0] = at(0);
    auto [b1, r1] = at(1);
    auto [b2, r2] = at(2);
    p.add(1, b0, r0, r0, 1.0), p.add(0, b0, r0, r0, 1.0);
    p.add(2, b1, r1, r1, 1.0), p.add(0, b1, r1, r1, -1.0);
    p.add(1, b2, r2, r2, 1.0), p.add(2, b2, r2, r2, 1.0), p.add(0, b2, r2, r2, 2.0);
    return p;
  };
  Result lp = solve(build(true)), psd = solve(build(false));
  ASSERT_EQ(lp.info.status, Status::solved) << lp.info.FullReport();
  ASSERT_EQ(psd.info.status, Status::solved) << psd.info.FullReport();
  EXPECT_NEAR(lp.info.primal_objective, 1.0, 1e-7);
  EXPECT_NEAR(psd.info.primal_objective, 1.0, 1e-7);
  EXPECT_NEAR(lp.solution.x[0], 3.0, 1e-6);
  EXPECT_NEAR(lp.solution.x[1], -1.0, 1e-6);  // a free variable with a negative optimum
  EXPECT_EQ(lp.solution.Y[0].rows(), 3);    // LP blocks are returned as diagonal matrices
}

TEST(SdpSolver, FreeVariablesTakeEitherSign) {
  // min x1 − x2 + 0·x3 s.t. [[1, x1, x2], [x1, 1, 0], [x2, 0, 1]] ⪰ 0: x1² + x2² ≤ 1.
  // x3 appears nowhere: a free variable with no constraint at all.
  Problem p;
  p.num_variables = 3;
  p.c = Eigen::Vector3d(1.0, -1.0, 0.0);
  p.blocks = {{BlockKind::psd, 3}};
  for (int i = 0; i < 3; ++i) p.add(0, 0, i, i, -1.0);
  p.add(1, 0, 0, 1, 1.0);
  p.add(2, 0, 0, 2, 1.0);
  Result r = solve(p);
  ASSERT_EQ(r.info.status, Status::solved) << r.info.FullReport();
  EXPECT_NEAR(r.info.primal_objective, -std::sqrt(2.0), 1e-7);
  EXPECT_NEAR(r.solution.x[0], -std::sqrt(0.5), 1e-6);
  EXPECT_NEAR(r.solution.x[1], std::sqrt(0.5), 1e-6);

  // Give x3 a cost: the primal is unbounded, with certificate x = (0, 0, −1/c3).
  p.c[2] = 2.0;
  for (int hkm : {0, 1}) {  // NT's direction and HKM's
    r = solve(p, with_hkm_order(hkm));
    ASSERT_EQ(r.info.status, Status::dual_infeasible) << hkm << "\n" << r.info.FullReport();
    const VectorXd& d = r.solution.dual_infeasibility_certificate;
    EXPECT_NEAR(p.c.dot(d), -1.0, 1e-9);
    EXPECT_GE(min_eigenvalue(combine(p, [&](int i) { return i == 0 ? 0.0 : d[i - 1]; })), -1e-7);
  }
}

TEST(SdpSolver, LimitsEndWithTheirStatus) {
  Planted t = planted(3, {5, 5}, 4, 10);
  Settings s;
  s.max_iterations = 2;
  EXPECT_EQ(solve(t.problem, s).info.status, Status::max_iterations);
  Result r = solve(t.problem);
  EXPECT_GT(r.info.iterations, 2);
  EXPECT_GE(r.info.seconds, r.info.schur_seconds);
  EXPECT_NE(r.info.FullReport().find("sdp: solved ("), std::string::npos) << r.info.FullReport();
  s = {};
  s.time_limit_seconds = 1e-9;
  EXPECT_EQ(solve(t.problem, s).info.status, Status::time_limit);
}

TEST(SdpSolver, SettingsAreValidated) {
  std::string why;
  EXPECT_TRUE(Settings{}.IsValid(&why)) << why;
  Settings s;
  s.tolerance = 0;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("tolerance = 0"), std::string::npos);
  s = {};
  s.max_iterations = 0;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("max_iterations"), std::string::npos);
  s = {};
  s.step_fraction = 1.0;
  EXPECT_FALSE(s.IsValid(&why));
  s = {};
  s.short_step_fraction = 0.5;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("short_step_fraction = 0.5"), std::string::npos);
  s.short_step_fraction = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(s.IsValid(&why));
  s = {};
  s.step_fraction = 0.8;  // below the default short_step_fraction, which is then capped at it
  EXPECT_TRUE(s.IsValid(&why)) << why;
  s.short_step_fraction = s.step_fraction;  // a constant fraction
  EXPECT_TRUE(s.IsValid(&why)) << why;
  s = {};
  s.hkm_order = -1;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("hkm_order = -1"), std::string::npos);
  s = {};
  s.extended_max_work = -1;
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("extended_max_work = -1"), std::string::npos);
  s.extended_max_work = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(s.IsValid(&why));
  s = {};
  s.precision = static_cast<Precision>(7);
  EXPECT_FALSE(s.IsValid(&why));
  EXPECT_NE(why.find("precision = 7"), std::string::npos);
  s = {};
  s.time_limit_seconds = -1;
  EXPECT_FALSE(s.IsValid(&why));
  Problem p;
  p.num_variables = 1;
  p.c = VectorXd::Ones(1);
  p.blocks = {{BlockKind::psd, 1}};
  EXPECT_THROW(solve(p, s), std::invalid_argument);
  p.blocks[0].dim = 0;
  EXPECT_THROW(solve(p), std::invalid_argument);
}

TEST(SdpSolver, StatusNames) {
  EXPECT_EQ(to_string(Status::solved), "solved");
  EXPECT_EQ(to_string(Status::solved_inaccurate), "solved-inaccurate");
  EXPECT_EQ(to_string(Status::primal_infeasible), "primal-infeasible");
  EXPECT_EQ(to_string(Status::dual_infeasible), "dual-infeasible");
  EXPECT_EQ(to_string(Status::max_iterations), "max-iterations");
  EXPECT_EQ(to_string(Status::time_limit), "time-limit");
  EXPECT_EQ(to_string(Status::numerical_error), "numerical-error");
}

TEST(SdpSolver, DimacsErrorsOfThePlantedPairVanish) {
  Planted t = planted(9, {3, 4}, 2, 5);
  Result r = solve(t.problem);
  ASSERT_EQ(r.info.status, Status::solved) << r.info.FullReport();
  auto e = dimacs_errors(t.problem, r.solution.x, r.solution.Z, r.solution.Y);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(e[i], r.info.dimacs[i]);  // Info reports exactly what the public function computes
    EXPECT_LE(std::fabs(e[i]), 1e-7) << "error " << i + 1;
  }
  // Independent of the solver: the objective gap from the data, and mismatched sizes rejected.
  const double f0y = inner_products(t.problem, r.solution.Y)[0];
  EXPECT_NEAR(e[4], (t.problem.c.dot(r.solution.x) - f0y) / (1 + std::fabs(t.problem.c.dot(r.solution.x)) + std::fabs(f0y)), 1e-15);
  EXPECT_THROW(dimacs_errors(t.problem, VectorXd::Zero(1), r.solution.Z, r.solution.Y), std::invalid_argument);
  // Perturbing x shows up in the LMI residual (error 3).
  VectorXd x = r.solution.x;
  x[0] += 1e-3;
  EXPECT_GT(dimacs_errors(t.problem, x, r.solution.Z, r.solution.Y)[2], 1e-5);
}

// The thresholds of may_use_system_libraries are those of the routes that call BLAS, LAPACK and
// CHOLMOD (dense_lapack.hpp, schur.hpp); tests/cli runs the solver on each side of them with the
// libraries unloadable.
TEST(SdpSolver, OnlyLargeShapesMayUseTheSystemLibraries) {
  const Settings automatic;
  EXPECT_FALSE(may_use_system_libraries({199, {{BlockKind::psd, 63}, {BlockKind::lp, 5000}}}, automatic));
  EXPECT_TRUE(may_use_system_libraries({200, {{BlockKind::psd, 4}}}, automatic));
  EXPECT_TRUE(may_use_system_libraries({1, {{BlockKind::psd, 4}, {BlockKind::psd, 64}}}, automatic));
  Settings sparse;
  sparse.linear_solver = LinearSolver::sparse;
  EXPECT_TRUE(may_use_system_libraries({1, {{BlockKind::psd, 2}}}, sparse));
  Settings extended;  // a dense Schur complement on Eigen, a large block's λmin still by LAPACK
  extended.precision = Precision::extended;
  extended.linear_solver = LinearSolver::sparse;
  EXPECT_FALSE(may_use_system_libraries({500, {{BlockKind::psd, 63}}}, extended));
  EXPECT_TRUE(may_use_system_libraries({500, {{BlockKind::psd, 64}}}, extended));
  Settings standard;
  standard.precision = Precision::standard;
  EXPECT_TRUE(may_use_system_libraries({500, {{BlockKind::psd, 100}}}, standard));
}

// may_choose_sparse_schur says before the solve what the solver's set-up chooses
// (Info::sparse_schur): CHOLMOD for many small blocks that couple few variables each, from 200
// variables on; dense for one block that couples them all or below 200.
TEST(SdpSolver, SparseSchurPredicateIsTheSolversChoice) {
  // min Σ xₖ s.t. xₖ I + x₍ₖ₊₁₎ E − I ⪰ 0 for k = 1..K, blocks of 3×3: M is tridiagonal.
  auto chain = [](int blocks) {
    Problem p;
    p.num_variables = blocks + 1;
    p.blocks.assign(static_cast<std::size_t>(blocks), {BlockKind::psd, 3});
    p.c = Eigen::VectorXd::Ones(blocks + 1);
    for (int k = 0; k < blocks; ++k) {  // block k (0-based) holds F₍ₖ₊₁₎ and F₍ₖ₊₂₎
      for (int i = 0; i < 3; ++i) p.add(0, k, i, i, 1.0), p.add(k + 1, k, i, i, 1.0);
      p.add(k + 2, k, 0, 1, 0.5), p.add(k + 2, k, 1, 2, 0.5), p.add(k + 2, k, 0, 0, 0.2);
    }
    return p;
  };
  // min Σ xᵢ s.t. Σ xᵢ Eᵢᵢ + (0.1 on the off-diagonal) ⪰ I, one block of order n that couples all n.
  auto coupled = [](int n) {
    Problem p;
    p.num_variables = n;
    p.blocks = {{BlockKind::psd, n}};
    p.c = Eigen::VectorXd::Ones(n);
    for (int i = 0; i < n; ++i) {
      p.add(0, 0, i, i, 1.0);
      p.add(i + 1, 0, i, i, 1.0);
      if (i + 1 < n) p.add(i + 1, 0, i, i + 1, 0.1);
    }
    return p;
  };
  // min Σ xᵢ s.t. xᵢ ≥ 1, the n entries split over two LP blocks (merged by the solver), with a
  // PSD block that couples the first `coupled_too` variables.
  auto lp = [](int n, int coupled_too) {
    Problem p;
    p.num_variables = n;
    p.blocks = {{BlockKind::lp, n / 2}, {BlockKind::lp, n - n / 2}, {BlockKind::psd, 1}};
    p.c = Eigen::VectorXd::Ones(n);
    for (int i = 0; i < n; ++i) {
      const int block = i < n / 2 ? 0 : 1, row = i < n / 2 ? i : i - n / 2;
      p.add(0, block, row, row, 1.0), p.add(i + 1, block, row, row, 1.0);
    }
    p.add(0, 2, 0, 0, -1.0);
    for (int i = 0; i < coupled_too; ++i) p.add(i + 1, 2, 0, 0, 1.0);
    return p;
  };
  // The chain with zero-valued entries of every variable in its first block: skipped, M stays
  // tridiagonal.
  Problem zeros = chain(300);
  for (int k = 3; k <= 301; ++k) zeros.add(k, 0, 2, 2, 0.0);
  // Many blocks, each coupling 40 of 210 variables (820 pairs, below the 4 431 of a dense M):
  // no single block decides, their union does.
  Problem overlapping;
  overlapping.num_variables = 210;
  overlapping.c = Eigen::VectorXd::Ones(210);
  for (int k = 0; k < 30; ++k) {
    overlapping.blocks.push_back({BlockKind::psd, 1});
    overlapping.add(0, k, 0, 0, -1.0);
    for (int j = 0; j < 40; ++j) overlapping.add((7 * k + 13 * j) % 210 + 1, k, 0, 0, 1.0);
  }
  Settings settings;
  settings.max_iterations = 2;  // the choice is made at the set-up
  for (const Problem& p : {chain(300), chain(198), coupled(210), lp(250, 0), lp(250, 250), zeros, overlapping}) {
    const bool predicted = may_choose_sparse_schur(p, settings);
    EXPECT_EQ(predicted, solve(p, settings).info.sparse_schur) << p.num_variables << " variables, " << p.blocks.size() << " blocks";
  }
  EXPECT_TRUE(may_choose_sparse_schur(lp(250, 0), settings));
  EXPECT_FALSE(may_choose_sparse_schur(lp(250, 250), settings));
  EXPECT_TRUE(may_choose_sparse_schur(zeros, settings));
  EXPECT_FALSE(may_choose_sparse_schur(overlapping, settings));
  EXPECT_TRUE(may_choose_sparse_schur(chain(300), settings));
  EXPECT_FALSE(may_choose_sparse_schur(chain(198), settings));  // 199 variables
  EXPECT_FALSE(may_choose_sparse_schur(coupled(210), settings));
  Settings sparse = settings;
  sparse.linear_solver = LinearSolver::sparse;
  EXPECT_TRUE(may_choose_sparse_schur(coupled(4), sparse));
  Settings dense = settings;
  dense.linear_solver = LinearSolver::dense;
  EXPECT_FALSE(may_choose_sparse_schur(chain(300), dense));
  sparse.precision = Precision::extended;  // the Schur complement is always dense there
  EXPECT_FALSE(may_choose_sparse_schur(chain(300), sparse));
}

}  // namespace
}  // namespace trailercert::sdp
