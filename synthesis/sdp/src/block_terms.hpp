// One PSD block's constraint matrices Fᵢ and the block's share of the Schur complement,
//   M_ac += ⟨Fₐ, W F_c W⟩,
// the solver's innermost loops.  They live here, outside solver.cpp, so that the tests can hold
// every route against that definition: the direction's iterative refinement makes up for a
// wrong M well enough that a wrong route can pass every small solver test.
#pragma once

#include "real.hpp"

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Dense>

TRAILERCERT_SDP_DETAIL_BEGIN

using Mat = RealMatrix;
using Vec = RealVector;

// One Fᵢ restricted to one PSD block: its upper triangle, one entry per pair row ≤ col.  The
// Schur routes use ⟨F, P⟩ = Σ weight·Pᵢⱼ for a symmetric P (weight: the value, twice off the
// diagonal) and (W F W)ᵢⱼ = Σ half·(Wᵢₖ Wₗⱼ + Wᵢₗ Wₖⱼ) over the entries (k, l): half the
// products and a quarter of the loop trips of summing over both triangles.
struct Term {
  int var = 0;  // 0..m-1, or m for F₀
  std::vector<int> row, col;
  std::vector<Real> value, half;  // half: the value, halved on the diagonal
  int nonzeros = 0;  // in both triangles
  enum class Route { full, rows, pairs } route = Route::pairs;  // how its Schur row is formed
  std::vector<int> positions;  // where (var, later term's var) adds to the Schur system (Solver::setup)

  // Appends the entry (row, col) = (col, row) = value; row ≤ col, each pair at most once.
  void add_entry(int row, int col, Real value);
  Real weight(std::size_t e) const { return row[e] == col[e] ? value[e] : 2.0 * value[e]; }
};

// ⟨F, M⟩, both triangles of M read (M need not be symmetric).
Real dot_term(const Term& t, const Mat& M);

// M += scale·F, both triangles.
void add_term(const Term& t, Real scale, Mat& M);

// svec index of (i, j), i ≥ j, in an n×n block: the lower triangle column by column.
inline int svec_index(int n, int i, int j) { return j * n - j * (j - 1) / 2 + (i - j); }

// The terms of one n×n PSD block and how its Schur entries are formed: per term one of SDPA's
// three routes (Fujisawa–Kojima–Nakata), or, for the whole block, the svec form: column t of
// svec_terms is svec(F_t) of terms[t] (the lower triangle column by column, off-diagonal entries
// times √2, so that ⟨A, B⟩ = svec(A)ᵀ svec(B)); then A(M) on the block is one product
// F̃ᵀ svec(M), Σ cₜ Fₜ is F̃ c, and the block's Schur entries are F̃ᵀ (W ⊛ W) F̃: dense products
// in place of loops over scattered entries.
struct BlockTerms {
  int n = 0;
  std::vector<Term> terms;
  bool svec = false;
  Mat svec_terms;  // F̃, when svec
  // F̃'s nonzeros column by column (compressed sparse columns): column t's rows and values are
  // svec_rows/svec_values[svec_start[t] .. svec_start[t + 1]).  The Schur products take K F̃ by
  // these (the Lyapunov LMIs' terms fill 15 of the 36 svec entries of an 8×8 block).
  std::vector<int> svec_start, svec_rows;
  std::vector<Real> svec_values;
  bool svec_by_rows = false;  // how BlockSchur::begin sums the entries of F̃ᵀ K F̃ (use_svec)
  Vec svec_work;  // svec(M) in dots, F̃ c in add where the svec length is not fixed (with_svec_rows)
  Vec term_values, term_coefs;  // per term: ⟨F_t, M⟩ of dots, the coefficients of add

  // Orders the terms densest first and chooses each term's route, and the svec form, by their
  // multiply–add counts (block_terms.cpp).
  void plan();
  // Builds svec_terms and sets svec (plan calls it where the svec form is cheaper).
  void use_svec();
  // term_values[t] = ⟨F_t, M⟩ for every term, both triangles of M read (as dot_term).
  void dots(const Mat& M);
  // term_coefs[t] = coef(terms[t]) for every term.
  template <class F>
  void set_coefs(F&& coef) {
    term_coefs.resize(static_cast<Eigen::Index>(terms.size()));
    for (std::size_t t = 0; t < terms.size(); ++t) term_coefs[static_cast<Eigen::Index>(t)] = coef(terms[t]);
  }
  // M += Σₜ term_coefs[t] F_t (as add_term, term by term).
  void add(Mat& M);
};

// ⟨Fₐ, W F_c W⟩ for the pairs of terms of a block, row by row of the block's upper triangle,
// with scratch sized once for the largest block, so that mixed orders allocate nothing per
// iteration; the sparse routes hold no terms×terms matrix (a large block has a term per free
// variable), only the svec form does (its blocks have order 4–8 in the solver).
class BlockSchur {
 public:
  // Grows the scratch to fit the block.
  void reserve(const BlockTerms& b);
  // Frees the scratch.
  void release();
  // Starts a block, with W symmetric exactly (the routes read its upper triangle).  work and
  // product are n×n scratch the caller lends (resized here; the solver's per-block matrices, so
  // that large blocks hold no extra n² buffers).  All four must outlive the rows read.
  void begin(const BlockTerms& b, const Mat& W, Mat& work, Mat& product);
  // ⟨F_a, W F_c W⟩ for c = a, …, terms − 1, term a by its own route; valid until the next call.
  // (Inline for the svec form, which begin() has formed whole: tdt-backward-box-1024's 4×4
  // blocks ask for 12 rows each per iteration.)
  Eigen::Map<const Vec> row(std::size_t a) {
    const auto first = static_cast<Eigen::Index>(a);
    const auto later = static_cast<Eigen::Index>(block_->terms.size()) - first;
    if (block_->svec) return Eigen::Map<const Vec>(local_.data() + first * local_.rows() + first, later);
    return route_row(a);
  }
  // sink(a, c, ⟨F_a, W F_c W⟩) for every a ≤ c.
  template <class Sink>
  void assemble(const BlockTerms& b, const Mat& W, Mat& work, Mat& product, Sink&& sink) {
    begin(b, W, work, product);
    for (std::size_t a = 0; a < b.terms.size(); ++a) {
      const auto values = row(a);
      for (Eigen::Index k = 0; k < values.size(); ++k) sink(a, a + static_cast<std::size_t>(k), values[k]);
    }
  }

 private:
  Eigen::Map<const Vec> route_row(std::size_t a);  // row() of a block not in svec form

  const BlockTerms* block_ = nullptr;
  const Mat* w_ = nullptr;
  Mat* work_ = nullptr;  // Fₐ W of the rows and full routes
  Mat* product_ = nullptr;  // W Fₐ W of the full route
  Mat kron_, kron_terms_, kron_terms_t_, local_;  // the svec form's W ⊛ W, K F̃, its transpose and
                                                 // F̃ᵀ K F̃ (entry (a, c) at (c, a))
  Vec row_;  // the current row
};

// The HKM direction's share of the Schur complement of one block (Solver, Settings::hkm_order):
//   M_ac += ⟨Fₐ, Z⁻¹ F_c Y⟩ = tr(Fₐ Z⁻¹ F_c Y),
// symmetric in a and c since Z⁻¹ and Y are.  No scaling point, so no svec form and no symmetric
// half-products: per term a, the cheapest of three routes by multiply–add count (hkm_schur_row):
// pairs (four products per pair of upper entries of Fₐ and F_c), rows (Fₐ Z⁻¹ by axpys, then one
// length-n dot per later entry and triangle), full (Z⁻¹ Fₐ Y densely, BLAS for large blocks,
// read at the later terms' entries).  later_entries: the upper entries of terms a, …, last.
// row: the result (c = a, …) in its first entries, sized once to the terms; work, product: n×n scratch.  forced: a route for every term (the
// tests).
void hkm_schur_row(const BlockTerms& b, std::size_t a, Real later_entries, const Mat& zinv, const Mat& y,
                   Mat& work, Mat& product, Vec& row, std::optional<Term::Route> forced = std::nullopt);

// sink(a, c, ⟨F_a, Z⁻¹ F_c Y⟩) for every a ≤ c.
template <class Sink>
void assemble_hkm(const BlockTerms& b, const Mat& zinv, const Mat& y, Mat& work, Mat& product, Vec& row,
                  Sink&& sink, std::optional<Term::Route> forced = std::nullopt) {
  Real later = 0;  // upper entries of the terms a, …, last
  for (const Term& t : b.terms) later += static_cast<Real>(t.value.size());
  for (std::size_t a = 0; a < b.terms.size(); ++a) {
    hkm_schur_row(b, a, later, zinv, y, work, product, row, forced);
    for (std::size_t c = a; c < b.terms.size(); ++c) sink(a, c, row[static_cast<Eigen::Index>(c - a)]);
    later -= static_cast<Real>(b.terms[a].value.size());
  }
}

TRAILERCERT_SDP_DETAIL_END
