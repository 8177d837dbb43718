// The Schur routes and the svec form of one PSD block (block_terms.hpp).
#include "block_terms.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <type_traits>
#include <utility>

#include "block_kernels.hpp"

TRAILERCERT_SDP_DETAIL_BEGIN

void Term::add_entry(int r, int c, Real v) {
  row.push_back(r), col.push_back(c), value.push_back(v);
  half.push_back(r == c ? 0.5 * v : v);
  nonzeros += r == c ? 1 : 2;
}

Real dot_term(const Term& t, const Mat& M) {
  Real s = 0;
  for (std::size_t e = 0; e < t.value.size(); ++e) {
    const int i = t.row[e], j = t.col[e];
    s += t.value[e] * (i == j ? M(i, i) : M(i, j) + M(j, i));
  }
  return s;
}

void add_term(const Term& t, Real scale, Mat& M) {
  for (std::size_t e = 0; e < t.value.size(); ++e) {
    const int i = t.row[e], j = t.col[e];
    const Real v = scale * t.value[e];
    M(i, j) += v;
    if (i != j) M(j, i) += v;
  }
}

namespace {

// f(integral_constant<S>) with S = n(n+1)/2, the svec length of an n×n block, for the orders 4–8
// of the svec form, so that its column products run with that length fixed; Dynamic for other
// orders.  Debug builds (the sanitizer run) instantiate order 4 and Dynamic only, so that the
// fixed-size code is sanitized without eight instrumented copies.  (Eigen's dynamic GEMM of
// F̃ᵀ K F̃ was faster than fixed columns for 7–8 only while the products were dense; over F̃'s
// nonzeros the fixed length is faster there too: 35.1 against 38.5 ms.)
template <class F>
void with_svec_rows(int n, F&& f) {
  switch (n) {
    case 4: return f(std::integral_constant<int, 10>{});
#ifdef NDEBUG
    case 5: return f(std::integral_constant<int, 15>{});
    case 6: return f(std::integral_constant<int, 21>{});
    case 7: return f(std::integral_constant<int, 28>{});
    case 8: return f(std::integral_constant<int, 36>{});
#endif
    default: break;
  }
  f(std::integral_constant<int, Eigen::Dynamic>{});
}
// n for the svec length S = n(n+1)/2 (Dynamic for Dynamic).
template <int S>
constexpr int order_of_svec() {
  if constexpr (S == Eigen::Dynamic) {
    return Eigen::Dynamic;
  } else {
    int n = 0;
    while (n * (n + 1) / 2 < S) ++n;
    return n;
  }
}
// (i, j), i ≥ j, of each svec position of an N×N block: the lower triangle column by column.
template <int N>
constexpr std::array<std::pair<int, int>, N*(N + 1) / 2> svec_positions() {
  std::array<std::pair<int, int>, N*(N + 1) / 2> position{};
  for (int j = 0, p = 0; j < N; ++j)
    for (int i = j; i < N; ++i, ++p) position[static_cast<std::size_t>(p)] = {i, j};
  return position;
}
// F̃ of the block, its row count fixed at compile time where S is.
template <int S>
auto svec_columns(const BlockTerms& b) {
  return Eigen::Map<const Eigen::Matrix<Real, S, Eigen::Dynamic>>(b.svec_terms.data(), b.svec_terms.rows(),
                                                                     b.svec_terms.cols());
}
// A svec work vector: on the stack for a fixed S (a view of b.svec_work executed 6 % more
// instructions on tdt-backward-box-1024), the block's buffer otherwise, so no call allocates.
template <int S>
auto svec_vector(BlockTerms& b) {
  if constexpr (S == Eigen::Dynamic) return Eigen::Map<Vec>(b.svec_work.data(), b.svec_work.size());
  else return Eigen::Matrix<Real, S, 1>();
}

// The svec form's entries ⟨F̃ₐ, G_c⟩, G = K F̃, for a sparse F̃ (the Lyapunov LMIs' terms fill
// 15 of the 36 svec entries of an 8×8 block): Σₑ F̃ₐ[rₑ] Gᵀ[c, rₑ] over F̃ₐ's nonzeros e for all
// c ≥ a at once, as axpys of contiguous pieces of Gᵀ's columns (gt: nt × svec length, column
// major) into out[c + a·ld].
void schur_by_rows(const BlockTerms& b, const Real* gt, Real* out, Eigen::Index ld) {
  const auto nt = static_cast<Eigen::Index>(b.terms.size());
  for (Eigen::Index a = 0; a < nt; ++a) {
    Real* row = out + a * ld + a;
    const Eigen::Index later = nt - a;
    std::fill(row, row + later, 0.0);
    for (int e = b.svec_start[static_cast<std::size_t>(a)]; e < b.svec_start[static_cast<std::size_t>(a) + 1]; ++e) {
      const Real v = b.svec_values[static_cast<std::size_t>(e)];
      const Real* g = gt + b.svec_rows[static_cast<std::size_t>(e)] * nt + a;
      for (Eigen::Index c = 0; c < later; ++c) row[c] += v * g[c];
    }
  }
}

// The pairs routes of NT and HKM: sums[c − a] += Σ over the upper entries e of Fₐ and f of F_c,
// for every c ≥ a, of weightₑ · h_f · pair(k_f, l_f), where entry(e) gives (weightₑ, pair) for
// Fₐ's entry e and pair, inlined into the innermost loop, reads the scaling matrices' columns of
// that entry.  Entry by entry of Fₐ, so that those columns stay in the cache for every c.
template <class Entry>
void sum_over_pairs(const BlockTerms& b, std::size_t a, Real* sums, Entry&& entry) {
  const Term& ta = b.terms[a];
  for (std::size_t e = 0; e < ta.value.size(); ++e) {
    const auto [weight, pair] = entry(e);
    for (std::size_t c = a; c < b.terms.size(); ++c) {
      const Term& tc = b.terms[c];
      const int* k = tc.row.data();
      const int* l = tc.col.data();
      const Real* h = tc.half.data();
      Real inner = 0;
      for (std::size_t f = 0, nf = tc.half.size(); f < nf; ++f) inner += h[f] * pair(k[f], l[f]);
      sums[c - a] += weight * inner;
    }
  }
}

}  // namespace

void BlockTerms::plan() {
  // Densest first (as SDPA does): a dense Fᵢ — often F₀ — is then formed once as W Fᵢ W and
  // paired with every sparser term, instead of entering every sparse pair sum.
  std::sort(terms.begin(), terms.end(), [](const Term& a, const Term& c) {
    return a.nonzeros != c.nonzeros ? a.nonzeros > c.nonzeros : a.var < c.var;
  });
  const Real order = n;
  // Multiply–adds per term a, with `later` the upper-triangle entries of the terms c ≥ a: full
  // forms W Fₐ W (n³), rows forms Fₐ W and one length-n dot per later entry, pairs takes two
  // products per pair of upper entries.
  Real later = 0, sparse_cost = 0;
  for (auto it = terms.rbegin(); it != terms.rend(); ++it) {
    const Real nnz = it->nonzeros;
    const Real upper = static_cast<Real>(it->value.size());
    later += upper;
    const Real full = nnz * order + order * order * order + later;
    const Real rows = nnz * order + order * later;
    const Real pairs = 2 * upper * later;
    it->route = (pairs <= rows && pairs <= full) ? Term::Route::pairs
                : (rows <= full)                  ? Term::Route::rows
                                                  : Term::Route::full;
    sparse_cost += std::min({full, rows, pairs});
  }
  // The svec form for blocks of order 4–8 when its dense products, (s² + sT)·T multiply–adds
  // with s = n(n+1)/2 and T terms, cost at most 3 times the sparse routes' count: the routes'
  // loops over scattered entries take about 6 instructions per multiply–add, the dense products
  // 1–2.  (The count leaves out A(M) and A*(c), s·T against the terms' nonzeros, six or more
  // times per iteration: small next to the Schur entries for the blocks chosen.)  Measured with
  // callgrind over whole benchmark runs in docs/sdp.md.
  const Real sv = order * (order + 1) / 2, nt = static_cast<Real>(terms.size());
  svec = false;
  if (n >= 4 && n <= 8 && !terms.empty() && (sv * sv + sv * nt) * nt <= 3 * sparse_cost) use_svec();
}

void BlockTerms::use_svec() {
  svec = true;
  const int dim = n * (n + 1) / 2;
  svec_work.resize(dim);
  svec_terms = Mat::Zero(dim, static_cast<Eigen::Index>(terms.size()));
  for (std::size_t t = 0; t < terms.size(); ++t) {
    const Term& term = terms[t];
    for (std::size_t e = 0; e < term.value.size(); ++e) {
      const int i = term.col[e], j = term.row[e];  // (i ≥ j): svec runs over the lower triangle
      svec_terms(svec_index(n, i, j), static_cast<Eigen::Index>(t)) += (i == j ? Real(1) : std::sqrt(Real(2))) * term.value[e];
    }
  }
  svec_start.assign(1, 0);
  svec_rows.clear(), svec_values.clear();
  for (Eigen::Index t = 0; t < svec_terms.cols(); ++t) {
    for (Eigen::Index p = 0; p < dim; ++p)
      if (const Real v = svec_terms(p, t); v != 0.0) svec_rows.push_back(static_cast<int>(p)), svec_values.push_back(v);
    svec_start.push_back(static_cast<int>(svec_rows.size()));
  }
  // Row by row where F̃ is sparse and the rows are long enough to vectorize (BlockSchur::begin):
  // the 64-block 8×8 benchmark's 37 terms fill 42 % of F̃, 181 M instructions by rows against
  // 204 M by columns; for tdt-backward-box-1024's 12 terms of a 4×4 block rows took 326 M
  // against 250 M, hence at least 16 terms.
  svec_by_rows = terms.size() >= 16 && 2 * svec_rows.size() < static_cast<std::size_t>(svec_terms.size());
}

void BlockTerms::dots(const Mat& M) {
  assert(M.rows() == n && M.cols() == n);
  term_values.resize(static_cast<Eigen::Index>(terms.size()));
  if (!svec) {
    for (std::size_t t = 0; t < terms.size(); ++t) term_values[static_cast<Eigen::Index>(t)] = dot_term(terms[t], M);
    return;
  }
  with_svec_rows(n, [&](auto rows) {
    constexpr int S = decltype(rows)::value;
    constexpr int N = order_of_svec<S>();
    const int order = N == Eigen::Dynamic ? n : N;  // a constant where S is: the loops unroll
    const auto m = view<N>(M);
    const Real r = std::sqrt(Real(0.5));
    auto v = svec_vector<S>(*this);
    for (int j = 0, k = 0; j < order; ++j) {
      v[k++] = m(j, j);
      for (int i = j + 1; i < order; ++i) v[k++] = r * (m(i, j) + m(j, i));
    }
    const auto ft = svec_columns<S>(*this);
    if constexpr (S == Eigen::Dynamic) term_values.noalias() = ft.transpose() * v;
    else
      for (Eigen::Index t = 0; t < ft.cols(); ++t) term_values[t] = ft.col(t).dot(v);
  });
}

void BlockTerms::add(Mat& M) {
  assert(M.rows() == n && M.cols() == n);
  if (!svec) {
    for (std::size_t t = 0; t < terms.size(); ++t)
      if (const Real c = term_coefs[static_cast<Eigen::Index>(t)]; c != 0.0) add_term(terms[t], c, M);
    return;
  }
  with_svec_rows(n, [&](auto rows) {
    constexpr int S = decltype(rows)::value;
    const Real r = std::sqrt(Real(0.5));
    const auto ft = svec_columns<S>(*this);
    auto v = svec_vector<S>(*this);
    if constexpr (S == Eigen::Dynamic) {
      v.noalias() = ft * term_coefs;
    } else {
      v.setZero();
      for (Eigen::Index t = 0; t < ft.cols(); ++t)
        if (const Real c = term_coefs[t]; c != 0.0) v += c * ft.col(t);
    }
    constexpr int N = order_of_svec<S>();
    const int order = N == Eigen::Dynamic ? n : N;  // a constant where S is: the loops unroll
    auto m = view<N>(M);
    for (int j = 0, k = 0; j < order; ++j) {
      m(j, j) += v[k++];
      for (int i = j + 1; i < order; ++i, ++k) {
        m(i, j) += r * v[k];
        m(j, i) += r * v[k];
      }
    }
  });
}

void BlockSchur::reserve(const BlockTerms& b) {
  const auto nt = static_cast<Eigen::Index>(b.terms.size());
  if (row_.size() < nt) row_.resize(nt);
  if (!b.svec) return;
  const Eigen::Index dim = b.svec_terms.rows();
  if (kron_.rows() < dim) kron_.resize(dim, dim);
  if (kron_terms_.size() < dim * nt) kron_terms_.resize(dim, nt);
  if (kron_terms_t_.size() < dim * nt) kron_terms_t_.resize(nt, dim);
  if (local_.rows() < nt) local_.resize(nt, nt);
}

void BlockSchur::release() {
  kron_.resize(0, 0), kron_terms_.resize(0, 0), kron_terms_t_.resize(0, 0), local_.resize(0, 0);
  row_.resize(0);
}

void BlockSchur::begin(const BlockTerms& b, const Mat& W, Mat& work, Mat& product) {
  block_ = &b;
  w_ = &W;
  work_ = &work;
  product_ = &product;
  if (!b.svec) {
    work.resize(b.n, b.n);
    product.resize(b.n, b.n);
    return;
  }
  assert(kron_.rows() >= b.svec_terms.rows() && local_.rows() >= static_cast<Eigen::Index>(b.terms.size()) &&
         kron_terms_.size() >= b.svec_terms.size() && kron_terms_t_.size() >= b.svec_terms.size() &&
         "BlockSchur::reserve was not called for this block");
  assert(b.svec_start.size() == b.terms.size() + 1 && "use_svec was not called after the last change to the terms");
  // K = W ⊛ W, svec(W A W) = K svec(A) for symmetric A:
  //   K[(ij),(kl)] = cᵢⱼ cₖₗ (Wᵢₖ Wⱼₗ + Wᵢₗ Wⱼₖ)/2, c = 1 on the diagonal and √2 off it.
  with_svec_rows(b.n, [&](auto rows) {
    constexpr int S = decltype(rows)::value;
    // The order itself at compile time where S is (S = n(n+1)/2), so that K's loops unroll:
    // they were a quarter of begin() on tdt-backward-box-1024's 4×4 blocks.
    constexpr int N = order_of_svec<S>();
    const int n = N == Eigen::Dynamic ? b.n : N;
    const auto w = view<N>(W);
    const auto terms = svec_columns<S>(b);
    const Eigen::Index dim = terms.rows(), nt = terms.cols();
    Eigen::Map<Eigen::Matrix<Real, S, S>> kron(kron_.data(), dim, dim);  // kron_: at least dim²
    const Real root2 = std::sqrt(Real(2));
    // K's entries (p, q) and (q, p) for svec positions p = (i, j) and q = (k, l).
    const auto set_kron = [&](int p, int q, int i, int j, int k, int l) {
      const Real c = 0.5 * (i == j ? 1.0 : root2) * (k == l ? 1.0 : root2);
      kron(p, q) = kron(q, p) = c * (w(i, k) * w(j, l) + w(i, l) * w(j, k));
    };
    if constexpr (S != Eigen::Dynamic) {
      // Over a table of svec positions: constant trip counts, so the loops unroll.
      static constexpr auto position = svec_positions<N>();
      for (int p = 0; p < S; ++p)
        for (int q = p; q < S; ++q)
          set_kron(p, q, position[p].first, position[p].second, position[q].first, position[q].second);
    } else {
      for (int j = 0, p = 0; j < n; ++j)
        for (int i = j; i < n; ++i, ++p) {
          int q = p;  // from (k, l) = (i, j) on: the upper triangle of K, mirrored
          for (int l = j; l < n; ++l)
            for (int k = (l == j ? i : l); k < n; ++k, ++q) set_kron(p, q, i, j, k, l);
        }
    }
    // G = K F̃ column by column from F̃'s nonzeros (axpys of K's columns), then the entries
    // ⟨F̃ₐ, G_c⟩ for a ≤ c into local_, which holds entry (a, c) at (c, a) so that row(a) is a
    // piece of a column.  (Eigen's GEMM of the dense F̃ᵀ K F̃ took 2.5 times the instructions on
    // the 64-block 8×8 benchmark: its packing dominates at 36 × 37, and it forms both triangles.)
    Eigen::Map<Eigen::Matrix<Real, S, Eigen::Dynamic>> kron_terms(kron_terms_.data(), dim, nt);
    const int* start = b.svec_start.data();
    const int* rows_of = b.svec_rows.data();
    const Real* values = b.svec_values.data();
    for (Eigen::Index t = 0; t < nt; ++t) {
      auto g = kron_terms.col(t);
      g.setZero();
      for (int e = start[t]; e < start[t + 1]; ++e) g.noalias() += values[e] * kron.col(rows_of[e]);
    }
    Real* const local = local_.data();
    const Eigen::Index ld = local_.rows();
    if (!b.svec_by_rows) {
      // Column by column: a dense dot for a dense F̃_c, a gather over its nonzeros otherwise.
      for (Eigen::Index c = 0; c < nt; ++c) {
        const int first = start[c], count = start[c + 1] - first;
        if (2 * count >= dim) {  // from half the entries on, the vectorized dense dot is cheaper
          for (Eigen::Index a = 0; a <= c; ++a) local[c + a * ld] = terms.col(c).dot(kron_terms.col(a));
        } else {
          for (Eigen::Index a = 0; a <= c; ++a) {
            const Real* g = kron_terms.col(a).data();
            Real sum = 0;
            for (int e = first; e < first + count; ++e) sum += values[e] * g[rows_of[e]];
            local[c + a * ld] = sum;
          }
        }
      }
      return;
    }
    Eigen::Map<Mat> kron_terms_t(kron_terms_t_.data(), nt, dim);
    kron_terms_t = kron_terms.transpose();
    schur_by_rows(b, kron_terms_t.data(), local, ld);
  });
}

Eigen::Map<const Vec> BlockSchur::route_row(std::size_t a) {
  const BlockTerms& b = *block_;
  const std::size_t nt = b.terms.size();
  const auto later = static_cast<Eigen::Index>(nt - a);  // entries c = a, …, nt − 1
  Eigen::Map<const Vec> result(row_.data(), later);
  with_size(b.n, [&](auto size) {
    constexpr int N = decltype(size)::value;
    const auto w = view<N>(*w_);
    const Eigen::Index n = b.n;
    const Term& ta = b.terms[a];
    // W is symmetric (scaling), so are Fₐ, Fc and W Fₐ W: every route reads upper triangles only.
    if (ta.route == Term::Route::pairs) {
      // ⟨Fₐ, W Fc W⟩ = Σ over entries (i, j) of Fₐ and (k, l) of Fc of
      //   weightᵢⱼ · halfₖₗ · (Wᵢₖ Wₗⱼ + Wᵢₗ Wₖⱼ).
      row_.head(later).setZero();
      sum_over_pairs(b, a, row_.data(), [&](std::size_t e) {
        const Real* wi = w.data() + n * ta.row[e];
        const Real* wj = w.data() + n * ta.col[e];
        return std::pair{ta.weight(e), [wi, wj](int k, int l) { return wi[k] * wj[l] + wi[l] * wj[k]; }};
      });
      return;
    }
    auto work = view<N>(*work_);  // Fₐ W
    // Fₐ W by rows of W (the row updates of a column-major matrix run scalar and strided), or,
    // in a dynamic-size block for a term of at least 2n nonzeros (n upper entries), as
    // (W Fₐ)ᵀ (both symmetric) with W Fₐ formed by axpys of W's columns: 14 % of gpp100's
    // solve ran in those row updates; the transpose costs n², so it pays from about n upper
    // entries on (arch0's terms have a few, and took 15 % longer by columns).  Not by BLAS for
    // a dense Fₐ: 5 % faster on gpp100, but a threaded OpenBLAS then rounded it to 3.3e-7
    // instead of 3.5e-8.
    bool by_columns = false;
    if constexpr (N == Eigen::Dynamic) by_columns = ta.nonzeros >= 2 * n;
    if (by_columns) {
      auto wf = view<N>(*product_);
      wf.setZero();
      for (std::size_t e = 0; e < ta.value.size(); ++e) {
        const int i = ta.row[e], j = ta.col[e];
        wf.col(j) += ta.value[e] * w.col(i);
        if (i != j) wf.col(i) += ta.value[e] * w.col(j);
      }
      work = wf.transpose();
    } else {
      work.setZero();
      for (std::size_t e = 0; e < ta.value.size(); ++e) {
        const int i = ta.row[e], j = ta.col[e];
        work.row(i) += ta.value[e] * w.row(j);
        if (i != j) work.row(j) += ta.value[e] * w.row(i);
      }
    }
    if (ta.route == Term::Route::full) {
      auto wfw = view<N>(*product_);
      product<N, false, false>(w, work, wfw);  // W Fₐ W (BLAS for large blocks)
      for (std::size_t c = a; c < nt; ++c) {
        const Term& tc = b.terms[c];
        Real s = 0;
        for (std::size_t f = 0; f < tc.value.size(); ++f) s += tc.weight(f) * wfw(tc.row[f], tc.col[f]);
        row_[static_cast<Eigen::Index>(c - a)] = s;
      }
    } else {
      for (std::size_t c = a; c < nt; ++c) {
        const Term& tc = b.terms[c];
        Real s = 0;  // (W Fₐ W)ₖₗ = W.col(k) · (Fₐ W).col(l)
        for (std::size_t f = 0; f < tc.value.size(); ++f) s += tc.weight(f) * w.col(tc.row[f]).dot(work.col(tc.col[f]));
        row_[static_cast<Eigen::Index>(c - a)] = s;
      }
    }
  });
  return result;
}

void hkm_schur_row(const BlockTerms& b, std::size_t a, Real later_entries, const Mat& zinv, const Mat& y,
                   Mat& work, Mat& product, Vec& row, std::optional<Term::Route> forced) {
  const std::size_t nt = b.terms.size();
  const Eigen::Index n = b.n;
  const Term& ta = b.terms[a];
  if (row.size() < static_cast<Eigen::Index>(nt)) row.resize(static_cast<Eigen::Index>(nt));  // once per solve
  auto out = row.head(static_cast<Eigen::Index>(nt - a));
  out.setZero();
  const Real order = static_cast<Real>(n);
  const Real upper = static_cast<Real>(ta.value.size());
  const Real pairs = 4 * upper * later_entries;
  const Real rows = 2 * order * upper + order * order + 2 * order * later_entries;
  const Real full = 2 * order * upper + order * order * order + 2 * later_entries;
  const Term::Route route = forced ? *forced
                            : (pairs <= rows && pairs <= full) ? Term::Route::pairs
                            : (full < rows)                    ? Term::Route::full
                                                               : Term::Route::rows;
  if (route == Term::Route::pairs) {
    // Over the upper entries (i, j) of Fₐ and (k, l) of F_c, values halved on the diagonal of
    // both, tr(Fₐ Z⁻¹ F_c Y) = Σ hₐ h_c (Z⁻¹ⱼₖ Yₗᵢ + Z⁻¹ⱼₗ Yₖᵢ + Z⁻¹ᵢₖ Yₗⱼ + Z⁻¹ᵢₗ Yₖⱼ): the four
    // orientations of the two entries (a diagonal entry's two coincide, hence the halves).
    sum_over_pairs(b, a, out.data(), [&](std::size_t e) {
      const Real* zi = zinv.data() + n * ta.row[e];
      const Real* zj = zinv.data() + n * ta.col[e];
      const Real* yi = y.data() + n * ta.row[e];
      const Real* yj = y.data() + n * ta.col[e];
      return std::pair{ta.half[e], [zi, zj, yi, yj](int k, int l) {
                         return zj[k] * yi[l] + zj[l] * yi[k] + zi[k] * yj[l] + zi[l] * yj[k];
                       }};
    });
    return;
  }
  // Z⁻¹ Fₐ by axpys of Z⁻¹'s columns.
  work.setZero(n, n);
  for (std::size_t e = 0; e < ta.value.size(); ++e) {
    const int i = ta.row[e], j = ta.col[e];
    work.col(j) += ta.value[e] * zinv.col(i);
    if (i != j) work.col(i) += ta.value[e] * zinv.col(j);
  }
  if (route == Term::Route::full) {
    product.resize(n, n);
    if (n >= kLapackOrder) multiply(work, false, y, false, product);  // Z⁻¹ Fₐ Y
    else product.noalias() = work * y;
    for (std::size_t c = a; c < nt; ++c) out[static_cast<Eigen::Index>(c - a)] = dot_term(b.terms[c], product);
    return;
  }
  // (Z⁻¹ Fₐ Y)ₖₗ = (Fₐ Z⁻¹)ᵀ.col(k) · Y.col(l), with Fₐ Z⁻¹ = (Z⁻¹ Fₐ)ᵀ held by columns.
  product = work.transpose();
  for (std::size_t c = a; c < nt; ++c) {
    const Term& tc = b.terms[c];
    Real s = 0;
    for (std::size_t f = 0; f < tc.value.size(); ++f) {
      const int k = tc.row[f], l = tc.col[f];
      const Real kl = product.col(k).dot(y.col(l));
      s += tc.value[f] * (k == l ? kl : kl + product.col(l).dot(y.col(k)));
    }
    out[static_cast<Eigen::Index>(c - a)] = s;
  }
}

TRAILERCERT_SDP_DETAIL_END
