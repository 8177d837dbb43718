// One PSD block's terms and Schur entries (src/block_terms.hpp) against their definitions, formed
// densely: ⟨Fₐ, W F_c W⟩ = tr(Fₐ W F_c W) for every route and the svec form, ⟨F, M⟩ for a
// non-symmetric M, Σ cₜ Fₜ.  The solver's refinement of each direction against the equations
// makes up for a wrong Schur complement well enough that the small solver tests pass with one;
// these do not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "block_terms.hpp"

namespace trailercert::sdp::detail {
namespace {

// Random terms of one n×n block with every kind of pattern the routes meet: dense, a single
// diagonal or off-diagonal entry, a scattered few, a band, an empty upper triangle but for one
// corner; dense forms alongside.
struct RandomBlock {
  BlockTerms block;
  std::vector<Mat> dense;  // dense[t]: F of block.terms[t]
};

RandomBlock random_block(std::mt19937& rng, int n, int count, bool dense_only = false) {
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> index(0, n - 1);
  RandomBlock r;
  r.block.n = n;
  for (int t = 0; t < count; ++t) {
    Mat f = Mat::Zero(n, n);
    auto set = [&](int i, int j) { f(i, j) = f(j, i) = normal(rng); };
    switch (dense_only ? 0 : t % 6) {
      case 0:
        for (int j = 0; j < n; ++j)
          for (int i = 0; i <= j; ++i) set(i, j);
        break;
      case 1: {
        const int i = index(rng);
        set(i, i);
        break;
      }
      case 2: {
        const int i = index(rng), j = index(rng);
        set(std::min(i, j), std::max(i, j));
        if (n > 1) set(0, n - 1);  // off the diagonal at least once
        break;
      }
      case 3:
        for (int k = 0; k < std::max(2, n / 2); ++k) {
          const int i = index(rng), j = index(rng);
          set(std::min(i, j), std::max(i, j));
        }
        break;
      case 4:
        for (int i = 0; i < n; ++i) {
          set(i, i);
          if (i + 1 < n) set(i, i + 1);
        }
        break;
      default:
        set(n - 1, n - 1);
        break;
    }
    Term term;
    term.var = t;
    for (int j = 0; j < n; ++j)  // column by column, row ≤ col: the solver's order
      for (int i = 0; i <= j; ++i)
        if (f(i, j) != 0.0) term.add_entry(i, j, f(i, j));
    r.block.terms.push_back(std::move(term));
    r.dense.push_back(f);
  }
  return r;
}

// A symmetric positive definite W with condition number about 10^(2·spread), symmetric exactly.
Mat random_scaling(std::mt19937& rng, int n, double spread) {
  std::normal_distribution<double> normal;
  Mat q = Mat::NullaryExpr(n, n, [&] { return normal(rng); });
  q = Eigen::HouseholderQR<Mat>(q).householderQ();
  Vec d(n);
  for (int i = 0; i < n; ++i) d[i] = std::pow(10.0, n > 1 ? spread * (2.0 * i / (n - 1) - 1.0) : 0.0);
  Mat w = q * d.asDiagonal() * q.transpose();
  return 0.5 * (w + w.transpose());
}

// The block's entries against tr(Fₐ W F_c W), relative to ‖Fₐ‖‖F_c‖‖W‖² (the rounding of any
// order of summation), for every a ≤ c; and that the sink sees each pair exactly once.
// The solver's BlockSchur is reserved for its largest block and reused for every block: so is this
// one, first reserved for an 8×8 svec block of 40 terms, so that a leading dimension or offset
// taken from the scratch instead of the block would show.
BlockSchur& shared_schur() {
  static BlockSchur schur = [] {
    BlockSchur s;
    std::mt19937 rng(99);
    RandomBlock big = random_block(rng, 8, 40, true);
    big.block.use_svec();
    s.reserve(big.block);
    return s;
  }();
  return schur;
}

void expect_schur_entries(const RandomBlock& r, const Mat& w, const char* what) {
  SCOPED_TRACE(::testing::Message() << what << ", n = " << r.block.n << ", terms = " << r.block.terms.size());
  BlockSchur& schur = shared_schur();
  schur.reserve(r.block);
  const std::size_t nt = r.block.terms.size();
  std::vector<int> seen(nt * nt, 0);
  const double w2 = w.squaredNorm();
  std::vector<Mat> wfw;  // W F_c W
  for (const Mat& f : r.dense) wfw.push_back(w * f * w);
  Mat work, product;
  schur.assemble(r.block, w, work, product, [&](std::size_t a, std::size_t c, double v) {
    ASSERT_LE(a, c);
    ASSERT_LT(c, nt);
    ++seen[a * nt + c];
    const Mat& fa = r.dense[a];
    const Mat& fc = r.dense[c];
    const double expected = fa.cwiseProduct(wfw[c]).sum();  // tr(Fₐ W F_c W), F symmetric
    ASSERT_NEAR(v, expected, 1e-13 * fa.norm() * fc.norm() * w2) << "entry (" << a << ", " << c << ")";
  });
  for (std::size_t a = 0; a < nt; ++a)
    for (std::size_t c = 0; c < nt; ++c) ASSERT_EQ(seen[a * nt + c], a <= c ? 1 : 0);
}

void set_routes(BlockTerms& b, Term::Route route) {
  b.svec = false;
  for (Term& t : b.terms) t.route = route;
}

TEST(BlockTerms, EverySchurRouteAndTheSvecFormMatchTheDefinition) {
  std::mt19937 rng(20261218);
  // 1–8: the fixed sizes; 9, 13: dynamic; 65: the full route's product goes to BLAS (from 64).
  for (int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 13, 65}) {
    const int count = n >= 64 ? 5 : 13;
    for (double spread : {0.0, 3.0}) {
      RandomBlock r = random_block(rng, n, count);
      const Mat w = random_scaling(rng, n, spread);
      set_routes(r.block, Term::Route::pairs);
      expect_schur_entries(r, w, "pairs");
      set_routes(r.block, Term::Route::rows);
      expect_schur_entries(r, w, "rows");
      set_routes(r.block, Term::Route::full);
      expect_schur_entries(r, w, "full");
      // Mixed, as a block holds them: route by term index.
      for (std::size_t t = 0; t < r.block.terms.size(); ++t)
        r.block.terms[t].route = static_cast<Term::Route>(t % 3);
      expect_schur_entries(r, w, "mixed routes");
      if (n <= 13) {  // any order works; the solver picks it for 4–8 only
        r.block.use_svec();
        expect_schur_entries(r, w, "svec");
      }
      // plan() reorders the terms; the dense forms follow them by var.
      RandomBlock planned = r;
      planned.block.plan();
      for (std::size_t t = 0; t < planned.block.terms.size(); ++t)
        planned.dense[t] = r.dense[static_cast<std::size_t>(planned.block.terms[t].var)];
      expect_schur_entries(planned, w, "planned");
    }
  }
}

// The HKM direction's Schur entries ⟨Fₐ, Z⁻¹ F_c Y⟩ = tr(Fₐ Z⁻¹ F_c Y) by each route and by the
// automatic choice, against the dense definition, for Z⁻¹ and Y of unrelated eigenvectors (the
// NT routes' W appears twice; here the two sides differ, so a formula that mixes them up within
// one product shows; swapping the two throughout gives M_ca = M_ac and cannot).
TEST(BlockTerms, EveryHkmSchurRouteMatchesTheDefinition) {
  std::mt19937 rng(20261221);
  for (int n : {1, 2, 5, 9, 13, 65}) {  // 65: the full route's product by BLAS
    const int count = n >= 64 ? 5 : 13;
    for (double spread : {0.0, 3.0}) {
      RandomBlock r = random_block(rng, n, count);
      const Mat zinv = random_scaling(rng, n, spread), y = random_scaling(rng, n, spread);
      const std::size_t nt = r.block.terms.size();
      const double scale = zinv.norm() * y.norm();
      for (int route = -1; route < 3; ++route) {
        SCOPED_TRACE(::testing::Message() << "n = " << n << ", spread " << spread << ", route " << route);
        std::optional<Term::Route> forced;
        if (route >= 0) forced = static_cast<Term::Route>(route);
        std::vector<int> seen(nt * nt, 0);
        Mat work, product;
        Vec row;
        assemble_hkm(
            r.block, zinv, y, work, product, row,
            [&](std::size_t a, std::size_t c, double v) {
              ASSERT_LE(a, c);
              ASSERT_LT(c, nt);
              ++seen[a * nt + c];
              const Mat& fa = r.dense[a];
              const Mat& fc = r.dense[c];
              const double expected = (fa * zinv * fc * y).trace();
              ASSERT_NEAR(v, expected, 1e-13 * fa.norm() * fc.norm() * scale) << "entry (" << a << ", " << c << ")";
            },
            forced);
        for (std::size_t a = 0; a < nt; ++a)
          for (std::size_t c = 0; c < nt; ++c) ASSERT_EQ(seen[a * nt + c], a <= c ? 1 : 0);
      }
    }
  }
}

// The svec form sums its entries row by row when F̃ is sparse and has many terms (the Lyapunov
// LMIs' 8×8 blocks: 37 terms filling 42 % of F̃), column by column otherwise: both against the
// definition, also after plan() has ordered the terms densest first.
TEST(BlockTerms, TheSvecFormSumsManySparseTermsByRows) {
  std::mt19937 rng(20261219);
  for (int n : {4, 5, 6, 7, 8, 9}) {
    for (double spread : {0.0, 3.0}) {
      RandomBlock r = random_block(rng, n, 20);
      const Mat w = random_scaling(rng, n, spread);
      r.block.use_svec();
      ASSERT_TRUE(r.block.svec_by_rows) << "n = " << n;
      expect_schur_entries(r, w, "svec by rows");
      RandomBlock planned = r;
      planned.block.plan();
      planned.block.use_svec();
      ASSERT_TRUE(planned.block.svec_by_rows);
      for (std::size_t t = 0; t < planned.block.terms.size(); ++t)
        planned.dense[t] = r.dense[static_cast<std::size_t>(planned.block.terms[t].var)];
      expect_schur_entries(planned, w, "svec by rows, planned");
      // Dense terms, or too few: column by column.
      RandomBlock dense = random_block(rng, n, 20, true);
      dense.block.use_svec();
      ASSERT_FALSE(dense.block.svec_by_rows);
      expect_schur_entries(dense, w, "svec dense");
      RandomBlock few = random_block(rng, n, 15);
      few.block.use_svec();
      ASSERT_FALSE(few.block.svec_by_rows);
      expect_schur_entries(few, w, "svec, 15 terms");
    }
  }
}

TEST(BlockTerms, PlanOrdersDensestFirstAndPicksTheCheapRoutes) {
  std::mt19937 rng(7);
  RandomBlock r = random_block(rng, 30, 12);
  r.block.plan();
  EXPECT_FALSE(r.block.svec);  // order 30: never the svec form
  for (std::size_t t = 1; t < r.block.terms.size(); ++t)
    EXPECT_GE(r.block.terms[t - 1].nonzeros, r.block.terms[t].nonzeros);
  // The dense 30×30 terms come first and are formed as W F W (full); a single entry sums pairs.
  EXPECT_EQ(r.block.terms.front().nonzeros, 900);
  EXPECT_EQ(r.block.terms.front().route, Term::Route::full);
  EXPECT_EQ(r.block.terms.back().nonzeros, 1);
  EXPECT_EQ(r.block.terms.back().route, Term::Route::pairs);
  // Small blocks with many dense terms (tdt-backward-box-1024's 4×4 blocks): the svec form.
  RandomBlock small = random_block(rng, 4, 12, true);
  small.block.plan();
  EXPECT_TRUE(small.block.svec);
  EXPECT_EQ(small.block.svec_terms.rows(), 10);
  EXPECT_EQ(small.block.svec_terms.cols(), 12);
}

TEST(BlockTerms, DotsAndSumsMatchTheDenseForms) {
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  for (int n : {1, 3, 4, 5, 6, 7, 8, 11}) {
    for (bool svec : {false, true}) {
      SCOPED_TRACE(::testing::Message() << "n = " << n << (svec ? ", svec" : ""));
      RandomBlock r = random_block(rng, n, 9);
      if (svec) r.block.use_svec();
      // Both triangles of a non-symmetric M are read: ⟨F, M⟩ = Σᵢⱼ Fᵢⱼ Mᵢⱼ.
      const Mat m = Mat::NullaryExpr(n, n, [&] { return normal(rng); });
      r.block.dots(m);
      ASSERT_EQ(r.block.term_values.size(), 9);
      for (std::size_t t = 0; t < r.block.terms.size(); ++t) {
        const Mat& f = r.dense[t];
        ASSERT_NEAR(r.block.term_values[static_cast<Eigen::Index>(t)], f.cwiseProduct(m).sum(), 1e-13 * f.norm() * m.norm());
        ASSERT_NEAR(dot_term(r.block.terms[t], m), f.cwiseProduct(m).sum(), 1e-13 * f.norm() * m.norm());
      }
      // M += Σ cₜ Fₜ, with some coefficients zero (skipped), onto a non-zero M.
      r.block.set_coefs([&](const Term& t) { return t.var % 4 == 1 ? 0.0 : 0.5 + t.var; });
      Mat sum = m, expected = m;
      double scale = m.norm();
      for (std::size_t t = 0; t < r.block.terms.size(); ++t) {
        expected += r.block.term_coefs[static_cast<Eigen::Index>(t)] * r.dense[t];
        scale += std::fabs(r.block.term_coefs[static_cast<Eigen::Index>(t)]) * r.dense[t].norm();
      }
      r.block.add(sum);
      ASSERT_LE((sum - expected).norm(), 1e-14 * scale);
      Mat single = Mat::Zero(n, n);
      add_term(r.block.terms[2], -2.0, single);
      ASSERT_EQ((single + 2.0 * r.dense[2]).norm(), 0.0);
    }
  }
}

}  // namespace
}  // namespace trailercert::sdp::detail
