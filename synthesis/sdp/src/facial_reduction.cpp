#include "facial_reduction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <utility>

namespace trailercert::sdp::detail {
namespace {

// A pivot of s·Fᵢ's Cholesky factorization, and every entry of what is left after the pivots,
// counts as zero below this fraction of Fᵢ's largest diagonal entry in the block: rounding
// level of the data with room for the elimination.  (A PSD Fᵢ of true rank r whose smallest
// eigenvalues fall below it is reduced as if of lower rank: the lifted Y then misses ⟨Fᵢ, Y⟩ = 0
// by that fraction, which the DIMACS errors of the lifted result, evaluated on the original
// problem, show.)
constexpr double kRankTolerance = 1e-12;
// A reduced entry at most this fraction of the magnitudes summed into it is a cancellation,
// zero in exact arithmetic (e.g. F₀'s couplings through R on gpp), and dropped.
constexpr double kCancellation = 1e-14;
// The kept coordinates: 0..dim−1 without the pivots, ascending.
std::vector<int> complement(const std::vector<int>& pivots, int dim) {
  std::vector<char> is_pivot(static_cast<std::size_t>(dim), 0);
  for (int p : pivots) is_pivot[static_cast<std::size_t>(p)] = 1;
  std::vector<int> kept;
  for (int u = 0; u < dim; ++u)
    if (!is_pivot[static_cast<std::size_t>(u)]) kept.push_back(u);
  return kept;
}

// An LP block: s·Fᵢ's entries there are positive (face_of_constraint checked the sign), and each
// forces its coordinate of Y to 0.  No factorization.
void analyse_lp_block(const std::vector<const Entry*>& entries, int dim, double sign, FaceBlock& face) {
  face.lp = true;
  face.pivots.clear();
  for (const Entry* e : entries) face.pivots.push_back(e->row);
  face.kept = complement(face.pivots, dim);
  face.coupled.clear();
  face.R.resize(static_cast<Eigen::Index>(face.pivots.size()), 0);
  face.g.resize(static_cast<Eigen::Index>(entries.size()));
  for (std::size_t p = 0; p < entries.size(); ++p) face.g[static_cast<Eigen::Index>(p)] = sign * entries[p]->value;
}

// Whether s·Fᵢ's entries in one PSD block form a PSD matrix; if so, its face (pivots, kept
// coordinates, R and G).  `entries` are Fᵢ's nonzeros in the block, `dim` the block's order.
bool analyse_block(const std::vector<const Entry*>& entries, int dim, double sign, FaceBlock& face) {
  std::vector<int> support;
  for (const Entry* e : entries) {
    support.push_back(e->row);
    support.push_back(e->col);
  }
  std::sort(support.begin(), support.end());
  support.erase(std::unique(support.begin(), support.end()), support.end());
  const int s = static_cast<int>(support.size());
  if (s > kMaxFactorOrder) return false;
  const double step_work = static_cast<double>(s) * s;  // one pivot's update
  auto local = [&](int coordinate) {
    return static_cast<int>(std::lower_bound(support.begin(), support.end(), coordinate) - support.begin());
  };
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(s, s);
  for (const Entry* e : entries) {
    const int i = local(e->row), j = local(e->col);
    F(i, j) = F(j, i) = sign * e->value;
  }
  double scale = 0;  // Fᵢ's largest diagonal entry in the block (a loop: GCC warns on maxCoeff of what may be empty)
  for (int a = 0; a < s; ++a) scale = std::max(scale, F(a, a));
  if (!(scale > 0)) return false;
  const double tol = kRankTolerance * scale;
  // Pivoted (diagonal pivoting) Cholesky: the pivots P are a basis of Fᵢ's range.
  Eigen::MatrixXd W = F;
  std::vector<char> used(static_cast<std::size_t>(s), 0);
  std::vector<int> pivots;  // local
  for (;;) {
    int best = -1;
    double largest = tol;
    for (int a = 0; a < s; ++a)
      if (!used[static_cast<std::size_t>(a)] && W(a, a) > largest) largest = W(a, a), best = a;
    if (best < 0) break;
    if (static_cast<double>(pivots.size() + 1) * step_work > kMaxFactorWork) return false;
    used[static_cast<std::size_t>(best)] = 1;
    pivots.push_back(best);
    const Eigen::VectorXd l = W.col(best) / std::sqrt(largest);
    W.noalias() -= l * l.transpose();
  }
  // PSD of rank |P| exactly when nothing is left (a negative or indefinite rest is not).
  for (int b = 0; b < s; ++b)
    for (int a = 0; a < s; ++a)
      if (!used[static_cast<std::size_t>(a)] && !used[static_cast<std::size_t>(b)] && std::fabs(W(a, b)) > tol)
        return false;
  const int r = static_cast<int>(pivots.size());
  std::vector<int> rest;  // local, ascending: the support outside P
  for (int a = 0; a < s; ++a)
    if (!used[static_cast<std::size_t>(a)]) rest.push_back(a);
  face.pivots.clear();
  for (int p : pivots) face.pivots.push_back(support[static_cast<std::size_t>(p)]);
  face.kept = complement(face.pivots, dim);
  face.coupled.clear();
  for (int a : rest) {
    const int u = support[static_cast<std::size_t>(a)];
    face.coupled.push_back(static_cast<int>(std::lower_bound(face.kept.begin(), face.kept.end(), u) - face.kept.begin()));
  }
  face.G.resize(r, r);
  Eigen::MatrixXd FPN(r, static_cast<Eigen::Index>(rest.size()));
  for (int p = 0; p < r; ++p) {
    for (int q = 0; q < r; ++q) face.G(p, q) = F(pivots[static_cast<std::size_t>(p)], pivots[static_cast<std::size_t>(q)]);
    for (std::size_t a = 0; a < rest.size(); ++a) FPN(p, static_cast<Eigen::Index>(a)) = F(pivots[static_cast<std::size_t>(p)], rest[a]);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(face.G);
  if (llt.info() != Eigen::Success) return false;
  // (s·F_PP)⁻¹(s·F_PN) = F_PP⁻¹F_PN; none when Fᵢ's support is all pivots (Eigen's solve would
  // index the empty right-hand side).
  face.R = rest.empty() ? Eigen::MatrixXd(r, 0) : Eigen::MatrixXd(-llt.solve(FPN));
  return true;
}

// The constraint i's face, if s·Fᵢ ⪰ 0 for s = +1 or −1; `entries` are Fᵢ's nonzeros.
std::optional<FaceReduction> face_of_constraint(const Problem& problem, int i, const std::vector<const Entry*>& entries) {
  // Necessary, and cheap: one sign on the diagonal, and off-diagonal entries only between
  // coordinates with a nonzero diagonal entry.
  double sign = 0;
  std::set<std::pair<int, int>> diagonal;  // (block, coordinate)
  for (const Entry* e : entries)
    if (e->row == e->col) {
      const double s = e->value > 0 ? 1.0 : -1.0;
      if (sign == 0) sign = s;
      if (s != sign) return std::nullopt;
      diagonal.emplace(e->block, e->row);
    }
  if (sign == 0) return std::nullopt;
  std::map<int, std::vector<const Entry*>> by_block;
  for (const Entry* e : entries) {
    if (e->row != e->col && (!diagonal.count({e->block, e->row}) || !diagonal.count({e->block, e->col})))
      return std::nullopt;
    by_block[e->block].push_back(e);
  }
  FaceReduction fr;
  fr.variable = i - 1;
  fr.sign = sign;
  const std::size_t nb = problem.blocks.size();
  fr.face_of_block.assign(nb, -1);
  std::vector<int>& face_index = fr.face_of_block;
  for (const auto& [block, in_block] : by_block) {
    FaceBlock face;
    face.block = block;
    const Block& b = problem.blocks[static_cast<std::size_t>(block)];
    if (b.kind == BlockKind::lp) analyse_lp_block(in_block, b.dim, sign, face);
    else if (!analyse_block(in_block, b.dim, sign, face)) return std::nullopt;
    fr.rank += static_cast<int>(face.pivots.size());
    face_index[static_cast<std::size_t>(block)] = static_cast<int>(fr.faces.size());
    fr.faces.push_back(std::move(face));
  }
  // Blocks: a block where Fᵢ is definite has Y = 0 there and leaves the problem.
  fr.block_map.assign(nb, -1);
  Problem& reduced = fr.reduced;
  for (std::size_t k = 0; k < nb; ++k) {
    Block b = problem.blocks[k];
    if (face_index[k] >= 0) {
      FaceBlock& face = fr.faces[static_cast<std::size_t>(face_index[k])];
      if (face.kept.empty()) continue;
      b.dim = static_cast<int>(face.kept.size());
      face.reduced_block = static_cast<int>(reduced.blocks.size());
    }
    fr.block_map[k] = static_cast<int>(reduced.blocks.size());
    reduced.blocks.push_back(b);
  }
  if (reduced.blocks.empty()) return std::nullopt;
  const int m = problem.num_variables;
  reduced.num_variables = m - 1;
  reduced.c.resize(m - 1);
  for (int j = 0, k = 0; j < m; ++j)
    if (j != i - 1) reduced.c[k++] = problem.c[j];
  // F̂ⱼ = Vᵀ Fⱼ V in the blocks Fᵢ touches: with V = [R; I], an entry within N is kept, one that
  // couples a pivot p with a kept coordinate b spreads along p's row of R, and one between two
  // pivots along the product of their rows.  Accumulated with the magnitudes that went in.
  std::map<std::tuple<int, int, int, int>, std::pair<double, double>> sums;  // (matrix, block, row, col)
  auto add = [&](int matrix, int block, int row, int col, double value) {
    if (row > col) std::swap(row, col);
    auto& [sum, magnitude] = sums[{matrix, block, row, col}];
    sum += value;
    magnitude += std::fabs(value);
  };
  // Per touched block: a kept coordinate's reduced index (≥ 0) or −1 − its pivot's index.
  std::vector<std::vector<int>> where(fr.faces.size());
  for (std::size_t f = 0; f < fr.faces.size(); ++f) {
    const FaceBlock& face = fr.faces[f];
    where[f].assign(static_cast<std::size_t>(problem.blocks[static_cast<std::size_t>(face.block)].dim), 0);
    for (std::size_t a = 0; a < face.kept.size(); ++a) where[f][static_cast<std::size_t>(face.kept[a])] = static_cast<int>(a);
    for (std::size_t p = 0; p < face.pivots.size(); ++p)
      where[f][static_cast<std::size_t>(face.pivots[p])] = -1 - static_cast<int>(p);
  }
  // The accumulation's cost first (kMaxReductionWork).
  double work = 0;
  for (const Entry& e : problem.entries) {
    const auto k = static_cast<std::size_t>(e.block);
    if (e.value == 0.0 || e.matrix == i || face_index[k] < 0) continue;
    const auto f = static_cast<std::size_t>(face_index[k]);
    const double nc = static_cast<double>(fr.faces[f].coupled.size());
    const int wr = where[f][static_cast<std::size_t>(e.row)], wc = where[f][static_cast<std::size_t>(e.col)];
    work += (wr >= 0 && wc >= 0) ? 1.0 : (wr < 0 && wc < 0) ? nc * (nc + 1) / 2 : nc;
  }
  if (work > kMaxReductionWork) return std::nullopt;
  std::vector<int> reduced_count(static_cast<std::size_t>(m) + 1, 0), original_count(static_cast<std::size_t>(m) + 1, 0);
  for (const Entry& e : problem.entries) {
    if (e.value == 0.0) continue;
    ++original_count[static_cast<std::size_t>(e.matrix)];
    if (e.matrix == i) continue;
    const int matrix = e.matrix > i ? e.matrix - 1 : e.matrix;
    const auto k = static_cast<std::size_t>(e.block);
    const int block = fr.block_map[k];
    if (face_index[k] < 0) {
      reduced.entries.push_back({matrix, block, e.row, e.col, e.value});
      continue;
    }
    if (block < 0) continue;  // Y's block is 0: nothing of Fⱼ there is seen
    const auto f = static_cast<std::size_t>(face_index[k]);
    const FaceBlock& face = fr.faces[f];
    const int wr = where[f][static_cast<std::size_t>(e.row)], wc = where[f][static_cast<std::size_t>(e.col)];
    const auto nc = static_cast<Eigen::Index>(face.coupled.size());
    if (wr >= 0 && wc >= 0) {
      add(matrix, block, wr, wc, e.value);
    } else if (wr < 0 && wc < 0) {
      const int p1 = -1 - wr, p2 = -1 - wc;
      for (Eigen::Index a = 0; a < nc; ++a)
        for (Eigen::Index b = 0; b < nc; ++b) {
          const int x = face.coupled[static_cast<std::size_t>(a)], y = face.coupled[static_cast<std::size_t>(b)];
          if (x > y) continue;
          const double v = p1 == p2 ? face.R(p1, a) * e.value * face.R(p1, b)
                                    : e.value * (face.R(p1, a) * face.R(p2, b) + face.R(p2, a) * face.R(p1, b));
          add(matrix, block, x, y, v);
        }
    } else {
      const int p = wr < 0 ? -1 - wr : -1 - wc, kept = wr < 0 ? wc : wr;
      for (Eigen::Index a = 0; a < nc; ++a) {
        const int x = face.coupled[static_cast<std::size_t>(a)];
        add(matrix, block, x, kept, (x == kept ? 2.0 : 1.0) * face.R(p, a) * e.value);
      }
    }
  }
  for (const auto& [key, sum] : sums) {
    const auto [matrix, block, row, col] = key;
    if (sum.first != 0.0 && std::fabs(sum.first) > kCancellation * sum.second)
      reduced.entries.push_back({matrix, block, row, col, sum.first});
  }
  for (const Entry& e : reduced.entries) ++reduced_count[static_cast<std::size_t>(e.matrix)];
  // A constraint left without data (⟨Fⱼ, Y⟩ = 0 on the whole face) would be a zero row of the
  // Schur complement: not reduced then (the solve copes with the original).
  for (int j = 1; j <= m; ++j)
    if (j != i && original_count[static_cast<std::size_t>(j)] > 0 && reduced_count[static_cast<std::size_t>(j > i ? j - 1 : j)] == 0)
      return std::nullopt;
  return fr;
}

// ⟨Fⱼ, Y⟩ for j = 0..m.
Eigen::VectorXd inner_products(const Problem& problem, const std::vector<Eigen::MatrixXd>& Y) {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(problem.num_variables + 1);
  for (const Entry& e : problem.entries)
    out[e.matrix] += (e.row == e.col ? 1.0 : 2.0) * e.value * Y[static_cast<std::size_t>(e.block)](e.row, e.col);
  return out;
}

// Vᵀ M V for a block's dense M (original coordinates): the reduced block's view of M.
Eigen::MatrixXd project(const FaceBlock& face, const Eigen::MatrixXd& M) {
  const auto n = static_cast<Eigen::Index>(face.kept.size()), r = static_cast<Eigen::Index>(face.pivots.size());
  Eigen::MatrixXd out(n, n), MPN(r, n), MPP(r, r);
  for (Eigen::Index b = 0; b < n; ++b) {
    for (Eigen::Index a = 0; a < n; ++a) out(a, b) = M(face.kept[static_cast<std::size_t>(a)], face.kept[static_cast<std::size_t>(b)]);
    for (Eigen::Index p = 0; p < r; ++p) MPN(p, b) = M(face.pivots[static_cast<std::size_t>(p)], face.kept[static_cast<std::size_t>(b)]);
  }
  for (Eigen::Index q = 0; q < r; ++q)
    for (Eigen::Index p = 0; p < r; ++p) MPP(p, q) = M(face.pivots[static_cast<std::size_t>(p)], face.pivots[static_cast<std::size_t>(q)]);
  if (face.coupled.empty()) return out;
  const Eigen::MatrixXd RtMPN = face.R.transpose() * MPN;             // coupled × N
  const Eigen::MatrixXd RtMPPR = face.R.transpose() * MPP * face.R;   // coupled × coupled
  for (std::size_t a = 0; a < face.coupled.size(); ++a) {
    const auto x = face.coupled[a];
    out.row(x) += RtMPN.row(static_cast<Eigen::Index>(a));
    out.col(x) += RtMPN.row(static_cast<Eigen::Index>(a)).transpose();
    for (std::size_t b = 0; b < face.coupled.size(); ++b)
      out(x, face.coupled[b]) += RtMPPR(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  }
  return out;
}

// V Ŷ Vᵀ per block of the original problem (Y = 0 on a removed block); empty when `reduced`
// does not have the reduced problem's blocks (a solution part that was not set).
std::vector<Eigen::MatrixXd> lift_dual(const Problem& original, const FaceReduction& fr, const std::vector<Eigen::MatrixXd>& reduced) {
  if (reduced.size() != fr.reduced.blocks.size()) return {};
  const std::size_t nb = original.blocks.size();
  std::vector<Eigen::MatrixXd> out(nb);
  const std::vector<int>& face_index = fr.face_of_block;
  for (std::size_t k = 0; k < nb; ++k) {
    if (face_index[k] < 0) {
      out[k] = reduced[static_cast<std::size_t>(fr.block_map[k])];
      continue;
    }
    const FaceBlock& face = fr.faces[static_cast<std::size_t>(face_index[k])];
    const int n = original.blocks[k].dim;
    out[k] = Eigen::MatrixXd::Zero(n, n);
    if (face.reduced_block < 0) continue;
    const Eigen::MatrixXd& Yh = reduced[static_cast<std::size_t>(face.reduced_block)];
    if (face.lp) {  // diagonal: the kept coordinates' entries, 0 on the pivots
      for (std::size_t a = 0; a < face.kept.size(); ++a)
        out[k](face.kept[a], face.kept[a]) = Yh(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(a));
      continue;
    }
    const auto nk = static_cast<Eigen::Index>(face.kept.size()), r = static_cast<Eigen::Index>(face.pivots.size());
    Eigen::MatrixXd coupled_rows(static_cast<Eigen::Index>(face.coupled.size()), nk);
    for (std::size_t a = 0; a < face.coupled.size(); ++a) coupled_rows.row(static_cast<Eigen::Index>(a)) = Yh.row(face.coupled[a]);
    const Eigen::MatrixXd YPN = face.R * coupled_rows;  // r × N
    Eigen::MatrixXd YPN_coupled(r, static_cast<Eigen::Index>(face.coupled.size()));
    for (std::size_t a = 0; a < face.coupled.size(); ++a) YPN_coupled.col(static_cast<Eigen::Index>(a)) = YPN.col(face.coupled[a]);
    const Eigen::MatrixXd YPP = YPN_coupled * face.R.transpose();
    for (Eigen::Index b = 0; b < nk; ++b) {
      const int u = face.kept[static_cast<std::size_t>(b)];
      for (Eigen::Index a = 0; a < nk; ++a) out[k](face.kept[static_cast<std::size_t>(a)], u) = Yh(a, b);
      for (Eigen::Index p = 0; p < r; ++p) {
        const int w = face.pivots[static_cast<std::size_t>(p)];
        out[k](w, u) = out[k](u, w) = YPN(p, b);
      }
    }
    for (Eigen::Index q = 0; q < r; ++q)
      for (Eigen::Index p = 0; p < r; ++p)
        out[k](face.pivots[static_cast<std::size_t>(p)], face.pivots[static_cast<std::size_t>(q)]) = YPP(p, q);
  }
  return out;
}

}  // namespace

std::optional<FaceReduction> find_face_reduction(const Problem& problem) {
  const int m = problem.num_variables;
  std::vector<std::vector<const Entry*>> of_matrix(static_cast<std::size_t>(m) + 1);
  for (const Entry& e : problem.entries)
    if (e.value != 0.0) of_matrix[static_cast<std::size_t>(e.matrix)].push_back(&e);
  for (int i = 1; i <= m; ++i) {
    if (problem.c[i - 1] != 0.0 || of_matrix[static_cast<std::size_t>(i)].empty()) continue;
    if (auto fr = face_of_constraint(problem, i, of_matrix[static_cast<std::size_t>(i)])) return fr;
  }
  return std::nullopt;
}

Result lift_result(const Problem& original, const FaceReduction& fr, const Result& reduced) {
  const int m = original.num_variables;
  const int i = fr.variable + 1;
  const std::size_t nb = original.blocks.size();
  const Solution& rs = reduced.solution;
  Result out;
  out.info = reduced.info;
  Solution& s = out.solution;
  s.x = Eigen::VectorXd::Zero(m);
  for (int j = 0, k = 0; j < m; ++j)
    if (j != fr.variable) s.x[j] = rs.x.size() == m - 1 ? rs.x[k++] : 0.0;
  // A solution part the reduced result lacks is taken as zero (the solver fills them all).
  const std::size_t nr = fr.reduced.blocks.size();
  std::vector<Eigen::MatrixXd> zeros;
  if (rs.Z.size() != nr || rs.Y.size() != nr)
    for (const Block& b : fr.reduced.blocks) zeros.push_back(Eigen::MatrixXd::Zero(b.dim, b.dim));
  const std::vector<Eigen::MatrixXd>& rz = rs.Z.size() == nr ? rs.Z : zeros;
  s.Y = lift_dual(original, fr, rs.Y.size() == nr ? rs.Y : zeros);
  // Z: Z₀ = Σ_{j≠i} xⱼFⱼ − F₀ on the touched blocks, then xᵢ.  In the basis T = [V, E] (E: the
  // unit vectors of P), Tᵀ Z T = [[Ẑ, B], [Bᵀ, C₀ + xᵢ·F_PP]] with B = Vᵀ Z₀ E and C₀ = Z₀_PP,
  // once Z's N×N part is moved to make Vᵀ Z V = Ẑ (T⁻¹ maps u to (u_N, u_P − R u_N), so that
  // move is T⁻ᵀ diag(Ẑ − VᵀZ₀V, 0) T⁻¹, Ẑ − VᵀZ₀V placed on N×N).  With Ẑ ≻ 0 (an interior
  // iterate), Z ⪰ 0 exactly when s·xᵢ·G ⪰ H = BᵀẐ⁻¹B − C₀ (G = s·F_PP ≻ 0), i.e. when
  // s·xᵢ ≥ t = λmax(L_G⁻¹ H L_G⁻ᵀ) over the blocks.  An LP block is diagonal: B = 0, and there
  // t = max over its pivots of −Z₀ₚₚ/gₚ, dense work none.
  const std::vector<int>& face_index = fr.face_of_block;
  std::vector<Eigen::MatrixXd> Z0(nb), Fi(nb);  // dense, on the touched PSD blocks
  std::vector<Eigen::VectorXd> z0_lp(nb), fi_lp(nb);  // diagonals, on the touched LP blocks
  for (const FaceBlock& face : fr.faces) {
    const auto k = static_cast<std::size_t>(face.block);
    const int n = original.blocks[k].dim;
    if (face.lp) {
      z0_lp[k] = fi_lp[k] = Eigen::VectorXd::Zero(n);
    } else {
      Z0[k] = Fi[k] = Eigen::MatrixXd::Zero(n, n);
    }
  }
  for (const Entry& e : original.entries) {
    const auto k = static_cast<std::size_t>(e.block);
    if (face_index[k] < 0) continue;
    const double coefficient = e.matrix == i ? 1.0 : e.matrix == 0 ? -1.0 : s.x[e.matrix - 1];
    if (fr.faces[static_cast<std::size_t>(face_index[k])].lp) {
      (e.matrix == i ? fi_lp[k] : z0_lp[k])[e.row] += coefficient * e.value;
      continue;
    }
    Eigen::MatrixXd& target = e.matrix == i ? Fi[k] : Z0[k];
    target(e.row, e.col) += coefficient * e.value;
    if (e.row != e.col) target(e.col, e.row) += coefficient * e.value;
  }
  // Per touched PSD block: B, C₀ and L_G, once; the LP blocks' bound on t.
  struct Lift {
    const FaceBlock* face;
    Eigen::MatrixXd B, C0, LG;
    const Eigen::MatrixXd* Zh = nullptr;  // Ẑ, when the block stays
  };
  std::vector<Lift> lifts;
  double t_lp = 0;
  for (const FaceBlock& face : fr.faces) {
    const auto k = static_cast<std::size_t>(face.block);
    if (face.lp) {
      for (std::size_t p = 0; p < face.pivots.size(); ++p)
        t_lp = std::max(t_lp, -z0_lp[k][face.pivots[p]] / face.g[static_cast<Eigen::Index>(p)]);
      continue;
    }
    const Eigen::MatrixXd& z0 = Z0[k];
    const auto r = static_cast<Eigen::Index>(face.pivots.size()), nk = static_cast<Eigen::Index>(face.kept.size());
    Lift lift{&face, Eigen::MatrixXd(nk, r), Eigen::MatrixXd(r, r), Eigen::LLT<Eigen::MatrixXd>(face.G).matrixL()};
    for (Eigen::Index q = 0; q < r; ++q) {
      const int pq = face.pivots[static_cast<std::size_t>(q)];
      for (Eigen::Index p = 0; p < r; ++p) lift.C0(p, q) = z0(face.pivots[static_cast<std::size_t>(p)], pq);
      for (Eigen::Index a = 0; a < nk; ++a) lift.B(a, q) = z0(face.kept[static_cast<std::size_t>(a)], pq);
    }
    if (!face.coupled.empty()) {
      const Eigen::MatrixXd RtC0 = face.R.transpose() * lift.C0;
      for (std::size_t a = 0; a < face.coupled.size(); ++a) lift.B.row(face.coupled[a]) += RtC0.row(static_cast<Eigen::Index>(a));
    }
    if (face.reduced_block >= 0) lift.Zh = &rz[static_cast<std::size_t>(face.reduced_block)];
    lifts.push_back(std::move(lift));
  }
  // s·xᵢ = t(δ): the LP bound and, over the PSD blocks, λmax(L_G⁻¹ H L_G⁻ᵀ) with H = Bᵀ(Ẑ + δI)⁻¹B
  // − C₀.  Then Tᵀ(Z + Δ)T ⪰ 0 for a Δ of size δ, so Z misses PSD by O(δ).  δ = 0 gives the
  // least xᵢ for Ẑ itself, but Ẑ near the optimum is nearly singular and that xᵢ large (gpp100:
  // 2.3e6, where λmin(Z) can only be resolved to ε‖Z‖ ≈ 1.5e-8); a larger δ trades a smaller xᵢ
  // for O(δ).  NaN when Ẑ + δI is not numerically positive definite.
  auto t_for = [&](double delta) {
    double t = t_lp;
    for (const Lift& lift : lifts) {
      Eigen::MatrixXd H = -lift.C0;
      if (lift.Zh) {
        const auto nk = lift.Zh->rows();
        const Eigen::LLT<Eigen::MatrixXd> llt(*lift.Zh + delta * Eigen::MatrixXd::Identity(nk, nk));
        if (llt.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
        H += lift.B.transpose() * llt.solve(lift.B);
      }
      const auto lg = lift.LG.triangularView<Eigen::Lower>();
      const Eigen::MatrixXd K = lg.solve(lg.solve(H).transpose().eval());
      const auto r = K.rows();
      if (r > 0) t = std::max(t, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (K + K.transpose()), Eigen::EigenvaluesOnly).eigenvalues()[r - 1]);
    }
    return t;
  };
  // δ by decades from 10⁻²(1 + max |F₀|) (DIMACS error 4's scale) down, chosen to balance the two
  // ways Z misses PSD: by O(δ) (about δ/2 on gpp100) and by the rounding of a Z with a large xᵢ,
  // about ε‖Z‖ ≥ ε·|xᵢ|·‖Fᵢ‖ (gpp100: δ = 0 gives xᵢ = 2.3e6 and λmin(Z) = −1.5e-8, δ = 1e-9
  // gives 1.0e5 and −4.8e-10, δ = 1e-8 1.1e4 and −4.9e-9).  The δ with the least
  // δ + ε·|t|·‖Fᵢ‖.  (Where the original optimum is not attained t grows like 1/δ, and the
  // balance leaves Z short of PSD by about √(ε·|t|δ·‖Fᵢ‖), whatever the tolerance.)
  double f0_norm = 0;
  for (const Entry& e : original.entries)
    if (e.matrix == 0) f0_norm = std::max(f0_norm, std::fabs(e.value));
  double fi_norm = 0;
  for (const Lift& lift : lifts) fi_norm = std::max(fi_norm, Fi[static_cast<std::size_t>(lift.face->block)].norm());
  const bool any_zh = std::any_of(lifts.begin(), lifts.end(), [](const Lift& lift) { return lift.Zh != nullptr; });
  double t = t_for(0.0);
  if (any_zh) {
    double best_score = std::numeric_limits<double>::infinity();
    for (double delta = 1e-2 * (1 + f0_norm); delta >= 1e-16 * (1 + f0_norm); delta *= 0.1)
      if (const double candidate = t_for(delta); std::isfinite(candidate)) {
        const double score = delta + std::numeric_limits<double>::epsilon() * std::fabs(candidate) * fi_norm;
        if (score < best_score) best_score = score, t = candidate;
      }
  }
  if (!std::isfinite(t)) t = t_lp;
  s.x[fr.variable] = fr.sign * t;
  // Z for that xᵢ: on the touched blocks Z₀ + xᵢFᵢ, with its N×N part moved to make Vᵀ Z V = Ẑ.
  s.Z.assign(nb, Eigen::MatrixXd());
  for (std::size_t k = 0; k < nb; ++k) {
    const int n = original.blocks[k].dim;
    if (face_index[k] < 0) {
      s.Z[k] = rz[static_cast<std::size_t>(fr.block_map[k])];
      continue;
    }
    const FaceBlock& face = fr.faces[static_cast<std::size_t>(face_index[k])];
    if (face.lp) {
      Eigen::VectorXd d = z0_lp[k] + s.x[fr.variable] * fi_lp[k];
      if (face.reduced_block >= 0)
        for (std::size_t a = 0; a < face.kept.size(); ++a)
          d[face.kept[a]] = rz[static_cast<std::size_t>(face.reduced_block)](static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(a));
      s.Z[k] = Eigen::MatrixXd::Zero(n, n);
      s.Z[k].diagonal() = d;
      continue;
    }
    Eigen::MatrixXd z = Z0[k] + s.x[fr.variable] * Fi[k];
    if (face.reduced_block >= 0) {
      const Eigen::MatrixXd move = rz[static_cast<std::size_t>(face.reduced_block)] - project(face, Z0[k]);
      for (std::size_t b = 0; b < face.kept.size(); ++b)
        for (std::size_t a = 0; a < face.kept.size(); ++a)
          z(face.kept[a], face.kept[b]) += move(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
    }
    s.Z[k] = std::move(z);
  }
  // The certificate of primal infeasibility, lifted like Y: ⟨Fᵢ, V Ŷ Vᵀ⟩ = 0, the rest as before.
  if (rs.primal_infeasibility_certificate.size() == fr.reduced.blocks.size()) {
    s.primal_infeasibility_certificate = lift_dual(original, fr, rs.primal_infeasibility_certificate);
    const Eigen::VectorXd products = inner_products(original, s.primal_infeasibility_certificate);
    s.certificate_residual = products[0] > 0 ? products.tail(m).norm() / products[0] : std::numeric_limits<double>::infinity();
  }
  out.info.dimacs = dimacs_errors(original, s.x, s.Z, s.Y);
  out.info.primal_objective = m > 0 ? original.c.dot(s.x) : 0.0;
  out.info.dual_objective = inner_products(original, s.Y)[0];
  return out;
}

}  // namespace trailercert::sdp::detail
