// trailercert::sdp — our primal–dual interior-point solver for block-diagonal semidefinite
// programs.  Self-contained: Eigen and CHOLMOD only, nothing else of trailercert.
//
// The standard form is SDPA's (docs/sdp.md has the derivations):
//
//   primal   minimize   cᵀx                      over x ∈ Rᵐ (free: never split into ±)
//            subject to Z = Σᵢ xᵢ Fᵢ − F₀ ⪰ 0      (Z block-diagonal: PSD blocks, an LP block)
//   dual     maximize   ⟨F₀, Y⟩
//            subject to ⟨Fᵢ, Y⟩ = cᵢ (i = 1..m),   Y ⪰ 0
//
// The primal is the LMI problem synthesis writes (x are the decision variables); the dual is
// the equality form.  "primal infeasible" means no x makes the LMI hold, exactly as SDPA names
// it (SDPLIB's infp1); the certificate is a Y ⪰ 0 with ⟨Fᵢ, Y⟩ = 0 and ⟨F₀, Y⟩ = 1.
//
// Use:
//   trailercert::sdp::Problem problem = trailercert::sdp::read_sdpa("file.dat-s");
//   trailercert::sdp::Settings settings;            // settings.IsValid(&why) before use
//   trailercert::sdp::Result r = trailercert::sdp::solve(problem, settings);
//   if (r.info.status == Status::solved) use(r.solution.x);
//   std::cout << r.info.FullReport();
//
// Method: homogeneous self-dual embedding, Nesterov–Todd scaling, Mehrotra predictor–corrector,
// exact step to the boundary of every block, every iterate confirmed by Cholesky; the Schur
// complement is assembled block by block from the sparse Fᵢ and factored densely (Eigen; LAPACK
// from 200 rows on) or sparsely (CHOLMOD) with regularization and iterative refinement.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace trailercert::sdp {

// ---------------------------------------------------------------------------------- problem

enum class BlockKind { psd, lp };  // lp: a diagonal block, i.e. n nonnegative scalars

struct Block {
  BlockKind kind = BlockKind::psd;
  int dim = 0;  // n: an n×n PSD matrix, or n LP scalars
};

// One nonzero of the upper triangle (row ≤ col, 0-based) of block `block` of F_matrix
// (matrix 0 is F₀, matrix i ≥ 1 multiplies xᵢ).
struct Entry {
  int matrix = 0;
  int block = 0;
  int row = 0;
  int col = 0;
  double value = 0.0;
};

struct Problem {
  int num_variables = 0;        // m
  std::vector<Block> blocks;    // the block structure of Z and Y
  Eigen::VectorXd c;            // the primal objective, size m
  std::vector<Entry> entries;   // F₀..Fₘ, any order, each (matrix, block, row, col) at most once

  // Adds Fₖ[block](row, col) = Fₖ[block](col, row) = value; row/col may be given in either order.
  void add(int matrix, int block, int row, int col, double value);

  // Empty when the problem is well formed; otherwise a message naming the rule broken.
  [[nodiscard]] std::string validate() const;
};

// A malformed problem or file.  `line` is 1-based, 0 when not from a file.
class FormatError : public std::runtime_error {
 public:
  FormatError(std::string source, long line, const std::string& reason);
  const std::string& source() const { return source_; }
  long line() const { return line_; }

 private:
  std::string source_;
  long line_;
};

// SDPA sparse format (.dat-s).  The reader accepts the usual punctuation ({ } ( ) ,), comment
// lines before the header, entries in either triangle; it rejects wrong counts, out-of-range
// indices, non-numbers, non-finite values, truncated files and an entry given twice (also as
// its mirror), each with the line number.  The writer round-trips every double exactly.
Problem read_sdpa(const std::string& path);
Problem parse_sdpa(const std::string& text, const std::string& source_name = "<text>");

// The size of a problem: m and the block structure.
struct Shape {
  int num_variables = 0;
  std::vector<Block> blocks;
};
// An SDPA file's shape from its header alone: the file is read only as far as the block sizes
// (a few lines of any file), with read_sdpa's errors for those lines.
Shape read_sdpa_shape(const std::string& path);
std::string format_sdpa(const Problem& problem);
void write_sdpa(const Problem& problem, const std::string& path);  // atomic: temp + rename

// --------------------------------------------------------------------------------- settings

enum class LinearSolver { automatic, dense, sparse };  // Schur complement factorization

// Floating-point precision of the iterations (docs/sdp.md, "Extended precision").  Extended is
// long double: x87 extended precision on x86-64 (a 64-bit significand against double's 53), on
// Eigen's kernels and dense Schur complements only, 5–30 times the time of double.
enum class Precision {
  automatic,  // double; solved again in extended precision when that ends short of the tolerance
              // (solved-inaccurate, numerical-error; not at the iteration or time limit) and the
              // problem is small (extended_max_work), from the double run's first iterate with
              // errors <= 1e-5 (from scratch without one).  Of the two results the one with the
              // smaller largest DIMACS error (both evaluated in extended precision) is returned;
              // an infeasibility found only by the retry is not taken.
  standard,   // double only
  extended,   // extended only
};

struct Settings {
  double tolerance = 1e-8;             // all six DIMACS errors below this: solved
  double inaccurate_tolerance = 1e-6;  // ... below this when progress stops: solved-inaccurate
  double infeasibility_tolerance = 1e-8;  // certificate residual, relative to its objective
  int max_iterations = 100;
  double time_limit_seconds = 0.0;     // 0: none
  double step_fraction = 0.99;         // fraction of the step to the boundary, for a full step
  // ... as the step to the boundary goes to 0 (linear between; at most step_fraction), while
  // the errors are above end_game_tolerance (all the way when that is 0); below, step_fraction.
  double short_step_fraction = 0.9;
  double end_game_tolerance = 1e-5;    // freeze τ below this error (0: never; docs/sdp.md)
  // Above end_game_tolerance, let Y and (x, Z) take separate steps when one side's is at least
  // 1.5 times the other's and the normalized complementarity and gap do not suffer (docs/sdp.md,
  // "Separate step lengths"); false: one common step throughout.
  bool separate_step_lengths = true;
  // Before the solve, restrict Y to a face when a constraint certifies one: cᵢ = 0 and Fᵢ
  // semidefinite, so that ⟨Fᵢ, Y⟩ = 0 puts Y in null(Fᵢ) and Y has no interior (SDPLIB's gpp).
  // The problem without xᵢ, on that face, is solved instead and its result lifted back, xᵢ
  // chosen to make Z ⪰ 0; the errors are those of the original problem (docs/sdp.md, "Facial
  // reduction").  One face per solve: a face inside it is solved as it is.
  bool facial_reduction = true;
  LinearSolver linear_solver = LinearSolver::automatic;
  double sparse_density_threshold = 0.2;  // automatic: CHOLMOD when the Schur pattern is sparser
  // PSD blocks of at least this order take the HKM direction instead of NT's until the end game
  // (0: none, NT everywhere; docs/sdp.md).  48: theta1's 50×50 block 17 % faster than with NT,
  // generated max-cut and theta problems of order 48–60 10–35 %; below, NT's fewer iterations win.
  int hkm_order = 48;
  Precision precision = Precision::automatic;
  // automatic: the largest problem solved again in extended precision, in estimated multiply–adds
  // of one iteration, m³ + Σ over the PSD blocks of (m²n² + n³) + m²·(LP block size) (m
  // variables, blocks of order n):
  // 2e7, a second or so in extended precision.  SDPLIB's hinf problems are 1.7e4.
  double extended_max_work = 2e7;
  int verbosity = 0;                   // 0 silent, 1 a line per iteration on the log stream

  // True when usable; otherwise false and *reason (if given) names the field, value and rule.
  bool IsValid(std::string* reason = nullptr) const;
};

// ----------------------------------------------------------------------------------- result

enum class Status {
  solved,
  solved_inaccurate,
  primal_infeasible,   // the LMI has no solution; Solution::primal_infeasibility_certificate
  dual_infeasible,     // the primal is unbounded;  Solution::dual_infeasibility_certificate
  max_iterations,
  time_limit,
  numerical_error,
};
std::string to_string(Status status);  // "solved", "solved-inaccurate", "primal-infeasible", …

struct Solution {
  Eigen::VectorXd x;               // primal variables
  std::vector<Eigen::MatrixXd> Z;  // primal slack per block (LP: diagonal); Σ xᵢFᵢ − F₀ up to DIMACS error 3
  std::vector<Eigen::MatrixXd> Y;  // dual matrix per block (LP blocks: diagonal)
  // Set with primal_infeasible: Y ⪰ 0, ⟨F₀,Y⟩ = 1, ‖(⟨Fᵢ,Y⟩)ᵢ‖ ≤ residual.
  std::vector<Eigen::MatrixXd> primal_infeasibility_certificate;
  // Set with dual_infeasible: cᵀx = −1 and Σ xᵢFᵢ ⪰ 0 up to the residual.
  Eigen::VectorXd dual_infeasibility_certificate;
  double certificate_residual = 0.0;
};

struct Info {
  Status status = Status::numerical_error;
  double primal_objective = 0.0;  // cᵀx
  double dual_objective = 0.0;    // ⟨F₀, Y⟩
  // The six DIMACS errors, CSDP's normalization (1 + max-norm), in order: dual-equality
  // infeasibility, λmin(Y), LMI residual, λmin(Z), objective gap, complementarity ⟨Z,Y⟩.
  std::array<double, 6> dimacs{};
  int iterations = 0;             // of the solve whose result this is (Settings::precision; a
                                  // retry counts the double iterations before its start too)
  double seconds = 0.0;           // wall time of solve(), a retry in extended precision included
  double schur_seconds = 0.0;     // forming the Schur complement
  double factor_seconds = 0.0;    // factoring and solving it
  double step_seconds = 0.0;      // scaling, directions, step lengths, Cholesky checks (the
                                  // three phases: of the solve whose result this is)
  bool sparse_schur = false;      // CHOLMOD was used
  bool extended_precision = false;  // the result is the extended-precision solve's (Settings::precision)
  int facial_reductions = 0;        // 1 when solved on a face (Settings::facial_reduction), else 0
  std::string message;            // why it stopped, in words

  std::string FullReport() const;
};

struct Result {
  Solution solution;
  Info info;
};

// Solves `problem`.  Throws std::invalid_argument when the settings are invalid or the problem
// is malformed; numerical trouble is reported in info.status, never thrown.
Result solve(const Problem& problem, const Settings& settings = {}, std::ostream* log = nullptr);

// Whether solving a problem of this shape with these settings can call BLAS, LAPACK or METIS:
// a PSD block of order 64 or more (its dense kernels and eigenvalues, in any precision), and
// except in extended precision alone 200 variables or more (the Schur complement factored by
// LAPACK or by CHOLMOD, whose supernodal factorization and ordering use them) or CHOLMOD by
// request (LinearSolver::sparse).  The
// standalone trailercert-sdp, linked fully statically, hands such problems to the executable
// that can load those libraries when it has no BLAS of its own (docs/cli.md); the rest never
// touch them.
bool may_use_system_libraries(const Shape& shape, const Settings& settings);

// Whether solving `problem` with these settings may factor its Schur complement by CHOLMOD:
// on request (LinearSolver::sparse), or, from 200 variables on, where the automatic choice
// finds M's pattern (the pairs of variables that share a PSD block or an LP entry) sparser than
// Settings::sparse_density_threshold; never in extended precision alone, nor without
// variables.  The set-up's rule, applied to the problem as given (a valid one: validate()):
// after a facial reduction (Settings::facial_reduction) the solver decides on a problem with
// fewer variables and blocks, and may decide otherwise.  The static trailercert-sdp with
// OpenBLAS linked in hands these problems over after the parse, before the solver is set up
// (docs/cli.md); a sparse M it did not predict it hands over at the first CHOLMOD call.
bool may_choose_sparse_schur(const Problem& problem, const Settings& settings);

// The six DIMACS errors (Info::dimacs) of a candidate (x, Z, Y) for `problem`.  An LP block's
// matrices are read as the diagonal matrices they are (its λmin is its smallest diagonal entry).
std::array<double, 6> dimacs_errors(const Problem& problem, const Eigen::VectorXd& x,
                                    const std::vector<Eigen::MatrixXd>& Z,
                                    const std::vector<Eigen::MatrixXd>& Y);

}  // namespace trailercert::sdp
