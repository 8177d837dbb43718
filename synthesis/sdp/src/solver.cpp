// The interior-point method: homogeneous self-dual embedding, Nesterov–Todd scaling, Mehrotra
// predictor–corrector.  docs/sdp.md derives every formula used here; the notation follows it:
//   primal slack Z = A*(x) − F₀τ,  dual Y,  A(Y)ᵢ = ⟨Fᵢ, Y⟩,  A*(x) = Σ xᵢFᵢ,
//   residuals rp = A(Y) − cτ,  rd = A*(x) − F₀τ − Z,  rg = ⟨F₀,Y⟩ − cᵀx − κ.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>

#include "block_kernels.hpp"
#include "block_terms.hpp"
#include "dense_lapack.hpp"
#include "entry_order.hpp"
#ifndef TRAILERCERT_SDP_EXTENDED
#include "facial_reduction.hpp"  // the double build's solve() only
#endif
#include "iterate.hpp"
#include "schur.hpp"
#include "small_dense.hpp"
#include "trailercert/sdp.hpp"

namespace trailercert::sdp {

using detail::Mat;
using detail::Real;
using detail::Vec;

#ifndef TRAILERCERT_SDP_EXTENDED  // the public API's own functions, once

std::string to_string(Status status) {
  switch (status) {
    case Status::solved: return "solved";
    case Status::solved_inaccurate: return "solved-inaccurate";
    case Status::primal_infeasible: return "primal-infeasible";
    case Status::dual_infeasible: return "dual-infeasible";
    case Status::max_iterations: return "max-iterations";
    case Status::time_limit: return "time-limit";
    case Status::numerical_error: return "numerical-error";
  }
  return "unknown";
}

bool Settings::IsValid(std::string* reason) const {
  auto fail = [&](const std::string& why) {
    if (reason) *reason = why;
    return false;
  };
  auto num = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  if (!(tolerance > 0 && tolerance < 1)) return fail("tolerance = " + num(tolerance) + " must be in (0, 1)");
  if (!(inaccurate_tolerance >= tolerance && inaccurate_tolerance < 1))
    return fail("inaccurate_tolerance = " + num(inaccurate_tolerance) + " must be in [tolerance, 1)");
  if (!(infeasibility_tolerance > 0 && infeasibility_tolerance < 1))
    return fail("infeasibility_tolerance = " + num(infeasibility_tolerance) + " must be in (0, 1)");
  if (max_iterations < 1) return fail("max_iterations = " + std::to_string(max_iterations) + " must be >= 1");
  if (!(time_limit_seconds >= 0) || !std::isfinite(time_limit_seconds))
    return fail("time_limit_seconds = " + num(time_limit_seconds) + " must be finite and >= 0 (0: none)");
  if (!(step_fraction > 0.5 && step_fraction < 1))
    return fail("step_fraction = " + num(step_fraction) + " must be in (0.5, 1)");
  if (!(short_step_fraction > 0.5 && short_step_fraction < 1))
    return fail("short_step_fraction = " + num(short_step_fraction) + " must be in (0.5, 1)");
  if (!(end_game_tolerance >= 0 && end_game_tolerance < 1))
    return fail("end_game_tolerance = " + num(end_game_tolerance) + " must be in [0, 1)");
  if (!(sparse_density_threshold >= 0 && sparse_density_threshold <= 1))
    return fail("sparse_density_threshold = " + num(sparse_density_threshold) + " must be in [0, 1]");
  if (hkm_order < 0) return fail("hkm_order = " + std::to_string(hkm_order) + " must be >= 0 (0: none)");
  if (precision != Precision::automatic && precision != Precision::standard && precision != Precision::extended)
    return fail("precision = " + std::to_string(static_cast<int>(precision)) + " must be automatic, standard or extended");
  if (!(extended_max_work >= 0) || !std::isfinite(extended_max_work))
    return fail("extended_max_work = " + num(extended_max_work) + " must be finite and >= 0");
  if (verbosity < 0) return fail("verbosity = " + std::to_string(verbosity) + " must be >= 0");
  return true;
}

std::string Info::FullReport() const {
  std::ostringstream s;
  s << std::setprecision(10);
  s << "trailercert sdp: " << to_string(status) << " (" << message << ")\n"
    << "  primal objective  " << primal_objective << "\n"
    << "  dual objective    " << dual_objective << "\n"
    << std::setprecision(3) << std::scientific << "  DIMACS errors     ";
  for (double e : dimacs) s << ' ' << e;
  s << std::defaultfloat << std::setprecision(4) << "\n  iterations        " << iterations << "\n"
    << "  seconds           " << seconds << " (Schur " << schur_seconds << ", factor " << factor_seconds
    << ", steps " << step_seconds << ")\n"
    << "  Schur complement  " << (sparse_schur ? "sparse (CHOLMOD)" : "dense (Cholesky)") << "\n"
    << "  precision         " << (extended_precision ? "extended (long double)" : "double") << "\n";
  if (facial_reductions > 0) s << "  facial reduction  " << facial_reductions << " constraint(s) removed\n";
  return s.str();
}
#endif

namespace {

// dimacs_errors without the checks of its arguments, for a problem that solve() has validated
// and an iterate of the problem's shape (validating again costs a sort of every entry).
std::array<Real, 6> dimacs_errors_of_valid(const Problem& problem, const Vec& x, const std::vector<Mat>& Z,
                                             const std::vector<Mat>& Y) {
  const int m = problem.num_variables;
  const std::size_t nb = problem.blocks.size();
  const Real c_norm = m > 0 ? problem.c.lpNorm<Eigen::Infinity>() : 0.0;
  Real f0_norm = 0;
  Vec ay = -problem.c;
  std::vector<Mat> rd(nb);
  for (std::size_t k = 0; k < nb; ++k) rd[k] = -Z[k];
  Real f0y = 0;
  for (const Entry& e : problem.entries) {
    const auto k = static_cast<std::size_t>(e.block);
    const Real yv = (e.row == e.col ? 1.0 : 2.0) * e.value * Y[k](e.row, e.col);
    const Real coeff = e.matrix == 0 ? -1.0 : x[e.matrix - 1];
    rd[k](e.row, e.col) += coeff * e.value;
    if (e.row != e.col) rd[k](e.col, e.row) += coeff * e.value;
    if (e.matrix == 0) {
      f0y += yv;
      f0_norm = std::max<Real>(f0_norm, std::fabs(e.value));
    } else {
      ay[e.matrix - 1] += yv;
    }
  }
  Real rd2 = 0, yz = 0, ymin = 0, zmin = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    rd2 += rd[k].squaredNorm();
    yz += (Y[k].array() * Z[k].array()).sum();
    const bool lp = problem.blocks[k].kind == BlockKind::lp;
    auto lmin = [lp](const Mat& M) {
      // An LP block is diagonal: its eigenvalues are its entries (no n×n eigensolve, and no
      // LAPACK for a problem that otherwise never calls it: may_use_system_libraries).
      if (lp) return M.rows() > 0 ? M.diagonal().minCoeff() : Real(0);
      const Mat symmetric = 0.5 * (M + M.transpose());
      // Large blocks by LAPACK: Eigen's tridiagonalization of Y and Z was 4 % of the samples
      // (perf) of a solve with one 500×500 block, a max-cut problem.
      if (Vec values; symmetric.rows() >= detail::kLapackOrder && detail::symmetric_eigenvalues(symmetric, values))
        return values[0];
      Eigen::SelfAdjointEigenSolver<Mat> es(symmetric, Eigen::EigenvaluesOnly);
      return es.eigenvalues()[0];
    };
    ymin = std::min(ymin, lmin(Y[k]));
    zmin = std::min(zmin, lmin(Z[k]));
  }
  const Real cx = m > 0 ? problem.c.dot(x) : 0.0;
  const Real denom = 1 + std::fabs(cx) + std::fabs(f0y);
  return {ay.norm() / (1 + c_norm), std::max<Real>(0.0, -ymin) / (1 + c_norm) + 0.0, std::sqrt(rd2) / (1 + f0_norm),
          std::max<Real>(0.0, -zmin) / (1 + f0_norm) + 0.0, (cx - f0y) / denom, yz / denom};
}

// The DIMACS errors of a result's (double) solution: in the double build exactly as above; the
// extended build evaluates the rounded solution in extended precision (so its errors are those of
// what is returned, not of the iterate before rounding).
std::array<double, 6> dimacs_of_result(const Problem& problem, const Solution& sol) {
#ifndef TRAILERCERT_SDP_EXTENDED
  const std::array<Real, 6> e = dimacs_errors_of_valid(problem, sol.x, sol.Z, sol.Y);  // solve() validated the problem
#else
  std::vector<Mat> Z, Y;
  for (const auto& z : sol.Z) Z.push_back(z.cast<Real>());
  for (const auto& y : sol.Y) Y.push_back(y.cast<Real>());
  const std::array<Real, 6> e = dimacs_errors_of_valid(problem, sol.x.cast<Real>(), Z, Y);
#endif
  std::array<double, 6> out;
  for (std::size_t i = 0; i < 6; ++i) out[i] = static_cast<double>(e[i]);
  return out;
}

// The largest of the six errors; a non-finite one counts as ∞ (std::max would skip a NaN, and
// a NaN error would then pass for a met tolerance).
double largest_error(const std::array<double, 6>& dimacs) {
  double w = 0;
  for (double e : dimacs) w = std::isfinite(e) ? std::max(w, std::fabs(e)) : std::numeric_limits<double>::infinity();
  return w;
}

// The status of a run that stopped with `status`, judged by the largest error of what it returns:
// a best iterate that meets the tolerance after all (e.g. at the iteration limit) is solved, a
// "solved" or "solved-inaccurate" one that misses its tolerance is not (the table in docs/sdp.md).
Status judged_by_errors(Status status, double worst, const Settings& settings) {
  if (status == Status::primal_infeasible || status == Status::dual_infeasible) return status;
  if (worst <= settings.tolerance) return Status::solved;
  if (worst <= settings.inaccurate_tolerance) return Status::solved_inaccurate;
  return status == Status::solved || status == Status::solved_inaccurate ? Status::numerical_error : status;
}

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

}  // namespace

// The interior-point method itself, in this build's precision namespace (real.hpp): compiled
// twice, its two copies must differ in name, not only in linkage, for the code layout of
// trailercert-sdp (tools/trailercert-sdp/order_sections.py places sections by name).
namespace detail {
inline namespace TRAILERCERT_SDP_PRECISION {
namespace {

// The pattern of the Schur complement M, its pairs (i ≤ j) that may be nonzero, where it is
// sparse enough for CHOLMOD.  `groups`: the variables (F₀ left out) of each PSD block and of
// each LP entry; M(i, j) may be nonzero where i and j share a group.  None when M has
// `dense_enough` distinct pairs: decided by a group's size alone where one has that many, before
// any pair is listed (theta2's one block would list and sort 124 000 pairs, 2 MiB, to learn what
// its size says), and with the list's repeats removed whenever it grows past twice that, so
// that it never holds much more.  dense_enough = ∞: the pattern whatever its density.  Sorts
// each group and removes its repeats.  Solver::setup's choice, and may_choose_sparse_schur's.
std::optional<std::vector<std::pair<int, int>>> sparse_schur_pattern(std::vector<std::vector<int>>& groups,
                                                                      double dense_enough) {
  for (auto& group : groups) {
    std::sort(group.begin(), group.end());
    group.erase(std::unique(group.begin(), group.end()), group.end());
    if (0.5 * double(group.size()) * double(group.size() + 1) >= dense_enough) return std::nullopt;
  }
  std::vector<std::pair<int, int>> pattern;
  auto distinct = [&] {
    std::sort(pattern.begin(), pattern.end());
    pattern.erase(std::unique(pattern.begin(), pattern.end()), pattern.end());
    return double(pattern.size()) < dense_enough;
  };
  for (const auto& group : groups) {
    for (std::size_t a = 0; a < group.size(); ++a)
      for (std::size_t c = a; c < group.size(); ++c) pattern.emplace_back(group[a], group[c]);
    if (double(pattern.size()) >= 2 * dense_enough && !distinct()) return std::nullopt;
  }
  if (!distinct()) return std::nullopt;
  return pattern;
}

// A PSD block's terms (BlockTerms) and its share of the iteration.
struct PsdBlock : BlockTerms {
  Mat F0;  // F₀ on this block, dense (fixed)
  Mat Y, Z, Ly, Lz, R, W, rd, rdt, F0t, Qz, Qt, dYt, dZt, dY, dZ, G, work;
  Mat saved_dY, saved_dZ;  // a direction kept while another is tried
  Mat sum_dY, sum_dZ;  // the end game's refined direction, summed (refine_in_end_game)
  Vec lambda;
  // The HKM direction (Settings::hkm_order): Z⁻¹, and n×n scratch for 𝓛 (hkm_operator).  Such a
  // block has no R, W and Λ; its "scaled" dZ̃, Rᵀrd R, RᵀQR are 𝓛(dZ), 𝓛(rd), 𝓛(Q), and G holds
  // the right-hand side H of dY = H − 𝓛(dZ) in the original space.
  bool hkm = false;
  bool spread_unknown = false;  // no NT iterate before: Λ is not the previous one's (scaling)
  Mat Zinv, hkm_work;
};

// 𝓛(X) = ½(Z⁻¹ X Y + Y X Z⁻¹), the HKM direction's counterpart of NT's W X W: the linearized
// complementarity Y Z + dY Z + Y dZ = σμI − dYₐ dZₐ, multiplied by Z⁻¹ on the right and
// symmetrized, is dY + 𝓛(dZ) = σμZ⁻¹ − Y − sym(dYₐ dZₐ Z⁻¹).  X symmetric; out (not X) exactly symmetric.
// out = sym(A B C) for n×n A, B, C (BLAS for large blocks, block_kernels.hpp); A B in scratch.
void symmetric_triple_product(const Mat& a, const Mat& b, const Mat& c, Mat& scratch, Mat& out) {
  scratch.resize(a.rows(), b.cols());
  out.resize(a.rows(), c.cols());
  product<Eigen::Dynamic, false, false>(a, b, scratch);
  product<Eigen::Dynamic, false, false>(scratch, c, out);
  symmetrize_in_place(out);
}
void hkm_operator(PsdBlock& b, const Mat& x, Mat& out) { symmetric_triple_product(b.Zinv, x, b.Y, b.hkm_work, out); }

// The LP block: row l of every Fᵢ that touches it.
struct LpBlock {
  int n = 0;
  std::vector<std::vector<std::pair<int, Real>>> rows;  // per index: (var ascending, value)
  std::vector<std::vector<int>> positions;
  Vec y, z, rd, dyt, dzt, dy, dz, g, r, lambda, yp, zp, corr, saved_dy, saved_dz, sum_dy, sum_dz;
};

// Largest α with L Lᵀ + α Δ ⪰ 0, from the eigenvalues of L⁻¹ Δ L⁻ᵀ (∞ when Δ ⪰ 0).  The
// Cholesky factor of the iterate itself is used, not the scaled point, so that the step is exact
// even when the scaling matrix is ill-conditioned.
Real max_step_psd(const Mat& L, const Mat& delta) {
  const Real lmin = with_size(L.rows(), [&](auto size) {
    constexpr int N = decltype(size)::value;
    using M = std::conditional_t<N == Eigen::Dynamic, Mat, Fixed<N>>;
    const auto l = view<N>(L);
    M half = l.template triangularView<Eigen::Lower>().solve(view<N>(delta));
    M work = l.template triangularView<Eigen::Lower>().solve(half.transpose());
    if constexpr (N == 1) {
      return work(0, 0);
    } else if constexpr (N == 2) {
      const Real a = work(0, 0), b = 0.5 * (work(1, 0) + work(0, 1)), d = work(1, 1);
      return 0.5 * (a + d) - std::sqrt(0.25 * (a - d) * (a - d) + b * b);
    } else if constexpr (N == Eigen::Dynamic) {
      Eigen::SelfAdjointEigenSolver<M> es(work, Eigen::EigenvaluesOnly);
      return es.eigenvalues()[0];
    } else {
      return detail::jacobi_min_eigenvalue<N>(0.5 * (work + work.transpose()));
    }
  });
  return lmin < 0 ? -1.0 / lmin : std::numeric_limits<Real>::infinity();
}

// λmin(L⁻¹ΔL⁻ᵀ) of a large block, estimated from below by Lanczos with full
// reorthogonalization on v ↦ L⁻¹ Δ L⁻ᵀ v (the matrix is never formed: four n² operations per
// step instead of the n³ of forming it and the ~9n³ of a full eigensolve).  The result is the
// smallest Ritz value θ minus its residual |βₖ sₖ|, which is below λmin once θ approximates it;
// the step is confirmed by Cholesky anyway, so a miss costs a shorter step, never a wrong one.
// Only λ below −1/cap matter (larger steps are never taken), which sets the accuracy needed.
Real lanczos_min_eigenvalue(const Mat& L, const Mat& delta, Real cap) {
  const Eigen::Index n = L.rows();
  const Eigen::Index kmax = std::min<Eigen::Index>(n, 80);
  Mat V(n, kmax + 1);
  Vec diag(kmax), sub(kmax), w(n), h(kmax);
  for (Eigen::Index i = 0; i < n; ++i) V(i, 0) = 1.0 + 0.5 * std::sin(1.0 + 7.0 * Real(i));  // deterministic
  V.col(0).normalize();
  const auto lower = L.triangularView<Eigen::Lower>();
  const Real relevant = 1.0 / cap;
  Eigen::SelfAdjointEigenSolver<Mat> ritz;
  for (Eigen::Index k = 0; k < kmax; ++k) {
    w = lower.transpose().solve(V.col(k));
    w = delta.selfadjointView<Eigen::Lower>() * w;
    lower.solveInPlace(w);
    diag[k] = V.col(k).dot(w);
    for (int pass = 0; pass < 2; ++pass) {  // classical Gram–Schmidt, twice is enough
      h.head(k + 1).noalias() = V.leftCols(k + 1).transpose() * w;
      w.noalias() -= V.leftCols(k + 1) * h.head(k + 1);
    }
    sub[k] = w.norm();
    const bool invariant = !(sub[k] > 1e-13 * kRoundingScale * std::max(std::fabs(diag[k]), relevant));
    const bool last = invariant || k + 1 == kmax;
    if (last || (k >= 9 && k % 5 == 4)) {
      ritz.computeFromTridiagonal(diag.head(k + 1), sub.head(k), Eigen::ComputeEigenvectors);
      const Real theta = ritz.eigenvalues()[0];
      const Real residual = invariant ? 0.0 : std::fabs(sub[k] * ritz.eigenvectors()(k, 0));
      // 1e-3: a step overestimated by 1 % would use up the whole fraction-to-boundary margin.
      if (last || residual <= 1e-3 * std::max(std::fabs(theta), relevant)) return theta - residual;
    }
    V.col(k + 1) = w / sub[k];
  }
  return 0.0;  // not reached
}

// Iterations without progress after which a solve stops (with the best iterate it has seen).
// 5: on the 28 benchmark files no solve that went on ever recovered after more than 2, and
// the stalled ones (qap6, control3–4, hinf) spent their last 8 iterations for nothing.
constexpr int kStallIterations = 5;

// The largest normalized error at which a direction that has lost its digits starts the end
// game (run()); above it, the iterate is too far from the optimum for a frozen τ.
constexpr Real kLostDirectionEndGame = 1e-3;

// The largest normalized error of the iterate recorded for a retry in extended precision
// (record_checkpoint, iterate.hpp): two decades above the 1e-7 where the double runs that need
// the retry lose their digits (hinf: the errors stall or grow from 1e-7 to 1e-8 on).  On SDPLIB's
// hinf problems the retry from there takes 30 % less time than from scratch; the errors it
// ends at differ as any rounding-level change makes them differ on these problems (docs/sdp.md).
constexpr Real kCheckpointError = 1e-5;

// Separate step lengths (Settings::separate_step_lengths) only when one side's step is at least
// this many times the other's.  Measured over the 28 benchmark files (OpenBLAS on two threads,
// docs/sdp.md): with any difference (ratio 1) gpp100 43 → 25 iterations, but arch0, control2,
// control4 and three hinf files took 1–14 more and most were slower per iteration; with 1.5
// gpp100 43 → 34, control4 31 → 27 (solved), mcp100 12 → 11, the rest as before or one or three
// more; with 2 only gpp100 changed (36).
constexpr Real kSeparateStepRatio = 1.5;

// The largest α ≤ cap with M + αΔ ⪰ 0, M = LLᵀ.  Most blocks do not limit the common step:
// one Cholesky factorization of M + cap·Δ shows that, and only a block that fails it needs
// λmin(L⁻¹ΔL⁻ᵀ) — exactly for blocks up to kLanczosSize, by Lanczos above.
// Above this size Lanczos (~160n² per step length) is cheaper than the exact eigenvalues (~4n³).
constexpr Eigen::Index kLanczosSize = 64;
Real psd_step(const Mat& M, const Mat& L, const Mat& delta, Real cap) {
  const Eigen::Index n = M.rows();
  if (n > kLanczosSize) {
    const Real lmin = lanczos_min_eigenvalue(L, delta, cap);
    return lmin < -1.0 / cap ? -1.0 / lmin : cap;
  }
  const bool inside = with_size(n, [&](auto size) {
    constexpr int N = decltype(size)::value;
    if constexpr (N == Eigen::Dynamic) {
      Eigen::LLT<Mat> llt(Mat(M + cap * delta));
      return llt.info() == Eigen::Success;
    } else {
      Fixed<N> factor;
      return detail::small_cholesky<N>(Fixed<N>(view<N>(M) + cap * view<N>(delta)), factor);
    }
  });
  return inside ? cap : std::min(cap, max_step_psd(L, delta));
}

Real max_step_lp(const Vec& v, const Vec& dv) {
  Real a = std::numeric_limits<Real>::infinity();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (dv[i] < 0) a = std::min(a, -v[i] / dv[i]);
  return a;
}

// The iterate at which the end game froze τ (Solver::freeze_tau, abandon_end_game).  At namespace
// scope: clang does not see a nested class with member initializers as constructible inside its
// enclosing class, which std::optional's emplace needs.
struct EndGameStart {
  Vec x, lpy, lpz;
  std::vector<Mat> Y, Z, Ly, Lz;
  Real tau = 0, kappa = 0;
  Real err = 0;  // its largest error
};

class Solver {
 public:
  // start: the iterate to begin at instead of initial_point() (the retry's warm start); checkpoint:
  // where to record the first iterate accurate enough to be one (kCheckpointError).  Either may be null.
  Solver(const Problem& p, const Settings& s, std::ostream* log, const Iterate* start, Iterate* checkpoint)
      : problem_(p), settings_(s), log_(log), start_(start), checkpoint_(checkpoint) {}
  Result run();

 private:
  void setup();
  void initial_point();
  bool start_from(const Iterate& start);
  void record_checkpoint(int iteration, Real err);
  void residuals();
  void scaling();
  void assemble_schur();
  void direction(Real eta, Real rtau, bool scaled_needed);
  void refine_in_end_game(Real eta, Real tolerance, bool scaled_needed);
  void prepare_tau_elimination();
  void timed_solve(Vec& v);
  void build_direction(const Vec& dx, Real dtau, Real eta, bool with_g);
  void first_direction(Real eta, Real rtau);
  void finish_direction(bool with_g);
  void direction_products(Vec& ay, Real& f0y);
  Real max_step(bool per_side = false);
  bool take_step(Real alpha_y, Real alpha_z);
  Real scaled_complementarity(Real alpha_y, Real alpha_z) const;
  Real normalized_gap_after(Real alpha_y, Real alpha_z, Real f0dy) const;
  void save_direction();
  void restore_direction();
  void symmetrize_direction();
  void save_best(Real err);
  void freeze_tau(const char* why);
  void release_workspace();
  void fill_result(Result& r, Status status, const std::string& message);

  const Problem& problem_;
  const Settings& settings_;
  std::ostream* log_;
  const Iterate* start_;
  Iterate* checkpoint_;
  int first_iteration_ = 0;  // the iteration counter's start: the warm start's own iteration
  int m_ = 0;
  Real nu_ = 0;  // barrier parameter: total order of the cones
  std::vector<PsdBlock> psd_;
  std::vector<int> block_index_;  // problem block k -> index in psd_ (or -1 for the LP block)
  LpBlock lp_;
  std::unique_ptr<detail::SchurSystem> schur_;
  bool sparse_schur_ = false;  // for Info, once schur_ is released
  detail::BlockSchur block_schur_;  // the blocks' Schur entries, its scratch sized in setup
  Vec hkm_row_;  // scratch of the HKM blocks' Schur entries (assemble_hkm)

  Vec x_, dx_, rp_, u_, q_, p_, rhs_, saved_dx_;
  Real saved_dtau_ = 0, saved_dkappa_ = 0;
  Real step_y_ = 0, step_z_ = 0;  // max_step's steps to the boundary of each side
  bool fixed_tau_ = false;  // the end game: τ frozen, κ dropped (see run())
  // Set by direction() outside the end game: after the first of its two corrections the
  // direction still had ‖E1‖∞ > η‖rp‖∞ (run() reads it only before τ is frozen).
  bool dual_direction_lost_ = false;
  Real den_ = 0, tau_ = 1, kappa_ = 1, dtau_ = 0, dkappa_ = 0, rg_ = 0, mu_ = 1, g0_ = 0;
  Real c_norm_ = 0, f0_norm_ = 0;
  // Current objectives and errors (normalized by τ).
  Real pobj_ = 0, dobj_ = 0, err1_ = 0, err3_ = 0, err5_ = 0, err6_ = 0, yz_ = 0, f0y_ = 0;
  Real cert_primal_ = std::numeric_limits<Real>::infinity(), cert_dual_ = std::numeric_limits<Real>::infinity();
  // Best iterate seen, by its largest error.
  Real best_err_ = std::numeric_limits<Real>::infinity();
  Vec best_x_;
  std::vector<Mat> best_Y_, best_Z_;
  Vec best_lpy_, best_lpz_;
  Real best_tau_ = 1;
  // The iterate at which τ was frozen, to go back to if the end game stalls (see run()), and
  // whether the end game is barred for the rest of the run after that.
  std::optional<EndGameStart> end_game_start_;
  bool end_game_barred_ = false;
  bool abandon_end_game();
  double t_schur_ = 0, t_factor_ = 0, t_step_ = 0;
};

void Solver::setup() {
  m_ = problem_.num_variables;
  const int nb = static_cast<int>(problem_.blocks.size());
  block_index_.assign(static_cast<std::size_t>(nb), -1);
  int lp_total = 0;
  std::vector<int> lp_offset(static_cast<std::size_t>(nb), 0);
  for (int k = 0; k < nb; ++k) {
    const Block& b = problem_.blocks[static_cast<std::size_t>(k)];
    if (b.kind == BlockKind::psd) {
      block_index_[static_cast<std::size_t>(k)] = static_cast<int>(psd_.size());
      PsdBlock pb;
      pb.n = b.dim;
      pb.hkm = settings_.hkm_order > 0 && b.dim >= settings_.hkm_order;
      psd_.push_back(std::move(pb));
    } else {
      lp_offset[static_cast<std::size_t>(k)] = lp_total;  // all LP blocks are merged into one
      lp_total += b.dim;
    }
    nu_ += b.dim;
  }
  lp_.n = lp_total;
  lp_.rows.assign(static_cast<std::size_t>(lp_total), {});

  // Terms per PSD block; the SDPA matrix number i ≥ 1 is variable i−1, and F₀ is variable m.
  // Entries grouped by (block, variable) with one sort: memory and time stay proportional to
  // the number of nonzeros, however many blocks and variables there are.
  std::vector<std::vector<Term>> by_var(psd_.size());
  // By the library's entry order (entry_order.hpp), whose packed keys compare as integers in
  // place (an index sort through the entries took a tenth of a 64-block solve), and not sorted
  // at all when the entries come in it already (plan() orders each block's terms afresh, so
  // the order here only groups them).
  struct Key {
    detail::EntryKey key;  // key.first: (block, matrix), one term
    std::size_t entry;
    bool operator<(const Key& o) const { return key < o.key; }
  };
  std::vector<Key> order;
  order.reserve(problem_.entries.size());
  auto var_of = [&](const Entry& e) { return e.matrix == 0 ? m_ : e.matrix - 1; };
  for (std::size_t i = 0; i < problem_.entries.size(); ++i) {
    const Entry& e = problem_.entries[i];
    if (e.value == 0.0) continue;
    const int bi = block_index_[static_cast<std::size_t>(e.block)];
    if (bi < 0) {
      lp_.rows[static_cast<std::size_t>(lp_offset[static_cast<std::size_t>(e.block)] + e.row)].emplace_back(var_of(e), e.value);
      continue;
    }
    order.push_back({detail::entry_key(e), i});
  }
  if (!std::is_sorted(order.begin(), order.end())) std::sort(order.begin(), order.end());
  // One term per run of equal (block, variable), its vectors sized once (thousands of small
  // blocks make this loop a visible part of a solve).
  for (std::size_t begin = 0, end = 0; begin < order.size(); begin = end) {
    end = begin + 1;
    while (end < order.size() && order[end].key.first == order[begin].key.first) ++end;
    const Entry& first = problem_.entries[order[begin].entry];
    auto& terms = by_var[static_cast<std::size_t>(block_index_[static_cast<std::size_t>(first.block)])];
    Term& t = terms.emplace_back();
    t.var = var_of(first);
    const std::size_t upper = end - begin;
    t.row.reserve(upper), t.col.reserve(upper), t.value.reserve(upper), t.half.reserve(upper);
    for (std::size_t k = begin; k < end; ++k) {
      const Entry& e = problem_.entries[order[k].entry];  // row ≤ col, each once (Problem's invariants)
      t.add_entry(e.row, e.col, e.value);
    }
  }
  for (auto& row : lp_.rows) std::sort(row.begin(), row.end());

  // Dense or sparse Schur complement, and the sparse one's pattern (below 200 variables M is
  // dense in any case, unless CHOLMOD is asked for).
  const bool forced_sparse = settings_.linear_solver == LinearSolver::sparse;
  const bool may_be_sparse =
      forced_sparse || (settings_.linear_solver == LinearSolver::automatic && m_ >= kSparseSchurVariables);
  std::vector<std::pair<int, int>> pattern;
  bool sparse = false;
  if (may_be_sparse) {
    std::vector<std::vector<int>> groups;
    groups.reserve(by_var.size() + lp_.rows.size());
    for (const auto& terms : by_var) {  // one term per block and variable
      auto& group = groups.emplace_back();
      for (const Term& t : terms)
        if (t.var < m_) group.push_back(t.var);
    }
    for (const auto& row : lp_.rows) {
      auto& group = groups.emplace_back();
      for (const auto& [var, value] : row)
        if (var < m_) group.push_back(var);
    }
    const double dense_enough = settings_.sparse_density_threshold * (0.5 * double(m_) * double(m_ + 1));
    if (auto listed = sparse_schur_pattern(groups, forced_sparse ? std::numeric_limits<double>::infinity() : dense_enough))
      pattern = std::move(*listed), sparse = true;
  }
  // Each block's routes and svec form (BlockTerms::plan).
  for (std::size_t k = 0; k < psd_.size(); ++k) {
    PsdBlock& b = psd_[k];
    b.terms = std::move(by_var[k]);
    b.F0 = Mat::Zero(b.n, b.n);
    for (const Term& t : b.terms)
      if (t.var == m_) add_term(t, 1.0, b.F0);
    b.plan();
    block_schur_.reserve(b);
  }
  schur_ = std::make_unique<detail::SchurSystem>(m_, sparse, pattern);
  sparse_schur_ = schur_->sparse();
  // Where each pair of a block's terms (a, c ≥ a) adds its Schur entry (Term::positions): an
  // index into CHOLMOD's values or into the dense M's storage, or −1 − i for u[i] (the pairs
  // with F₀; u[m] = g₀).  Every block has them with a sparse M; with a dense one the svec
  // blocks do (their T² pairs are held in BlockSchur anyway, and looking up the variables
  // per pair was a sixteenth of tdt-backward-box-1024's solve), while the other blocks' pairs
  // may number m² and look the variables up instead.
  const bool dense_positions = !schur_->sparse() && std::int64_t{m_} * m_ < std::numeric_limits<int>::max();
  for (auto& b : psd_) {
    if (!schur_->sparse() && !(dense_positions && b.svec)) continue;
    for (std::size_t a = 0; a < b.terms.size(); ++a) {
      Term& t = b.terms[a];
      t.positions.clear();
      for (std::size_t c = a; c < b.terms.size(); ++c) {
        const int i = t.var, j = b.terms[c].var;
        if (i == m_ || j == m_) t.positions.push_back(-1 - (i == m_ ? j : i));
        else if (schur_->sparse()) {
          const int p = schur_->position(i, j);
          if (p < 0) throw std::logic_error("sdp: a block's pair of variables is missing from the Schur pattern");
          t.positions.push_back(p);
        }
        else t.positions.push_back(std::min(i, j) + std::max(i, j) * m_);
      }
    }
  }
  if (schur_->sparse()) {
    lp_.positions.resize(lp_.rows.size());
    for (std::size_t l = 0; l < lp_.rows.size(); ++l) {
      const auto& row = lp_.rows[l];
      auto& pos = lp_.positions[l];
      pos.clear();
      for (std::size_t a = 0; a < row.size(); ++a)
        for (std::size_t c = a; c < row.size(); ++c)
          pos.push_back(row[c].first < m_ && row[a].first < m_ ? schur_->position(row[a].first, row[c].first) : -1);
    }
  }

  x_ = Vec::Zero(m_);
  if (!start_ || !start_from(*start_)) initial_point();
  c_norm_ = m_ > 0 ? problem_.c.lpNorm<Eigen::Infinity>() : 0.0;
  for (const Entry& e : problem_.entries)
    if (e.matrix == 0) f0_norm_ = std::max<Real>(f0_norm_, std::fabs(e.value));
}

// The starting point of SDPT3 (Toh–Todd–Tütüncü), per block: Y = ξI, Z = ηI with
//   ξ = max(10, √n, n·maxᵢ (1+|cᵢ|)/(1+‖Fᵢ‖)),  η = max(10, √n, maxᵢ₌₀..ₘ ‖Fᵢ‖)  (norms on the block),
// and τ = 1, κ = the mean of ξη so that the start is well centred.
void Solver::initial_point() {
  // Variables sorted by |cᵢ|, largest first: the largest |cᵢ| among those absent from a block
  // (‖Fᵢ‖ = 0 there) is found without touching all m of them.
  std::vector<int> by_cost(static_cast<std::size_t>(m_));
  for (int i = 0; i < m_; ++i) by_cost[static_cast<std::size_t>(i)] = i;
  std::sort(by_cost.begin(), by_cost.end(), [&](int i, int j) {
    return std::fabs(problem_.c[i]) != std::fabs(problem_.c[j]) ? std::fabs(problem_.c[i]) > std::fabs(problem_.c[j]) : i < j;
  });
  // norms: (var, ‖Fᵢ‖ on the block) for the variables present, sorted by var; var m is F₀.
  auto start = [&](Real n, const std::vector<std::pair<int, Real>>& norms) {
    Real xi = std::max<Real>(10.0, std::sqrt(n)), eta = xi;
    for (auto [var, f] : norms) {
      if (var < m_) xi = std::max(xi, n * (1 + std::fabs(problem_.c[var])) / (1 + f));
      eta = std::max<Real>(eta, f);
    }
    for (int var : by_cost) {
      auto it = std::lower_bound(norms.begin(), norms.end(), std::make_pair(var, Real(-1)));
      if (it == norms.end() || it->first != var) {
        xi = std::max(xi, n * (1 + std::fabs(problem_.c[var])));
        break;
      }
    }
    return std::make_pair(xi, eta);
  };
  Real sum = 0;
  int count = 0;
  std::vector<std::pair<int, Real>> norms;
  for (auto& b : psd_) {
    norms.clear();
    for (const Term& t : b.terms) {
      Real s2 = 0;
      for (std::size_t e = 0; e < t.value.size(); ++e) s2 += t.weight(e) * t.value[e];  // both triangles
      norms.emplace_back(t.var, std::sqrt(s2));
    }
    std::sort(norms.begin(), norms.end());
    auto [xi, eta] = start(b.n, norms);
    b.Y = xi * Mat::Identity(b.n, b.n);
    b.Z = eta * Mat::Identity(b.n, b.n);
    b.Ly = std::sqrt(xi) * Mat::Identity(b.n, b.n);
    b.Lz = std::sqrt(eta) * Mat::Identity(b.n, b.n);
    b.lambda = Vec::Constant(b.n, std::sqrt(xi * eta));  // the start is perfectly centred
    sum += xi * eta;
    ++count;
  }
  if (lp_.n > 0) {
    std::vector<std::pair<int, Real>> squares;  // (var, Fᵢ(l,l)²) over all LP rows
    for (const auto& row : lp_.rows)
      for (auto [var, v] : row) squares.emplace_back(var, v * v);
    std::sort(squares.begin(), squares.end());
    norms.clear();
    for (auto [var, v2] : squares) {
      if (norms.empty() || norms.back().first != var) norms.emplace_back(var, 0.0);
      norms.back().second += v2;
    }
    for (auto& nv : norms) nv.second = std::sqrt(nv.second);
    auto [xi, eta] = start(lp_.n, norms);
    lp_.y = Vec::Constant(lp_.n, xi);
    lp_.z = Vec::Constant(lp_.n, eta);
    sum += xi * eta;
    ++count;
  }
  tau_ = 1.0;
  kappa_ = count > 0 ? sum / count : 1.0;
}

// The warm start (Iterate): the other precision's iterate, converted to this one, with its
// factors computed here.  False, with nothing changed, when it does not fit the problem or a
// block is not positive definite in this precision; initial_point() is used then.  What the
// double run learnt after the checkpoint (an end game abandoned, a block switched to NT) is not
// carried over: the retry finds its own way from there.
bool Solver::start_from(const Iterate& start) {
  if (start.x.size() != m_ || start.Y.size() != psd_.size() || start.Z.size() != psd_.size() ||
      start.lp_y.size() != lp_.n || start.lp_z.size() != lp_.n || !(start.tau > 0) || !(start.kappa > 0) ||
      (start.lp_y.array() <= 0).any() || (start.lp_z.array() <= 0).any())
    return false;
  std::vector<Mat> Y, Z, Ly, Lz;
  for (std::size_t k = 0; k < psd_.size(); ++k) {
    const Eigen::Index n = psd_[k].n;
    if (start.Y[k].rows() != n || start.Y[k].cols() != n || start.Z[k].rows() != n || start.Z[k].cols() != n)
      return false;
    Y.push_back(start.Y[k].cast<Real>());
    Z.push_back(start.Z[k].cast<Real>());
    Eigen::LLT<Mat> ly(Y.back()), lz(Z.back());
    if (ly.info() != Eigen::Success || lz.info() != Eigen::Success) return false;
    Ly.push_back(ly.matrixL());
    Lz.push_back(lz.matrixL());
  }
  for (std::size_t k = 0; k < psd_.size(); ++k) {
    PsdBlock& b = psd_[k];
    b.Y = std::move(Y[k]), b.Z = std::move(Z[k]), b.Ly = std::move(Ly[k]), b.Lz = std::move(Lz[k]);
    // Λ comes from scaling(), which writes it in place for 1×1 blocks; there is no previous Λ
    // to choose the large blocks' eigensolver by.
    b.lambda = Vec::Ones(b.n);
    b.spread_unknown = true;
  }
  lp_.y = start.lp_y.cast<Real>();
  lp_.z = start.lp_z.cast<Real>();
  x_ = start.x.cast<Real>();
  tau_ = start.tau;
  kappa_ = start.kappa;
  first_iteration_ = start.iteration;
  return true;
}

// The checkpoint for a retry in extended precision: the first iterate outside the end game
// whose largest error is at most kCheckpointError.  Double's directions are still accurate
// there; the digits it lacks are lost later, nearer the optimum, and the iterations up to it
// need not be repeated in the slower precision.
void Solver::record_checkpoint(int iteration, Real err) {
  if (!checkpoint_ || checkpoint_->iteration >= 0 || fixed_tau_ || !(err <= kCheckpointError)) return;
  Iterate& c = *checkpoint_;
  c.x = x_.template cast<double>();
  c.Y.clear(), c.Z.clear();
  for (const auto& b : psd_) c.Y.push_back(b.Y.template cast<double>()), c.Z.push_back(b.Z.template cast<double>());
  c.lp_y = lp_.y.template cast<double>();
  c.lp_z = lp_.z.template cast<double>();
  c.tau = static_cast<double>(tau_);
  c.kappa = static_cast<double>(kappa_);
  c.iteration = iteration;
  c.err = static_cast<double>(err);
}

// Residuals, objectives and the normalized DIMACS-style errors of the current iterate.
void Solver::residuals() {
  rp_ = -problem_.c * tau_;
  f0y_ = 0;
  yz_ = 0;
  Real rd_norm2 = 0;
  for (auto& b : psd_) {
    b.rd = -b.Z;
    b.dots(b.Y);
    for (std::size_t k = 0; k < b.terms.size(); ++k)
      (b.terms[k].var < m_ ? rp_[b.terms[k].var] : f0y_) += b.term_values[static_cast<Eigen::Index>(k)];
    b.set_coefs([&](const Term& t) { return t.var < m_ ? x_[t.var] : -tau_; });
    b.add(b.rd);
    rd_norm2 += b.rd.squaredNorm();
    yz_ += (b.Y.array() * b.Z.array()).sum();
  }
  lp_.rd = -lp_.z;
  for (int l = 0; l < lp_.n; ++l)
    for (auto [var, v] : lp_.rows[static_cast<std::size_t>(l)]) {
      if (var < m_) {
        rp_[var] += v * lp_.y[l];
        lp_.rd[l] += v * x_[var];
      } else {
        f0y_ += v * lp_.y[l];
        lp_.rd[l] -= v * tau_;
      }
    }
  rd_norm2 += lp_.rd.squaredNorm();
  yz_ += lp_.y.dot(lp_.z);
  const Real cx = m_ > 0 ? problem_.c.dot(x_) : 0.0;
  rg_ = f0y_ - cx - kappa_;
  mu_ = (yz_ + tau_ * kappa_) / (nu_ + (fixed_tau_ ? 0.0 : 1.0));

  pobj_ = cx / tau_;
  dobj_ = f0y_ / tau_;
  const Real denom = 1 + std::fabs(pobj_) + std::fabs(dobj_);
  err1_ = rp_.norm() / tau_ / (1 + c_norm_);
  err3_ = std::sqrt(rd_norm2) / tau_ / (1 + f0_norm_);
  err5_ = (pobj_ - dobj_) / denom;
  err6_ = yz_ / (tau_ * tau_) / denom;

  // Infeasibility certificates (unnormalized by τ): Y/⟨F₀,Y⟩ and x/(−cᵀx).
  cert_primal_ = std::numeric_limits<Real>::infinity();
  if (f0y_ > 0) cert_primal_ = (rp_ + problem_.c * tau_).norm() / f0y_;
  cert_dual_ = std::numeric_limits<Real>::infinity();
  if (cx < 0) {
    // Σ xᵢFᵢ = rd + F₀τ + Z with Z ⪰ 0: the certificate's violation is at most ‖rd + F₀τ‖.
    Real v2 = 0;
    for (auto& b : psd_) {
      b.work = b.rd;
      for (const Term& t : b.terms)
        if (t.var == m_) add_term(t, tau_, b.work);
      v2 += b.work.squaredNorm();
    }
    Vec w = lp_.rd;
    for (int l = 0; l < lp_.n; ++l)
      for (auto [var, v] : lp_.rows[static_cast<std::size_t>(l)])
        if (var == m_) w[l] += v * tau_;
    v2 += w.squaredNorm();
    cert_dual_ = std::sqrt(v2) / (-cx);
  }
}

// R = Lᵧ V Λ^{-1/2} (so that W = R Rᵀ), W and Rᵀ rd R of an NT block, from the SVD of Lzᵀ Lᵧ: V
// and the singular values in b.lambda.
template <int N, class VM>
void finish_nt_scaling(PsdBlock& b, const VM& V) {
  auto R = view<N>(b.R);
  product<N, false, false>(view<N>(b.Ly), V, R);
  for (int j = 0; j < b.n; ++j) R.col(j) /= std::sqrt(b.lambda[j]);
  // W = R Rᵀ, exactly symmetric: the Schur routes read one triangle of it and of W Fᵢ W.
  r_rt<N>(R, view<N>(b.W));
  b.rdt.resize(b.n, b.n);
  rt_x_r<N>(R, view<N>(b.rd), view<N>(b.rdt));  // Rᵀ rd R, for both directions
}

// NT blocks of one fixed order 2..8 waiting for their SVD, four at a time
// (one_sided_jacobi_svd_x4); each block's scaling depends on its own iterate only, so the order
// in which the blocks finish changes nothing.
template <int N>
struct NtBatch {
  Fixed<N> B[4], V[4];
  Eigen::Matrix<Real, N, 1> sigma[4];
  PsdBlock* blocks[4] = {};
  int count = 0;

  void add(PsdBlock& b) {
    product<N, true, false>(view<N>(b.Lz), view<N>(b.Ly), B[count]);
    blocks[count++] = &b;
    if (count == 4) flush();
  }
  void flush() {
    if (count == 0) return;
    if (count == 1) {
      // A block alone: the four lanes take about twice one SVD's time (hinf1's 6×6 block: 5.1
      // against 3.0 µs); from two blocks on they take less than the separate calls.
      one_sided_jacobi_svd<N>(B[0], V[0], sigma[0]);
    } else {
      for (int l = count; l < 4; ++l) B[l].setIdentity();  // idle lanes: no rotation, no extra sweep
      Fixed<N>* const b[4] = {&B[0], &B[1], &B[2], &B[3]};
      Fixed<N>* const v[4] = {&V[0], &V[1], &V[2], &V[3]};
      Eigen::Matrix<Real, N, 1>* const s[4] = {&sigma[0], &sigma[1], &sigma[2], &sigma[3]};
      one_sided_jacobi_svd_x4<N>(b, v, s);
    }
    for (int l = 0; l < count; ++l) {
      blocks[l]->lambda = sigma[l];
      finish_nt_scaling<N>(*blocks[l], V[l]);
    }
    count = 0;
  }
};

// One NtBatch for each fixed order from 2 to kLargestFixedOrder (with_size's fixed sizes).
template <class Orders>
struct NtBatchesOf;
template <int... I>
struct NtBatchesOf<std::integer_sequence<int, I...>> {
  using type = std::tuple<NtBatch<I + 2>...>;
};
using NtBatches = NtBatchesOf<std::make_integer_sequence<int, kLargestFixedOrder - 1>>::type;

// Nesterov–Todd scaling: R with R⁻¹ Y R⁻ᵀ = Rᵀ Z R = Λ, W = R Rᵀ so that W Z W = Y.
void Solver::scaling() {
  // The SVDs of the NT blocks of orders 2..8 go four at a time (NtBatch); the last few of an
  // order are flushed at the end.
  NtBatches batches;
  for (auto& b : psd_) {
    // NT in the end game: its directions are formed in the scaled space, HKM's in the original
    // one, whose rounding (about ε‖Z⁻¹‖‖Y‖‖dZ‖) reaches the small eigenvalues of iterates near
    // the boundary (gpp100 ended at 7.2e-8 in 52 iterations with HKM to the end, at 3.6e-8 in
    // 45 with this switch).  For good: an abandoned end game goes on with NT.  There is no
    // previous Λ to choose the first NT scaling's eigensolver by (spread_unknown).  After the
    // early end game's freeze (run()) a block finishes that iteration with HKM and switches here.
    if (b.hkm && fixed_tau_) {
      if (log_ && settings_.verbosity > 0) *log_ << "     end game: NT direction on a block of order " << b.n << '\n';
      b.hkm = false;
      b.spread_unknown = true;
      b.Zinv.resize(0, 0), b.hkm_work.resize(0, 0);
    }
    if (b.hkm) {  // Z⁻¹ from Z's factor (exactly symmetric), and 𝓛(rd) for both directions
      b.Zinv.resize(b.n, b.n);
      if (b.n < kLapackOrder || !cholesky_inverse(b.Lz, b.Zinv)) {
        Mat inverse = Mat::Identity(b.n, b.n);  // L⁻¹, then L⁻ᵀ L⁻¹
        b.Lz.triangularView<Eigen::Lower>().solveInPlace(inverse);
        b.Zinv.noalias() = inverse.transpose() * inverse;
        symmetrize_in_place(b.Zinv);
      }
      hkm_operator(b, b.rd, b.rdt);
      continue;
    }
    b.R.resize(b.n, b.n);
    b.W.resize(b.n, b.n);
    with_size(b.n, [&](auto size) {
      constexpr int N = decltype(size)::value;
      using M = std::conditional_t<N == Eigen::Dynamic, Mat, Fixed<N>>;
      if constexpr (N >= 2 && N <= kLargestFixedOrder) {
        std::get<NtBatch<N>>(batches).add(b);
      } else {
        M B = square<M>(b.n);
        product<N, true, false>(view<N>(b.Lz), view<N>(b.Ly), B);
        M V;
        if constexpr (N == 1) {  // both factors are positive scalars
          b.lambda[0] = B(0, 0);
          V(0, 0) = 1.0;
        } else if (b.n <= 16) {
          Eigen::JacobiSVD<M> svd(B, Eigen::ComputeFullV);
          b.lambda = svd.singularValues();
          V = svd.matrixV();
        } else if (b.spread_unknown || (b.lambda.size() == b.n && b.lambda.minCoeff() > 1e-4 * b.lambda.maxCoeff())) {
          // Far from the boundary the eigenvectors of BᵀB = Lᵧᵀ Z Lᵧ are V at a fraction of the
          // SVD's cost; squaring loses the small λ only when they spread over many decades.  With
          // no previous Λ (the first NT iteration after HKM) the λ found this way decide.
          const bool check_spread = b.spread_unknown;
          b.spread_unknown = false;
          bool ok = true;
          if (b.n >= detail::kLapackOrder) {
            M btb(b.n, b.n);
            detail::gram(B, true, btb);  // BᵀB by dsyrk
            Vec squares;
            ok = detail::symmetric_eigen(btb, squares, V);
            if (ok) b.lambda = squares.cwiseMax(0.0).cwiseSqrt();
          } else {
            Eigen::SelfAdjointEigenSolver<M> es(B.transpose() * B);
            b.lambda = es.eigenvalues().cwiseMax(0.0).cwiseSqrt();
            V = es.eigenvectors();
          }
          if (!ok || !(b.lambda.minCoeff() > (check_spread ? 1e-4 * b.lambda.maxCoeff() : 0.0))) {
            Eigen::BDCSVD<M> svd(B, Eigen::ComputeFullV);
            b.lambda = svd.singularValues();
            V = svd.matrixV();
          }
        } else {
          Eigen::BDCSVD<M> svd(B, Eigen::ComputeFullV);
          b.lambda = svd.singularValues();
          V = svd.matrixV();
        }
        finish_nt_scaling<N>(b, V);
      }
    });
  }
  std::apply([](auto&... batch) { (batch.flush(), ...); }, batches);
  lp_.r = (lp_.y.array() / lp_.z.array()).sqrt();
  lp_.lambda = (lp_.y.array() * lp_.z.array()).sqrt();
}

void Solver::assemble_schur() {
  const auto t0 = Clock::now();
  schur_->clear();
  u_ = Vec::Zero(m_ + 1);  // u = A(W F₀ W), u[m] = g₀ = ⟨F₀, W F₀ W⟩
  const bool sparse = schur_->sparse();
  Real* values = sparse ? schur_->values() : nullptr;
  Mat& dense = schur_->dense();
  for (auto& b : psd_) {
    auto entries = [&](auto&& sink) {
      if (b.hkm) assemble_hkm(b, b.Zinv, b.Y, b.work, b.G, hkm_row_, sink);
      else block_schur_.assemble(b, b.W, b.work, b.G, sink);
    };
    if (sparse || (!b.terms.empty() && !b.terms.front().positions.empty())) {
      Real* out = sparse ? values : dense.data();
      entries([&](std::size_t a, std::size_t c, Real v) {
        const int p = b.terms[a].positions[c - a];
        if (p >= 0) out[p] += v;
        else u_[-1 - p] += v;
      });
      continue;
    }
    entries([&](std::size_t a, std::size_t c, Real v) {
      const int i = b.terms[a].var, j = b.terms[c].var;
      if (i == m_ || j == m_) u_[i == m_ ? j : i] += v;  // u[m] = g₀ when both are F₀
      else dense(std::min(i, j), std::max(i, j)) += v;
    });
  }
  for (std::size_t l = 0; l < lp_.rows.size(); ++l) {
    const auto& row = lp_.rows[l];
    const Real w = lp_.y[static_cast<Eigen::Index>(l)] / lp_.z[static_cast<Eigen::Index>(l)];
    std::size_t k = 0;
    for (std::size_t a = 0; a < row.size(); ++a)
      for (std::size_t c = a; c < row.size(); ++c, ++k) {
        const Real v = w * row[a].second * row[c].second;
        const int i = row[a].first, j = row[c].first;
        if (j == m_)
          u_[i] += v;
        else if (sparse)
          values[lp_.positions[l][k]] += v;
        else
          dense(i, j) += v;
      }
  }
  g0_ = u_[m_];
  t_schur_ += seconds_since(t0);
}

// q = M⁻¹(u − c) and the τ-equation's pivot  g₀ − (u+c)ᵀq = ‖F₀ − A*(M⁻¹u)‖²_W + cᵀM⁻¹c,
// formed as a sum of squares: the difference g₀ − uᵀM⁻¹u cancels catastrophically near the end.
void Solver::prepare_tau_elimination() {
  Vec v = u_.head(m_), w = problem_.c;
  schur_->solve(v);
  schur_->solve(w);
  q_ = v - w;
  Real norm2 = 0;
  for (auto& b : psd_) {
    b.work.setZero(b.n, b.n);
    b.Qz.setZero(b.n, b.n);
    b.set_coefs([&](const Term& t) { return t.var < m_ ? -v[t.var] : 1.0; });
    b.add(b.work);  // F₀ − A*(v)
    b.set_coefs([&](const Term& t) { return t.var < m_ ? q_[t.var] : -1.0; });
    b.add(b.Qz);  // Q = A*(q) − F₀
    if (b.hkm) {
      // ⟨D, 𝓛(D)⟩ = tr(D Z⁻¹ D Y) = ‖L_z⁻¹ D Lᵧ‖²_F, a sum of squares as for NT's ‖Rᵀ D R‖².
      if (b.n >= kLapackOrder) {
        lower_solve(b.Lz, b.work);
        times_lower(b.work, b.Ly);
      } else {
        b.Lz.triangularView<Eigen::Lower>().solveInPlace(b.work);
        b.work = (b.work * b.Ly.triangularView<Eigen::Lower>()).eval();
      }
      norm2 += b.work.squaredNorm();
      hkm_operator(b, b.Qz, b.Qt);  // 𝓛(Q); ⟨F₀, dY⟩ is formed directly (first_direction)
      continue;
    }
    b.Qt.resize(b.n, b.n);
    b.F0t.resize(b.n, b.n);
    with_size(b.n, [&](auto size) {
      constexpr int N = decltype(size)::value;
      using M = std::conditional_t<N == Eigen::Dynamic, Mat, Fixed<N>>;
      const auto R = view<N>(b.R);
      M scaled = square<M>(b.n);
      rt_x_r<N>(R, view<N>(b.work), scaled);
      norm2 += scaled.squaredNorm();
      rt_x_r<N>(R, view<N>(b.Qz), view<N>(b.Qt));
      rt_x_r<N>(R, view<N>(b.F0), view<N>(b.F0t));
    });
  }
  for (int l = 0; l < lp_.n; ++l) {
    Real nl = 0;
    for (auto [var, val] : lp_.rows[static_cast<std::size_t>(l)]) nl += val * (var < m_ ? -v[var] : 1.0);
    norm2 += nl * nl * lp_.y[l] / lp_.z[l];
  }
  den_ = norm2 + std::max<Real>(0.0, m_ > 0 ? problem_.c.dot(w) : 0.0);
}

// v ← M⁻¹v with the factored Schur complement, its time counted as the factorization's.
void Solver::timed_solve(Vec& v) {
  const auto ts = Clock::now();
  schur_->solve(v);
  t_factor_ += seconds_since(ts);
}

// The Newton direction for the complementarity right-hand side held in b.G (scaled space) and
// lp_.g, residual weight η and the τκ right-hand side rτ.  scaled_needed: whether dỸ and dZ̃
// are read afterwards (the predictor's), not only dY and dZ.
void Solver::direction(Real eta, Real rtau, bool scaled_needed) {
  // rhs = A(T) + η rp with T = R (G − η Rᵀ rd R) Rᵀ.
  rhs_ = eta * rp_;
  for (auto& b : psd_) {
    b.dY.resize(b.n, b.n);
    if (b.hkm) {
      b.dY = b.G - eta * b.rdt;  // T = H − η 𝓛(rd)
    } else {
      with_size(b.n, [&](auto size) {
        constexpr int N = decltype(size)::value;
        using M = std::conditional_t<N == Eigen::Dynamic, Mat, Fixed<N>>;
        const auto R = view<N>(b.R);
        const M scaled = view<N>(b.G) - eta * view<N>(b.rdt);
        r_x_rt<N>(R, scaled, view<N>(b.dY));
      });
    }
    b.dots(b.dY);
    for (std::size_t k = 0; k < b.terms.size(); ++k)
      if (b.terms[k].var < m_) rhs_[b.terms[k].var] += b.term_values[static_cast<Eigen::Index>(k)];
  }
  const Vec tlp = lp_.r.cwiseProduct(lp_.g) - eta * lp_.r.cwiseProduct(lp_.r).cwiseProduct(lp_.rd);
  for (int l = 0; l < lp_.n; ++l)
    for (auto [var, v] : lp_.rows[static_cast<std::size_t>(l)])
      if (var < m_) rhs_[var] += v * tlp[l];
  first_direction(eta, rtau);
  // Iterative refinement against the equations themselves: E1 = A(dY) − c dτ + η rp and
  // E3 = ⟨F₀,dY⟩ − cᵀdx − dκ + η rg, evaluated on the direction that will be applied (in the
  // end game, where dτ = 0 and E3 = 0, by refine_in_end_game).  A correction is worth its cost
  // only when the error is not small against what the step is to achieve: the residual
  // reduction η·rp, η·rg, or the tolerance itself.
  const Real e1_ok = 1e-3 * (eta * rp_.lpNorm<Eigen::Infinity>() + settings_.tolerance * tau_ * (1 + c_norm_));
  const Real e3_ok = 1e-3 * (eta * std::fabs(rg_) + settings_.tolerance * tau_ * (1 + std::fabs(pobj_)));
  if (fixed_tau_) {
    if (m_ > 0) refine_in_end_game(eta, e1_ok, scaled_needed);
    return;
  }
  const Real pivot = den_ + kappa_ / tau_;
  Vec ay;
  Real f0y = 0;
  // dx = p + q dτ with p = M⁻¹ rhs.  The τ equation needs ⟨F₀, dY⟩; it is evaluated on the
  // direction itself (formed in the scaled space), not as t₀ − uᵀp, which cancels.
  auto solve_tau = [&](const Vec& rhs1, Real rhs3, Real eta_rd, bool with_g) {
    p_ = rhs1;
    timed_solve(p_);
    build_direction(p_, 0.0, eta_rd, with_g);
    direction_products(ay, f0y);
    const Real cp = m_ > 0 ? problem_.c.dot(p_) : 0.0;
    const Real dtau = (rhs3 - f0y + cp) / pivot;
    return std::make_pair(Vec(p_ + q_ * dtau), dtau);
  };
  dual_direction_lost_ = false;
  for (int round = 0; round < 2 && m_ > 0; ++round) {
    direction_products(ay, f0y);
    const Vec e1 = ay - problem_.c * dtau_ + eta * rp_;
    const Real e3 = f0y - problem_.c.dot(dx_) - dkappa_ + eta * rg_;
    if (e1.lpNorm<Eigen::Infinity>() <= e1_ok && std::fabs(e3) <= e3_ok) break;
    // After one correction the direction still does not reduce the dual residual at a full
    // step (‖E1‖ above η‖rp‖): the embedding's system has lost its digits (run() then starts
    // the end game).
    if (round == 1 && e1.lpNorm<Eigen::Infinity>() > eta * rp_.lpNorm<Eigen::Infinity>()) dual_direction_lost_ = true;
    const Vec dx_before = dx_;
    const Real dtau_before = dtau_;
    auto [cx, ct] = solve_tau(e1, -e3, 0.0, false);
    dx_ = dx_before + cx;
    dtau_ = dtau_before + ct;
    dkappa_ = (rtau - kappa_ * dtau_) / tau_;
    build_direction(dx_, dtau_, eta, true);
  }
}

// The end game's refinement of a direction (τ frozen, dτ = 0).  Adding the homogeneous
// direction of v (build_direction(v, 0, 0, false): dZ = A*(v), dY = −W A*(v) W) changes the
// dual-equality error E1 = A(dY) + η rp by −M v, with M the operator A(W A*(·) W) as the
// direction applies it.  Two things made the refinement of direction() fail here (gpp100: E1
// grew 3–6× per round):
// - it rebuilt the whole direction from the corrected dx, whose rounding (a congruence of the
//   full dZ with an R spread over many decades) is larger than the error it corrects; here the
//   corrections are added to the direction, and their rounding is that of the small terms;
// - the factored M̂ can be far from M, so that the stationary iteration dx += M̂⁻¹E1 diverges;
//   here conjugate gradients on M v = E1 with M̂ as the preconditioner (gpp100: 1–2 steps to
//   the tolerance, often to 1e-17 measured on the summed direction itself,
//   M̂⁻¹M having few distinct eigenvalues there).
// A step that makes the recurrence's ‖E1‖∞ larger is not taken and ends the refinement (CG
// minimizes another norm); on gpp100 the recurrence and E1 of the summed direction agreed to
// 1e-17.  dỸ and dZ̃ are formed again from the summed dZ at the end when the predictor's
// second-order term is to read them.
void Solver::refine_in_end_game(Real eta, Real tolerance, bool scaled_needed) {
  Vec ay;
  Real f0y = 0;
  direction_products(ay, f0y);
  Vec r = ay + eta * rp_;  // E1: the residual of M v = E1
  Real r_norm = r.lpNorm<Eigen::Infinity>();
  if (r_norm <= tolerance) return;
  for (auto& b : psd_) b.sum_dY = b.dY, b.sum_dZ = b.dZ;
  lp_.sum_dy = lp_.dy, lp_.sum_dz = lp_.dz;
  auto precondition = [&](const Vec& v) {
    Vec z = v;
    timed_solve(z);
    return z;
  };
  // The flexible (Polak–Ribière) β: SchurSystem::solve refines against M̂ and may use a shifted
  // factor, so the preconditioner is not exactly one fixed linear operator.
  Vec z = precondition(r), v = z, mv;
  Real rz = r.dot(z);
  for (int k = 0; k < 4; ++k) {
    build_direction(v, 0.0, 0.0, false);
    direction_products(mv, f0y);
    mv = -mv;  // M v
    const Real vmv = v.dot(mv);
    if (!(vmv > 0) || !(rz > 0)) break;
    const Real a = rz / vmv;
    Vec r_next = r - a * mv;
    const Real r_next_norm = r_next.lpNorm<Eigen::Infinity>();
    if (!(r_next_norm < r_norm)) break;
    for (auto& b : psd_) b.sum_dY += a * b.dY, b.sum_dZ += a * b.dZ;  // the direction += a · v's
    lp_.sum_dy += a * lp_.dy, lp_.sum_dz += a * lp_.dz;
    dx_ += a * v;
    r_norm = r_next_norm;
    if (r_norm <= tolerance) break;
    Vec z_next = precondition(r_next);
    const Real beta = std::max<Real>(0.0, z_next.dot(r_next - r) / rz);
    r = std::move(r_next);
    rz = r.dot(z_next);
    v = z_next + beta * v;
  }
  for (auto& b : psd_) {
    std::swap(b.dY, b.sum_dY);
    std::swap(b.dZ, b.sum_dZ);
    b.sum_dY.resize(0, 0), b.sum_dZ.resize(0, 0);  // two matrices per block only while refining
  }
  std::swap(lp_.dy, lp_.sum_dy);
  std::swap(lp_.dz, lp_.sum_dz);
  // The homogeneous builds overwrote dỸ and dZ̃; the predictor's second-order term reads them.
  if (!scaled_needed) return;
  for (auto& b : psd_) {
    if (b.hkm) continue;  // its second-order term reads dY and dZ themselves
    with_size(b.n, [&](auto size) {
      constexpr int N = decltype(size)::value;
      rt_x_r<N>(view<N>(b.R), view<N>(b.dZ), view<N>(b.dZt));
      view<N>(b.dYt) = view<N>(b.G) - view<N>(b.dZt);
    });
  }
  lp_.dzt = lp_.r.cwiseProduct(lp_.dz);
  lp_.dyt = lp_.g - lp_.dzt;
}

// The direction for the right-hand side in rhs_, in as few block products as possible: with
// P = A*(p) and Q = A*(q) − F₀ (formed once per iteration, not in the end game, where dτ = 0),
// dZ = η rd + P + dτ Q is linear in dτ,
// so its scaled form needs one congruence, and ⟨F₀, dY_p⟩ = ⟨RᵀF₀R, G − η Rᵀrd R − RᵀPR⟩ is an
// inner product in the scaled space (no cancellation, no second direction).
void Solver::first_direction(Real eta, Real rtau) {
  p_ = rhs_;
  timed_solve(p_);
  Real f0y = 0;
  for (auto& b : psd_) {
    b.dZ.setZero(b.n, b.n);
    b.set_coefs([&](const Term& t) { return t.var < m_ ? p_[t.var] : 0.0; });
    b.add(b.dZ);
    b.dZt.resize(b.n, b.n);
    if (b.hkm) {
      hkm_operator(b, b.dZ, b.dZt);  // 𝓛(P)
      if (!fixed_tau_) f0y += (b.F0.array() * (b.G - eta * b.rdt - b.dZt).array()).sum();  // ⟨F₀, dY_p⟩
      continue;
    }
    with_size(b.n, [&](auto size) {
      constexpr int N = decltype(size)::value;
      const auto R = view<N>(b.R);
      auto pt = view<N>(b.dZt);
      rt_x_r<N>(R, view<N>(b.dZ), pt);  // RᵀPR
      if (!fixed_tau_)
        f0y += (view<N>(b.F0t).array() * (view<N>(b.G) - eta * view<N>(b.rdt) - pt).array()).sum();
    });
  }
  lp_.dz = eta * lp_.rd;
  for (int l = 0; l < lp_.n; ++l)
    for (auto [var, v] : lp_.rows[static_cast<std::size_t>(l)])
      if (var < m_) lp_.dz[l] += v * p_[var];
  if (!fixed_tau_) {
    const Vec dy_p = lp_.r.cwiseProduct(lp_.g - lp_.r.cwiseProduct(lp_.dz));
    for (int l = 0; l < lp_.n; ++l)
      for (auto [var, v] : lp_.rows[static_cast<std::size_t>(l)])
        if (var == m_) f0y += v * dy_p[l];
  }
  const Real cp = m_ > 0 ? problem_.c.dot(p_) : 0.0;
  dtau_ = fixed_tau_ ? 0.0 : (-eta * rg_ + rtau / tau_ - f0y + cp) / (den_ + kappa_ / tau_);
  dkappa_ = fixed_tau_ ? 0.0 : (rtau - kappa_ * dtau_) / tau_;
  if (fixed_tau_) {  // dτ = 0: q and Q are not formed in the end game (prepare_tau_elimination)
    dx_ = p_;
    for (auto& b : psd_) {
      b.dZ += eta * b.rd;
      b.dZt += eta * b.rdt;
    }
  } else {
    dx_ = p_ + q_ * dtau_;
    for (auto& b : psd_) {
      b.dZ += eta * b.rd + dtau_ * b.Qz;
      b.dZt += eta * b.rdt + dtau_ * b.Qt;
    }
    for (int l = 0; l < lp_.n; ++l)
      for (auto [var, v] : lp_.rows[static_cast<std::size_t>(l)]) lp_.dz[l] += v * (var < m_ ? q_[var] * dtau_ : -dtau_);
  }
  finish_direction(true);
}

// From dZ̃ (and dz for the LP block): dỸ = G − dZ̃ (G omitted for corrections), dY = R dỸ Rᵀ.
// The complementarity equation holds by construction.
void Solver::finish_direction(bool with_g) {
  for (auto& b : psd_) {
    b.dY.resize(b.n, b.n);
    if (b.hkm) {  // dY = H − 𝓛(dZ), symmetric exactly (both are)
      if (with_g) b.dY = b.G - b.dZt;
      else b.dY = -b.dZt;
      continue;
    }
    b.dYt.resize(b.n, b.n);
    with_size(b.n, [&](auto size) {
      constexpr int N = decltype(size)::value;
      const auto R = view<N>(b.R);
      auto dyt = view<N>(b.dYt);
      if (with_g) dyt = view<N>(b.G) - view<N>(b.dZt);
      else dyt = -view<N>(b.dZt);
      r_x_rt<N>(R, dyt, view<N>(b.dY));
    });
  }
  lp_.dzt = lp_.r.cwiseProduct(lp_.dz);
  lp_.dyt = with_g ? Vec(lp_.g - lp_.dzt) : Vec(-lp_.dzt);
  lp_.dy = lp_.r.cwiseProduct(lp_.dyt);
}

// dZ = η rd + A*(dx) − F₀ dτ and dZ̃ = Rᵀ dZ R, then finish_direction.
void Solver::build_direction(const Vec& dx, Real dtau, Real eta, bool with_g) {
  for (auto& b : psd_) {
    b.dZ = eta * b.rd;
    b.set_coefs([&](const Term& t) { return t.var < m_ ? dx[t.var] : -dtau; });
    b.add(b.dZ);
    b.dZt.resize(b.n, b.n);
    if (b.hkm) {
      hkm_operator(b, b.dZ, b.dZt);
      continue;
    }
    with_size(b.n, [&](auto size) {
      constexpr int N = decltype(size)::value;
      const auto R = view<N>(b.R);
      rt_x_r<N>(R, view<N>(b.dZ), view<N>(b.dZt));
    });
  }
  lp_.dz = eta * lp_.rd;
  for (int l = 0; l < lp_.n; ++l)
    for (auto [var, v] : lp_.rows[static_cast<std::size_t>(l)]) lp_.dz[l] += v * (var < m_ ? dx[var] : -dtau);
  finish_direction(with_g);
}

// A(dY) and ⟨F₀, dY⟩ of the current direction.
void Solver::direction_products(Vec& ay, Real& f0y) {
  ay = Vec::Zero(m_);
  f0y = 0;
  for (auto& b : psd_) {
    b.dots(b.dY);
    for (std::size_t k = 0; k < b.terms.size(); ++k) {
      const Real v = b.term_values[static_cast<Eigen::Index>(k)];
      if (b.terms[k].var < m_) ay[b.terms[k].var] += v;
      else f0y += v;
    }
  }
  for (int l = 0; l < lp_.n; ++l)
    for (auto [var, v] : lp_.rows[static_cast<std::size_t>(l)]) {
      if (var < m_) ay[var] += v * lp_.dy[l];
      else f0y += v * lp_.dy[l];
    }
}

// The largest step that keeps Y, Z, τ and κ in their cones, the common step.  Steps beyond
// 1/step_fraction are never taken (the step is min(1, γ·α), with the fraction γ equal to
// step_fraction once α ≥ 1), so the search is capped there and only the blocks that bind below
// the running minimum cost more than one Cholesky factorization.  per_side: each side's own
// step too, for separate step lengths (run()): (Y, τ) in step_y_, (Z, κ, and τ, which that
// side's own step moves as well: take_step) in step_z_, each side with its own running minimum
// (more blocks then need their λmin); otherwise both hold the common step.
Real Solver::max_step(bool per_side) {
  Real both = 1.0 / settings_.step_fraction;
  if (dtau_ < 0) both = std::min(both, -tau_ / dtau_);  // τ bounds both sides
  Real ay = std::min(both, max_step_lp(lp_.y, lp_.dy));
  Real az = std::min(both, max_step_lp(lp_.z, lp_.dz));
  if (!fixed_tau_ && dkappa_ < 0) az = std::min(az, -kappa_ / dkappa_);
  if (!per_side) {
    Real a = std::min(ay, az);
    for (const auto& b : psd_) {
      a = psd_step(b.Y, b.Ly, b.dY, a);
      a = psd_step(b.Z, b.Lz, b.dZ, a);
    }
    step_y_ = step_z_ = a;
    return a;
  }
  for (const auto& b : psd_) {
    ay = psd_step(b.Y, b.Ly, b.dY, ay);
    az = psd_step(b.Z, b.Lz, b.dZ, az);
  }
  step_y_ = ay, step_z_ = az;
  return std::min(ay, az);
}

// Moves to the new iterate if every block of Y and Z passes a Cholesky factorization.  The trial
// point is formed in the factors' scratch (work, G) and factored there; Y and Z are updated only
// once every block has passed, so a failed trial leaves the iterate as it was.
// Each side takes its own step: (Y, τ) by alpha_y, (x, Z, κ) by alpha_z with τ moved by alpha_z
// too, to τ_z.  The embedding is homogeneous, so the second side is then scaled by s = τ/τ_z to
// share the first side's τ: the normalized iterate (Y/τ, x/τ, Z/τ) and its normalized residuals
// are those of an infeasible-start method that takes the two steps (docs/sdp.md, "Separate step
// lengths"; the gap equation, which mixes the two sides, is not reduced in proportion).  With
// equal steps s = 1 and this is the common step.
bool Solver::take_step(Real alpha_y, Real alpha_z) {
  const Real tau = tau_ + alpha_y * dtau_, tau_z = tau_ + alpha_z * dtau_;
  if (!(tau > 0) || !(tau_z > 0)) return false;
  const Real s = alpha_y == alpha_z ? 1.0 : tau / tau_z;
  for (auto& b : psd_) {
    b.work = b.Y + alpha_y * b.dY;
    b.G = b.Z + alpha_z * b.dZ;
    if (s != 1) b.G *= s;
    const bool ok = with_size(b.n, [&](auto size) {
      constexpr int N = decltype(size)::value;
      if constexpr (N == Eigen::Dynamic) {
        // allFinite: Eigen::LLT lets a NaN pivot through; the small blocks' Cholesky does not.
        if (!b.work.allFinite() || !b.G.allFinite()) return false;
        // Factored in place (Eigen::LLT<Mat> would hold copies of its own), the strict upper
        // triangles then cleared: the scaling multiplies whole matrices.
        Eigen::LLT<Eigen::Ref<Mat>> ly(b.work), lz(b.G);
        if (ly.info() != Eigen::Success || lz.info() != Eigen::Success) return false;
        b.work.triangularView<Eigen::StrictlyUpper>().setZero();
        b.G.triangularView<Eigen::StrictlyUpper>().setZero();
        return true;
      } else {
        Fixed<N> ly, lz;
        if (!detail::small_cholesky<N>(view<N>(b.work), ly) || !detail::small_cholesky<N>(view<N>(b.G), lz)) return false;
        view<N>(b.work) = ly;
        view<N>(b.G) = lz;
        return true;
      }
    });
    if (!ok) return false;
  }
  lp_.yp = lp_.y + alpha_y * lp_.dy;
  lp_.zp = lp_.z + alpha_z * lp_.dz;
  if (s != 1) lp_.zp *= s;
  if ((lp_.yp.array() <= 0).any() || (lp_.zp.array() <= 0).any()) return false;
  const Real kappa = s * (kappa_ + alpha_z * dkappa_);
  if (!fixed_tau_ && !(kappa > 0)) return false;
  for (auto& b : psd_) {
    // The trial point again, entry by entry the same arithmetic (so Ly, Lz are the factors of
    // exactly these Y, Z), as long as the compiler contracts neither expression into an FMA:
    // the portable build's x86-64 baseline has none.
    b.Y += alpha_y * b.dY;
    b.Z += alpha_z * b.dZ;
    if (s != 1) b.Z *= s;
    std::swap(b.Ly, b.work);
    std::swap(b.Lz, b.G);
  }
  std::swap(lp_.y, lp_.yp);
  std::swap(lp_.z, lp_.zp);
  x_ += alpha_z * dx_;
  if (s != 1) x_ *= s;
  tau_ = tau;
  kappa_ = kappa;
  return true;
}

// |err5| of the iterate that take_step(alpha_y, alpha_z) would make: the normalized objective
// gap, cᵀx/τ against ⟨F₀,Y⟩/τ, each side at its own τ (the scaling leaves x/τ alone).
Real Solver::normalized_gap_after(Real alpha_y, Real alpha_z, Real f0dy) const {
  const Real cx = m_ > 0 ? problem_.c.dot(x_) : 0.0, cdx = m_ > 0 ? problem_.c.dot(dx_) : 0.0;
  const Real tau_y = tau_ + alpha_y * dtau_, tau_z = tau_ + alpha_z * dtau_;
  const Real p = (cx + alpha_z * cdx) / tau_z, d = (f0y_ + alpha_y * f0dy) / tau_y;
  return std::fabs(p - d) / (1 + std::fabs(p) + std::fabs(d));
}

// (⟨Y', Z'⟩ + τ'κ')/τ'² of the iterate that take_step(alpha_y, alpha_z) would make: the
// complementarity of the normalized iterate, which the scaling of one side leaves alone.
Real Solver::scaled_complementarity(Real alpha_y, Real alpha_z) const {
  Real yz = 0;
  for (const auto& b : psd_) {
    const auto y = b.Y.reshaped(), z = b.Z.reshaped(), dy = b.dY.reshaped(), dz = b.dZ.reshaped();
    yz += y.dot(z) + alpha_z * y.dot(dz) + alpha_y * dy.dot(z) + alpha_y * alpha_z * dy.dot(dz);
  }
  yz += (lp_.y + alpha_y * lp_.dy).dot(lp_.z + alpha_z * lp_.dz);
  const Real tau_y = tau_ + alpha_y * dtau_, tau_z = tau_ + alpha_z * dtau_;
  if (!fixed_tau_) yz += tau_y * (kappa_ + alpha_z * dkappa_);
  return yz / (tau_y * tau_z);
}

// dY = R dỸ Rᵀ is symmetric only up to rounding, which R amplifies when W is ill-conditioned.
// The antisymmetric part is invisible to the equations (⟨Fᵢ, dY⟩ reads both triangles) but not
// to Cholesky (the lower triangle) nor to ⟨Y, Z⟩ and the DIMACS errors: accumulated over the
// iterations it made Y a different matrix for each of them (hinf1: ⟨Y, Z⟩ summed to a negative
// number while both were confirmed positive definite).  Y stays exactly symmetric when every dY is.
void Solver::symmetrize_direction() {
  for (auto& b : psd_) symmetrize_in_place(b.dY);
}

void Solver::save_direction() {
  for (auto& b : psd_) b.saved_dY = b.dY, b.saved_dZ = b.dZ;
  lp_.saved_dy = lp_.dy, lp_.saved_dz = lp_.dz;
  saved_dx_ = dx_, saved_dtau_ = dtau_, saved_dkappa_ = dkappa_;
}

void Solver::restore_direction() {
  for (auto& b : psd_) std::swap(b.dY, b.saved_dY), std::swap(b.dZ, b.saved_dZ);
  std::swap(lp_.dy, lp_.saved_dy), std::swap(lp_.dz, lp_.saved_dz);
  std::swap(dx_, saved_dx_);
  dtau_ = saved_dtau_, dkappa_ = saved_dkappa_;
}

// The end game's start: τ frozen, κ dropped, the residuals (μ without τκ) formed again.  rd is
// the same (τ is unchanged), so a scaled rdt of this iteration stays valid.  The τ elimination's
// matrices are not formed in the end game (dτ = 0); freed here, so that nothing reads them stale.
void Solver::freeze_tau(const char* why) {
  if (log_ && settings_.verbosity > 0) *log_ << "     end game: tau frozen" << why << '\n';
  // Kept only if the end game can be abandoned (abandon_end_game): best_err_ never grows.
  if (best_err_ > settings_.inaccurate_tolerance) {
    EndGameStart& start = end_game_start_.emplace();
    start.x = x_, start.lpy = lp_.y, start.lpz = lp_.z, start.tau = tau_, start.kappa = kappa_;
    start.err = std::max({err1_, err3_, std::fabs(err5_), err6_});
    for (const auto& b : psd_) {
      start.Y.push_back(b.Y), start.Z.push_back(b.Z);
      start.Ly.push_back(b.Ly), start.Lz.push_back(b.Lz);
    }
  }
  fixed_tau_ = true;
  kappa_ = 0;
  for (auto& b : psd_) b.Qz.resize(0, 0), b.Qt.resize(0, 0), b.F0t.resize(0, 0);
  residuals();
}

// The end game guessed wrong: τ was still on its way to 0 (a problem without an interior whose
// τ paused for an iteration, qap6), and with τ frozen the iterate cannot reach the optimum.
// Back to the iterate at which τ was frozen, with the embedding's directions and the end game
// barred for the rest of the run.  Only while the best errors seen (the solver's normalized
// ones, as for every stopping rule) are above inaccurate_tolerance, where a stalled run would end
// in numerical-error: an end game that stalls below it (control3, gpp100: 3e-8 to 7e-8) gains
// nothing from ten more iterations of the embedding.  False when there is nothing to go back to.
bool Solver::abandon_end_game() {
  if (!fixed_tau_ || !end_game_start_ || best_err_ <= settings_.inaccurate_tolerance) return false;
  if (log_ && settings_.verbosity > 0) *log_ << "     end game abandoned: back to the iterate where tau was frozen\n";
  EndGameStart& start = *end_game_start_;
  std::swap(x_, start.x), std::swap(lp_.y, start.lpy), std::swap(lp_.z, start.lpz);
  tau_ = start.tau, kappa_ = start.kappa;
  for (std::size_t k = 0; k < psd_.size(); ++k) {
    std::swap(psd_[k].Y, start.Y[k]), std::swap(psd_[k].Z, start.Z[k]);
    std::swap(psd_[k].Ly, start.Ly[k]), std::swap(psd_[k].Lz, start.Lz[k]);
  }
  end_game_start_.reset();
  fixed_tau_ = false;
  end_game_barred_ = true;
  return true;
}

void Solver::save_best(Real err) {
  if (!(err < best_err_)) return;
  best_err_ = err;
  best_x_ = x_;
  best_tau_ = tau_;
  best_Y_.resize(psd_.size());
  best_Z_.resize(psd_.size());
  for (std::size_t k = 0; k < psd_.size(); ++k) best_Y_[k] = psd_[k].Y, best_Z_[k] = psd_[k].Z;
  best_lpy_ = lp_.y;
  best_lpz_ = lp_.z;
}

// Frees what only the iterations use (every matrix of a block but the iterate, and the Schur
// complement), so that the result's copies and the DIMACS errors do not add to the peak: the
// iterate (Y, Z, x, τ), the best one and the certificates' data stay.
void Solver::release_workspace() {
  end_game_start_.reset();
  for (auto& b : psd_)
    for (Mat* m : {&b.F0, &b.Ly, &b.Lz, &b.R, &b.W, &b.Zinv, &b.hkm_work, &b.rd, &b.rdt, &b.F0t, &b.Qz, &b.Qt, &b.dYt, &b.dZt, &b.dY,
                   &b.dZ, &b.G, &b.work, &b.saved_dY, &b.saved_dZ, &b.sum_dY, &b.sum_dZ})
      m->resize(0, 0);
  schur_.reset();
  block_schur_.release();
  hkm_row_.resize(0);
}

void Solver::fill_result(Result& r, Status status, const std::string& message) {
  Info& info = r.info;
  Solution& sol = r.solution;
  const std::size_t nb = problem_.blocks.size();
  // psd(i): the i-th PSD block's matrix (no copies of the iterate: they would raise the peak).
  // The result is double; the extended-precision build rounds its iterate here (a no-op cast in
  // the double build).
  auto unpack = [&](auto&& psd, const Vec& lp, Real scale, std::vector<Eigen::MatrixXd>& out) {
    out.assign(nb, Eigen::MatrixXd());
    int offset = 0;
    for (std::size_t k = 0; k < nb; ++k) {
      const Block& b = problem_.blocks[k];
      if (b.kind == BlockKind::psd) {
        out[k] = (psd(static_cast<std::size_t>(block_index_[k])) * scale).template cast<double>();
      } else {
        out[k] = (lp.segment(offset, b.dim) * scale).template cast<double>().asDiagonal();
        offset += b.dim;
      }
    }
  };
  auto Y = [&](std::size_t i) -> const Mat& { return psd_[i].Y; };
  auto Z = [&](std::size_t i) -> const Mat& { return psd_[i].Z; };
  auto best_Y = [&](std::size_t i) -> const Mat& { return best_Y_[i]; };
  auto best_Z = [&](std::size_t i) -> const Mat& { return best_Z_[i]; };
  if (status == Status::primal_infeasible) {
    unpack(Y, lp_.y, 1.0 / f0y_, sol.primal_infeasibility_certificate);
    sol.certificate_residual = static_cast<double>(cert_primal_);
  } else if (status == Status::dual_infeasible) {
    const Real cx = problem_.c.dot(x_);
    sol.dual_infeasibility_certificate = (x_ / (-cx)).template cast<double>();
    sol.certificate_residual = static_cast<double>(cert_dual_);
  }
  const bool use_best = status != Status::solved && status != Status::primal_infeasible &&
                        status != Status::dual_infeasible && best_x_.size() == x_.size() && !best_Y_.empty();
  if (use_best || (psd_.empty() && best_x_.size() == x_.size() && status != Status::solved &&
                   status != Status::primal_infeasible && status != Status::dual_infeasible)) {
    unpack(best_Y, best_lpy_, 1.0 / best_tau_, sol.Y);
    unpack(best_Z, best_lpz_, 1.0 / best_tau_, sol.Z);
    sol.x = (best_x_ / best_tau_).template cast<double>();
  } else {
    unpack(Y, lp_.y, 1.0 / tau_, sol.Y);
    unpack(Z, lp_.z, 1.0 / tau_, sol.Z);
    sol.x = (x_ / tau_).template cast<double>();
  }
  info.dimacs = dimacs_of_result(problem_, sol);
  info.primal_objective = m_ > 0 ? problem_.c.dot(sol.x) : 0.0;
  double f0y = 0;
  for (const Entry& e : problem_.entries)
    if (e.matrix == 0) f0y += (e.row == e.col ? 1.0 : 2.0) * e.value * sol.Y[static_cast<std::size_t>(e.block)](e.row, e.col);
  info.dual_objective = f0y;
  info.status = judged_by_errors(status, largest_error(info.dimacs), settings_);
  info.message = message;
  info.schur_seconds = t_schur_;
  info.factor_seconds = t_factor_;
  info.step_seconds = t_step_;
  info.sparse_schur = sparse_schur_;
}

Result Solver::run() {
  const auto start = Clock::now();
  Result result;
  setup();
  Status status = Status::max_iterations;
  std::string message = "the iteration limit was reached";
  int iter = first_iteration_;
  int stalls = 0;
  Real previous_err = std::numeric_limits<Real>::infinity();
  Real previous_tau = 0;
  Real best_cert = std::numeric_limits<Real>::infinity();
  if (log_ && settings_.verbosity > 0) {
    const auto hkm_blocks = std::count_if(psd_.begin(), psd_.end(), [](const PsdBlock& b) { return b.hkm; });
    if (hkm_blocks > 0)
      *log_ << "     HKM direction on " << hkm_blocks << " block(s) of order >= " << settings_.hkm_order
            << " until the end game, NT on the others\n";
    *log_ << " it      primal obj        dual obj   p.infeas  d.infeas       gap        mu       tau     kappa   step\n";
  }
  Real last_alpha = 0;
  // Back to the iterate where τ was frozen (abandon_end_game), if that can still help: the stall
  // count starts afresh, and τ is not known to have settled.
  auto went_back = [&] {
    if (!abandon_end_game()) return false;
    stalls = 0;
    previous_err = std::numeric_limits<Real>::infinity();
    last_alpha = 0;
    return true;
  };
  for (;; ++iter) {
    const auto ts = Clock::now();
    residuals();
    const Real err = std::max({err1_, err3_, std::fabs(err5_), err6_});
    save_best(err);
    record_checkpoint(iter, err);
    if (log_ && settings_.verbosity > 0) {
      *log_ << std::setw(3) << iter << std::scientific << std::setprecision(8) << std::setw(16) << pobj_
            << std::setw(16) << dobj_ << std::setprecision(2) << std::setw(10) << err1_ << std::setw(10) << err3_
            << std::setw(10) << err5_ << std::setw(10) << mu_ << std::setw(10) << tau_ << std::setw(10) << kappa_
            << std::defaultfloat << std::setw(7) << std::setprecision(3) << last_alpha << '\n';
    }
    t_step_ += seconds_since(ts);
    if (err <= settings_.tolerance) {
      status = Status::solved;
      message = "all errors are below the tolerance";
      break;
    }
    if (cert_primal_ <= settings_.infeasibility_tolerance) {
      status = Status::primal_infeasible;
      message = "found Y >= 0 with <F0,Y> = 1 and A(Y) = 0 within the tolerance";
      break;
    }
    if (cert_dual_ <= settings_.infeasibility_tolerance) {
      status = Status::dual_infeasible;
      message = "found x with c'x = -1 and sum x_i F_i >= 0 within the tolerance";
      break;
    }
    if (iter >= settings_.max_iterations) break;
    if (settings_.time_limit_seconds > 0 && seconds_since(start) > settings_.time_limit_seconds) {
      status = Status::time_limit;
      message = "the time limit was reached";
      break;
    }
    // Stop when the errors have not improved by a tenth for kStallIterations iterations.
    // (An infeasible problem's normalized errors grow as τ → 0; its certificates improve.)
    const Real cert = std::min(cert_primal_, cert_dual_);
    const bool cert_progress = cert < 0.9 * best_cert;
    best_cert = std::min(best_cert, cert);
    if (err < 0.9 * previous_err || cert_progress) stalls = 0;
    else ++stalls;
    // An end game that stalls, or whose errors grow tenfold past those where it started, is
    // abandoned.
    const bool end_game_ruined = fixed_tau_ && end_game_start_ && err > 10 * end_game_start_->err;
    if ((stalls >= kStallIterations || end_game_ruined) && went_back()) continue;
    if (stalls >= kStallIterations) {
      status = Status::numerical_error;
      message = "no progress in " + std::to_string(kStallIterations) + " iterations";
      break;
    }
    previous_err = std::min(previous_err, err);
    // End game.  Near the optimum of a feasible problem the embedding's Newton system is
    // nearly singular along its ray (x, Y, Z, τ, κ) ↦ t·(x, Y, Z, τ, κ): dτ grows and the
    // directions lose digits.  Once the normalized errors are small and κ is negligible, τ is
    // frozen and κ dropped: the rest is an infeasible-start method on the normalized problem.
    // τ must have settled: a τ still shrinking means an ill-posed problem (an optimum at
    // infinity or no interior), where freezing it would stop progress for good.
    // A step of at least 0.1 is needed for that to say anything: after a failed direction and a
    // tiny step τ stands still although it is still on its way to 0 (hinf1: a step of 0.004,
    // then a frozen τ and an objective gap stuck at 6e-6).
    const bool tau_settled = tau_ >= 0.9 * previous_tau && last_alpha >= 0.1;
    previous_tau = tau_;
    const bool end_game_allowed = !fixed_tau_ && !end_game_barred_ && settings_.end_game_tolerance > 0;
    if (end_game_allowed && err <= settings_.end_game_tolerance && tau_settled &&
        kappa_ / tau_ <= settings_.end_game_tolerance * (1 + std::fabs(pobj_))) {
      freeze_tau("");
      stalls = 0;
    }

    const auto t1 = Clock::now();
    scaling();
    t_step_ += seconds_since(t1);
    assemble_schur();
    const auto tf = Clock::now();
    const bool factored = schur_->factor();
    // In the end game dτ = 0: the τ elimination (two solves and three congruences per block,
    // a sixth of a large block's iteration) is not needed.
    if (factored && !fixed_tau_) prepare_tau_elimination();
    t_factor_ += seconds_since(tf);
    if (!factored || (!fixed_tau_ && !q_.allFinite())) {
      if (went_back()) continue;
      status = Status::numerical_error;
      message = "the Schur complement could not be factored";
      break;
    }
    const auto t2 = Clock::now();
    const double factor_before = t_factor_;
    // Predictor (affine scaling): G = −Λ, rτ = −τκ, η = 1.
    for (auto& b : psd_) {
      if (b.hkm) {
        b.G = -b.Y;  // H = −Y
        continue;
      }
      b.G.setZero(b.n, b.n);
      b.G.diagonal() = -b.lambda;
    }
    lp_.g = -lp_.lambda;
    direction(1.0, -tau_ * kappa_, true);
    // The end game, early: near the optimum, with τ settled, the embedding's direction has lost
    // its digits (its dual residual would grow, not shrink) before the errors reached
    // end_game_tolerance.  Taking such a step ruins the iterate (hinf9: ‖rp‖ 5e-8 → 4e-6 →
    // 3e-2, ending at 5e-5); the end game's direction for the same iterate is still accurate
    // (hinf9 then reaches 2.3e-9).  Not while τ is still shrinking: freezing it there stops
    // progress for good (hinf1 1.4e-8 → 3.9e-6, qap6 8.2e-9 → 6.0e-6).  κ must be negligible as
    // for the normal entry, at the early entry's own scale.
    // (end_game_allowed was read before the normal entry: fixed_tau_ is checked again.)
    if (dual_direction_lost_ && end_game_allowed && !fixed_tau_ && err <= kLostDirectionEndGame && tau_settled &&
        kappa_ / tau_ <= kLostDirectionEndGame * (1 + std::fabs(pobj_))) {
      freeze_tau(" (the embedding's direction lost its digits)");  // scaling and M stay valid
      stalls = 0;
      direction(1.0, 0.0, true);  // G = −Λ as set above: direction() only reads it
    }
    // A failed solve (CHOLMOD fills the vector with NaN) must not reach take_step: an LP entry
    // that is NaN passes its positivity test.  (Outside the end game q's check above sees it.)
    if (!dx_.allFinite()) {
      status = Status::numerical_error;
      message = "the Newton direction is not finite";
      break;
    }
    symmetrize_direction();
    const Real alpha_a = std::min<Real>(1.0, max_step());
    Real mu_a = (tau_ + alpha_a * dtau_) * (kappa_ + alpha_a * dkappa_);
    for (auto& b : psd_) {
      if (b.hkm) {  // ⟨Y + α dY, Z + α dZ⟩, without n×n temporaries
        const auto y = b.Y.reshaped(), z = b.Z.reshaped(), dy = b.dY.reshaped(), dz = b.dZ.reshaped();
        mu_a += y.dot(z) + alpha_a * (dy.dot(z) + y.dot(dz)) + alpha_a * alpha_a * dy.dot(dz);
        continue;
      }
      // ⟨Λ + α dỸ, Λ + α dZ̃⟩
      mu_a += alpha_a * alpha_a * (b.dYt.array() * b.dZt.array()).sum() +
              (b.lambda.array() * (b.lambda.array() + alpha_a * (b.dYt.diagonal() + b.dZt.diagonal()).array())).sum();
    }
    mu_a += ((lp_.lambda + alpha_a * lp_.dyt).array() * (lp_.lambda + alpha_a * lp_.dzt).array()).sum();
    mu_a /= (nu_ + (fixed_tau_ ? 0.0 : 1.0));
    Real sigma = std::clamp<Real>(std::pow(std::max<Real>(mu_a, 0.0) / mu_, 3.0), 0.0, 1.0);
    // In the end game μ is not driven below the level where complementarity is a tenth of the
    // tolerance (err6 = ν μ / (τ² (1 + |cᵀx| + |⟨F₀,Y⟩|))): pushing it further only makes W, and
    // with it M, worse conditioned, and the dual equality — which the direction meets only
    // through M — then stalls or grows (control2, hinf1).  The steps go to feasibility instead.
    if (fixed_tau_) {
      const Real mu_floor = 0.1 * settings_.tolerance * tau_ * tau_ * (1 + std::fabs(pobj_) + std::fabs(dobj_)) / nu_;
      sigma = std::clamp<Real>(std::max<Real>(sigma, mu_floor / mu_), 0.0, 1.0);
    }
    // Corrector: Λ∘(dỸ + dZ̃) = σμI − Λ² − w·dỸₐ∘dZ̃ₐ, with w = 1 (Mehrotra).  When the
    // second-order term makes the step much shorter than the predictor's, it is retried with
    // w = 0 (pure centring) and the longer of the two steps is kept.
    const Real rtau_center = sigma * mu_ - tau_ * kappa_;
    const Real second_tau = dtau_ * dkappa_;
    // dỸ∘dZ̃ = (dỸ dZ̃ + (dỸ dZ̃)ᵀ)/2 (both factors are symmetric), held in work: the directions
    // do not use it, and take_step, which does, comes after both correctors.
    for (auto& b : psd_) {
      b.work.resize(b.n, b.n);
      if (b.hkm) {  // sym(dYₐ dZₐ Z⁻¹)
        symmetric_triple_product(b.dY, b.dZ, b.Zinv, b.hkm_work, b.work);
        continue;
      }
      with_size(b.n, [&](auto size) {
        constexpr int N = decltype(size)::value;
        auto corr = view<N>(b.work);
        product<N, false, false>(view<N>(b.dYt), view<N>(b.dZt), corr);
        if constexpr (N == Eigen::Dynamic) corr = (0.5 * (corr + corr.transpose())).eval();
        else corr = 0.5 * (corr + corr.transpose()).eval();
      });
    }
    lp_.corr = lp_.dyt.cwiseProduct(lp_.dzt);
    // Separate step lengths are considered far from the optimum only, for a direction with
    // dτ/τ > −η (below); only there are the corrector's steps searched per side.
    const bool separable_here = settings_.separate_step_lengths && !fixed_tau_ && err > settings_.end_game_tolerance;
    auto separable = [&] { return separable_here && dtau_ > -(1.0 - sigma) * tau_; };
    auto corrector = [&](Real w) {
      for (auto& b : psd_) {
        if (b.hkm) {  // H = σμZ⁻¹ − Y − w·sym(dYₐ dZₐ Z⁻¹)
          b.G = (sigma * mu_) * b.Zinv - b.Y - w * b.work;
          continue;
        }
        b.G.resize(b.n, b.n);
        for (int j = 0; j < b.n; ++j)
          for (int i = 0; i < b.n; ++i) {
            const Real rc = (i == j ? sigma * mu_ - b.lambda[i] * b.lambda[i] : 0.0) - w * b.work(i, j);
            b.G(i, j) = 2.0 * rc / (b.lambda[i] + b.lambda[j]);
          }
      }
      lp_.g = ((sigma * mu_ - lp_.lambda.array().square() - w * lp_.corr.array()) / lp_.lambda.array()).matrix();
      direction(fixed_tau_ ? 1.0 : 1.0 - sigma, rtau_center - w * second_tau, false);
      symmetrize_direction();
      return max_step(separable());
    };
    Real step = corrector(1.0);
    Real step_y = step_y_, step_z = step_z_;
    if (std::min<Real>(1.0, step) < 0.5 * alpha_a) {
      save_direction();
      const Real centring = corrector(0.0);
      if (centring <= step) restore_direction();
      else step = centring, step_y = step_y_, step_z = step_z_;
    }
    // Far from the optimum the fraction to the boundary grows with the step, 0.9 + 0.09·min(1, α)
    // with the defaults (a variant of SDPT3's rule, which takes the previous iteration's steps
    // for α; here α is this direction's step to the boundary): a short step to the boundary
    // means a direction that points at it nearby, and going 99 % of the way there leaves the
    // next direction no room.  Near the optimum (all errors below end_game_tolerance) the full step_fraction: the
    // last steps must reach feasibility, and with the shorter fraction the graph-partition
    // tests (no interior) kept shrinking τ, never started the end game and stopped at 2.6e-7.
    const Real short_fraction = std::min(settings_.short_step_fraction, settings_.step_fraction);
    auto step_taken = [&](Real to_boundary) {
      const Real fraction = err <= settings_.end_game_tolerance ? settings_.step_fraction
                                                                : short_fraction + (settings_.step_fraction - short_fraction) *
                                                                                       std::min<Real>(1.0, to_boundary);
      return std::min<Real>(1.0, fraction * to_boundary);
    };
    Real alpha = step_taken(step);
    Real alpha_y = alpha, alpha_z = alpha;
    // Separate steps for the two sides, far from the optimum (the rule the SDPT3 guide gives for
    // its homogeneous algorithm; docs/sdp.md, "Separate step lengths").  A side's normalized residual shrinks
    // by (1 − ηα)/(1 + α dτ/τ) at its step α, which falls with α when dτ/τ > −η: each side is
    // then better off with its own longer step.  Taken when one side's step is at least
    // kSeparateStepRatio times the other's, the normalized complementarity does not grow, and
    // the normalized objective gap ends no larger than at the common step (without the gap test
    // qap6 reached feasibility with its gap stuck at 2.5e-6).
    if (separable()) {
      const Real ay = step_taken(step_y), az = step_taken(step_z);
      if (std::max(ay, az) >= kSeparateStepRatio * std::min(ay, az) &&
          scaled_complementarity(ay, az) <= (yz_ + tau_ * kappa_) / (tau_ * tau_)) {
        Vec ay_dy;  // A(dY), unused: direction_products gives ⟨F₀, dY⟩ with it
        Real f0dy = 0;
        direction_products(ay_dy, f0dy);
        if (normalized_gap_after(ay, az, f0dy) <= normalized_gap_after(alpha, alpha, f0dy)) alpha_y = ay, alpha_z = az;
      }
    }
    bool moved = false;
    for (int tries = 0; tries < 30 && alpha_y > 1e-12 && alpha_z > 1e-12; ++tries, alpha_y *= 0.7, alpha_z *= 0.7)
      if (take_step(alpha_y, alpha_z)) {
        moved = true;
        break;
      }
    t_step_ += seconds_since(t2) - (t_factor_ - factor_before);  // solves count as factor time
    last_alpha = moved ? std::min(alpha_y, alpha_z) : 0.0;
    if (!moved) {
      status = Status::numerical_error;
      message = "no step keeps the iterate positive definite";
      break;
    }
  }
  result.info.iterations = iter;
  release_workspace();
  fill_result(result, status, message);
  result.info.seconds = seconds_since(start);
  return result;
}

}  // namespace
}  // namespace TRAILERCERT_SDP_PRECISION
}  // namespace detail

namespace detail {
inline namespace TRAILERCERT_SDP_PRECISION {  // this build's solve (real.hpp)
Result solve_in_precision(const Problem& problem, const Settings& settings, std::ostream* log, const Iterate* start,
                          Iterate* checkpoint) {
  Solver solver(problem, settings, log, start, checkpoint);
  return solver.run();
}
// The DIMACS errors of a (double) solution evaluated in this build's precision: solve() scores
// the double and the extended result by the same evaluator before it keeps one.
std::array<double, 6> dimacs_in_precision(const Problem& problem, const Solution& solution) {
  return dimacs_of_result(problem, solution);
}
}  // namespace TRAILERCERT_SDP_PRECISION
}  // namespace detail

#ifndef TRAILERCERT_SDP_EXTENDED
namespace {
// Settings::extended_max_work's estimate: m³ + Σ (m²n² + n³) over the PSD blocks, + m²·(LP size).
double extended_precision_work(const Problem& problem) {
  const double m = problem.num_variables;
  double work = m * m * m;
  for (const Block& b : problem.blocks) {
    const double n = b.dim;
    work += b.kind == BlockKind::psd ? m * m * n * n + n * n * n : m * m * n;
  }
  return work;
}
}  // namespace

std::array<double, 6> dimacs_errors(const Problem& problem, const Vec& x, const std::vector<Mat>& Z,
                                    const std::vector<Mat>& Y) {
  const int m = problem.num_variables;
  const std::size_t nb = problem.blocks.size();
  if (std::string why = problem.validate(); !why.empty()) throw std::invalid_argument("dimacs_errors: " + why);
  if (x.size() != m || Z.size() != nb || Y.size() != nb)
    throw std::invalid_argument("dimacs_errors: x must have num_variables entries, Z and Y one matrix per block");
  for (std::size_t k = 0; k < nb; ++k) {
    const Eigen::Index n = problem.blocks[k].dim;
    if (Z[k].rows() != n || Z[k].cols() != n || Y[k].rows() != n || Y[k].cols() != n)
      throw std::invalid_argument("dimacs_errors: block " + std::to_string(k) + " must be " + std::to_string(n) +
                                  "x" + std::to_string(n));
  }
  return dimacs_errors_of_valid(problem, x, Z, Y);
}

namespace {
// The solve proper (the problem and settings validated): double, and extended precision again
// when that falls short (Settings::precision).  Times from `start`.
Result solve_unreduced(const Problem& problem, const Settings& settings, std::ostream* log, Clock::time_point start) {
  auto finish = [&](Result r, bool extended) {
    r.info.extended_precision = extended;
    r.info.seconds = seconds_since(start);
    return r;
  };
  if (settings.precision == Precision::extended)
    return finish(detail::extended::solve_in_precision(problem, settings, log, nullptr, nullptr), true);
  // A checkpoint only where a retry may follow: it holds a copy of the iterate.
  const bool may_retry =
      settings.precision == Precision::automatic && extended_precision_work(problem) <= settings.extended_max_work;
  detail::Iterate checkpoint;
  Result result = detail::standard::solve_in_precision(problem, settings, log, nullptr, may_retry ? &checkpoint : nullptr);
  // Short of the tolerance by the arithmetic, not by a limit the caller set: an iteration limit
  // can end as solved-inaccurate too (the best iterate's errors decide the status).
  const bool short_of_tolerance =
      (result.info.status == Status::solved_inaccurate || result.info.status == Status::numerical_error) &&
      result.info.iterations < settings.max_iterations;
  if (!may_retry || !short_of_tolerance) return finish(std::move(result), false);
  // The retry gets what is left of the time limit (none left: the double result stands).
  Settings again = settings;
  if (settings.time_limit_seconds > 0) {
    again.time_limit_seconds = settings.time_limit_seconds - seconds_since(start);
    if (!(again.time_limit_seconds > 0)) return finish(std::move(result), false);
  }
  const detail::Iterate* warm = checkpoint.iteration >= 0 ? &checkpoint : nullptr;
  if (log && settings.verbosity > 0) {
    *log << "     " << to_string(result.info.status) << " in double precision: solving again in extended precision";
    if (warm) *log << ", from iteration " << warm->iteration << " (largest error " << warm->err << ")";
    *log << '\n';
  }
  // The largest error, by the extended evaluator for both results (the double one's own
  // errors, evaluated in double, carry that evaluation's rounding).
  auto worst = [&](const Solution& solution) {
    return largest_error(detail::extended::dimacs_in_precision(problem, solution));
  };
  Result extended;
  try {
    extended = detail::extended::solve_in_precision(problem, again, log, warm, nullptr);
  } catch (const std::exception& e) {  // e.g. bad_alloc: long double doubles the iterate's memory
    result.info.message += std::string(" (extended precision failed: ") + e.what() + ")";
    return finish(std::move(result), false);
  }
  const double worst_double = worst(result.solution), worst_extended = worst(extended.solution);
  const bool better = worst_extended < worst_double && extended.info.status != Status::primal_infeasible &&
                      extended.info.status != Status::dual_infeasible;
  std::ostringstream tried;
  tried << to_string(extended.info.status) << ", largest error " << worst_extended;
  if (log && settings.verbosity > 0)
    *log << "     extended precision: " << tried.str() << (better ? " (kept)" : " (the double result is kept)") << '\n';
  if (!better) {
    result.info.message += " (extended precision tried: " + tried.str() + ")";
    return finish(std::move(result), false);
  }
  extended.info.message += " (in extended precision; in double: " + result.info.message + ")";
  return finish(std::move(extended), true);
}
}  // namespace

bool may_use_system_libraries(const Shape& shape, const Settings& settings) {
  if (!detail::kSystemLibraries) return false;
  // A large block's kernels, and in every precision its λmin in the double DIMACS evaluation
  // (dimacs_errors, which the lifting of a facially reduced result calls).
  if (std::any_of(shape.blocks.begin(), shape.blocks.end(),
                  [](const Block& b) { return b.kind == BlockKind::psd && b.dim >= detail::kLapackOrder; }))
    return true;
  if (settings.precision == Precision::extended) return false;  // dense Schur complements on Eigen
  if (settings.linear_solver == LinearSolver::sparse) return true;
  // The dense Schur complement goes to LAPACK from kLapackSchurOrder rows, the automatic choice
  // considers CHOLMOD from kSparseSchurVariables (facial reduction only removes variables).
  return shape.num_variables >= std::min<Eigen::Index>(detail::kLapackSchurOrder, detail::kSparseSchurVariables);
}

bool may_choose_sparse_schur(const Problem& problem, const Settings& settings) {
  if (!detail::kSystemLibraries || settings.precision == Precision::extended) return false;  // dense on Eigen
  const int m = problem.num_variables;
  if (m == 0) return false;  // nothing to factor
  if (settings.linear_solver != LinearSolver::automatic) return settings.linear_solver == LinearSolver::sparse;
  if (m < detail::kSparseSchurVariables) return false;
  // The variables (F₀ left out) of each PSD block and of each LP entry, as Solver::setup
  // groups them, on the problem as given.
  std::vector<int> group_of(problem.blocks.size(), 0);
  int groups = 0;
  for (std::size_t k = 0; k < problem.blocks.size(); ++k) {
    group_of[k] = groups;
    groups += problem.blocks[k].kind == BlockKind::psd ? 1 : problem.blocks[k].dim;
  }
  std::vector<std::vector<int>> variables(static_cast<std::size_t>(groups));
  for (const Entry& e : problem.entries) {
    if (e.value == 0.0 || e.matrix == 0) continue;
    const bool psd = problem.blocks[static_cast<std::size_t>(e.block)].kind == BlockKind::psd;
    variables[static_cast<std::size_t>(group_of[static_cast<std::size_t>(e.block)] + (psd ? 0 : e.row))].push_back(e.matrix - 1);
  }
  const double dense_enough = settings.sparse_density_threshold * (0.5 * double(m) * double(m + 1));
  return detail::sparse_schur_pattern(variables, dense_enough).has_value();
}

Result solve(const Problem& problem, const Settings& settings, std::ostream* log) {
  std::string why;
  if (!settings.IsValid(&why)) throw std::invalid_argument("invalid SDP settings: " + why);
  if (why = problem.validate(); !why.empty()) throw std::invalid_argument("invalid SDP problem: " + why);
  const auto start = Clock::now();
  std::optional<detail::FaceReduction> face;
  if (settings.facial_reduction) face = detail::find_face_reduction(problem);
  if (!face) return solve_unreduced(problem, settings, log, start);
  // Facial reduction (docs/sdp.md): the problem on the face, its result lifted back and judged
  // by the original problem's errors.  One face: a face inside it is solved as it is (each lift
  // rounds the errors again, and the x it sets grows like 1/δ where the optimum is not attained).
  const bool verbose = log && settings.verbosity > 0;
  const std::string name = std::to_string(face->variable + 1);
  if (verbose)
    *log << "     facial reduction: c" << name << " = 0 and F" << name << (face->sign > 0 ? " >= 0" : " <= 0")
         << " (rank " << face->rank << "): Y lies in a face; solving without x" << name << '\n';
  // The time left of the limit, at least a trace (0 would mean none).
  auto time_left = [&] {
    Settings left = settings;
    if (settings.time_limit_seconds > 0)
      left.time_limit_seconds = std::max(settings.time_limit_seconds - seconds_since(start), 1e-9);
    return left;
  };
  // To half the tolerance on the face: lifting a solution rounds its errors again (a large xᵢ;
  // a generated gpp124 at 9.999e-9 on the face had 1.003e-8 lifted).
  Settings on_face = time_left();
  on_face.tolerance = 0.5 * settings.tolerance;
  on_face.facial_reduction = false;
  const Result reduced = solve(face->reduced, on_face, log);
  const Status before = reduced.info.status;
  std::optional<Result> lifted;
  std::string why_not;
  if (before == Status::dual_infeasible) {
    why_not = "on the face: dual-infeasible, a certificate that is not lifted";
  } else {
    lifted = detail::lift_result(problem, *face, reduced);
    lifted->info.facial_reductions = 1;
    const double worst = largest_error(lifted->info.dimacs);
    if (before == Status::primal_infeasible) {
      if (!(lifted->solution.certificate_residual <= settings.infeasibility_tolerance))
        why_not = "the lifted certificate's residual is above the tolerance";
    } else {
      const Status after = judged_by_errors(before, worst, settings);
      lifted->info.status = after;
      // Worse than on the face (or a face that failed by itself): the problem as given, too.
      const bool worse = (before == Status::solved && after != Status::solved) ||
                         (before == Status::solved_inaccurate && after != Status::solved && after != Status::solved_inaccurate) ||
                         before == Status::numerical_error;
      if (worse) {
        std::ostringstream s;
        s << "on the face: " << to_string(before) << "; lifted: " << to_string(after) << ", largest error " << worst;
        why_not = s.str();
      }
    }
    lifted->info.message += " (after facial reduction: x" + name + " removed)";
    if (lifted->info.status != before) {
      std::ostringstream s;
      s << "; lifted to the original problem: " << to_string(lifted->info.status) << ", largest error " << worst;
      lifted->info.message += s.str();
    }
    lifted->info.seconds = seconds_since(start);
    if (why_not.empty()) return std::move(*lifted);
  }
  // The original problem, as if there were no face, in the time left; the lifted result
  // instead only if it is not an infeasibility claim and has the smaller largest error.
  if (verbose) *log << "     facial reduction given up (" << why_not << "): solving the original problem\n";
  // (Timed from now: its extended retry takes what is left of this limit, counted from its start.)
  Result plain = solve_unreduced(problem, time_left(), log, Clock::now());
  plain.info.seconds = seconds_since(start);
  const Status p = plain.info.status;
  if (lifted && lifted->info.status != Status::primal_infeasible && p != Status::solved &&
      p != Status::primal_infeasible && p != Status::dual_infeasible &&
      largest_error(lifted->info.dimacs) < largest_error(plain.info.dimacs)) {
    std::ostringstream s;
    s << " (the problem as given: " << to_string(p) << ", largest error " << largest_error(plain.info.dimacs) << ")";
    lifted->info.message += s.str();
    lifted->info.seconds = seconds_since(start);
    return std::move(*lifted);
  }
  plain.info.message += " (facial reduction tried: " + why_not + ")";
  return plain;
}
#endif

}  // namespace trailercert::sdp
