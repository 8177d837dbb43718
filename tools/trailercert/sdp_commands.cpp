// `trailercert sdp solve FILE.dat-s` and `trailercert-sdp FILE.dat-s` (sdp_cli.hpp): our
// interior-point solver on an SDPA sparse file.  Uses nothing of the other modules, not even
// InputError, so that trailercert-sdp links the solver alone.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <system_error>

#include "allocator_policy.hpp"
#include "cli.hpp"
#ifdef TRAILERCERT_SDP_STATIC_FRONT
#include <cstdlib>

#include "../trailercert-sdp/hand_over.hpp"
#endif
#include "sdp_cli.hpp"
#include "trailercert/sdp.hpp"

namespace trailercert::cli {

namespace {

struct SdpSolveOptions {
  std::string file;
  bool json = false;
  double tolerance = sdp::Settings{}.tolerance;
  int max_iterations = sdp::Settings{}.max_iterations;
  double time_limit = 0.0;
  std::string linear_solver = "automatic";
  int hkm_order = sdp::Settings{}.hkm_order;
  std::string precision = "automatic";
  bool no_facial_reduction = false;
  bool verbose = false;
};

// The memory a solve of `problem` is expected to touch (for back_heap_with_huge_pages): the
// Schur complement (m² doubles, twice where Eigen factors a copy), some 32 n×n matrices per PSD
// block and a few doubles per LP entry, the terms' copies of the entries, and about 8 KiB of
// small allocations per PSD block (its matrices' and terms' headers: tdt-backward-box-1024's
// 1 024 blocks of order 4 touch 13 MiB).  An estimate, on the high side rather than the low
// (memory reserved but never touched costs nothing): only speed depends on it.
std::size_t expected_solve_bytes(const sdp::Problem& problem) {
  const double m = problem.num_variables;
  double squares = 0, psd_blocks = 0;
  for (const sdp::Block& b : problem.blocks) {
    squares += b.kind == sdp::BlockKind::psd ? double(b.dim) * double(b.dim) : 4.0 * double(b.dim);
    psd_blocks += b.kind == sdp::BlockKind::psd ? 1 : 0;
  }
  const double bytes = 8 * (2 * m * m + 32 * squares) + 96 * double(problem.entries.size()) + 8192 * psd_blocks;
  return static_cast<std::size_t>(std::min(bytes, 1e15));  // in range for the conversion
}

// 0 solved; 1 infeasible (a negative answer, with a certificate); 3 anything else.
int exit_code_for(sdp::Status s) {
  switch (s) {
    case sdp::Status::solved: return kOk;
    case sdp::Status::primal_infeasible:
    case sdp::Status::dual_infeasible: return kNegative;
    default: return kInternalError;
  }
}

int run_sdp_solve(const SdpSolveOptions& o) {
  sdp::Settings settings;
  settings.tolerance = o.tolerance;
  settings.inaccurate_tolerance = std::max(settings.inaccurate_tolerance, o.tolerance);
  settings.max_iterations = o.max_iterations;
  settings.time_limit_seconds = o.time_limit;
  settings.verbosity = o.verbose ? 1 : 0;
  settings.hkm_order = o.hkm_order;
  settings.facial_reduction = !o.no_facial_reduction;
  settings.linear_solver = o.linear_solver == "dense"    ? sdp::LinearSolver::dense
                           : o.linear_solver == "sparse" ? sdp::LinearSolver::sparse
                                                         : sdp::LinearSolver::automatic;
  settings.precision = o.precision == "double"     ? sdp::Precision::standard
                       : o.precision == "extended" ? sdp::Precision::extended
                                                   : sdp::Precision::automatic;
  std::string why;
  if (!settings.IsValid(&why)) {
    // The option behind the settings field that IsValid names first.
    const std::string option = why.rfind("tolerance", 0) == 0        ? "--tol"
                               : why.rfind("max_iterations", 0) == 0 ? "--max-iter"
                               : why.rfind("hkm_order", 0) == 0      ? "--hkm-order"
                                                                     : "--time-limit";
    const std::string value = option == "--tol"         ? std::to_string(o.tolerance)
                              : option == "--max-iter"  ? std::to_string(o.max_iterations)
                              : option == "--hkm-order" ? std::to_string(o.hkm_order)
                                                        : std::to_string(o.time_limit);
    std::cerr << "error: <command line>: " << option << " = " << value << ": " << why << '\n';
    return kBadInput;
  }
#ifdef TRAILERCERT_SDP_STATIC_FRONT
  // The static trailercert-sdp (tools/trailercert-sdp/hand_over.hpp) hands over what it cannot
  // solve itself.  A pipe or device cannot be read twice: the full executable takes it whole.
  // TRAILERCERT_SDP_FRONT_SOLVE_ALL (tests/cli) leaves the hand-over to the routines that the
  // front end lacks, at their first call.
  remember_verbosity(o.verbose);
  if (!std::getenv("TRAILERCERT_SDP_FRONT_SOLVE_ALL")) {
    std::error_code status_unknown;
    const auto status = std::filesystem::status(o.file, status_unknown);
    if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
      hand_over("not a regular file");
#ifdef TRAILERCERT_SDP_FRONT_BLAS
    // BLAS and LAPACK are linked in; only CHOLMOD is not.  Requested, it is known before the
    // file is read (an extended-precision solve alone has no CHOLMOD); the automatic choice of
    // a sparse Schur complement needs the parsed problem (below).
    if (settings.linear_solver == sdp::LinearSolver::sparse && settings.precision != sdp::Precision::extended)
      hand_over("this problem asks for CHOLMOD");
#else
    // Only what needs no BLAS, LAPACK or METIS, read from the file's header; a header it
    // cannot read is the parse's to report.
    bool needs_libraries = false;
    try {
      needs_libraries = sdp::may_use_system_libraries(sdp::read_sdpa_shape(o.file), settings);
    } catch (const sdp::FormatError&) {
    }
    if (needs_libraries) hand_over("this problem may call BLAS, LAPACK or METIS");
#endif
  }
#endif
  sdp::Problem problem;
  // The parse holds the text and the entries: about four times the file (error: no hint; the
  // reader reports it).
  std::error_code size_error;
  const auto file_bytes = std::filesystem::file_size(o.file, size_error);
  if (!size_error) back_heap_with_huge_pages(4 * static_cast<std::size_t>(std::min<std::uintmax_t>(file_bytes, std::uintmax_t{1} << 28)));
  try {
    problem = sdp::read_sdpa(o.file);
  } catch (const sdp::FormatError& e) {
    std::cerr << "error: " << e.what() << '\n';
    return kBadInput;
  }
#if defined(TRAILERCERT_SDP_STATIC_FRONT) && defined(TRAILERCERT_SDP_FRONT_BLAS)
  // CHOLMOD chosen by the solver: handed over before the set-up (the CHOLMOD routines would
  // hand over at its first call anyway), which saves the set-up's part of the work done twice
  // (a chain of 600 blocks of 3×3: 4.0 ms to the hand-over instead of 6.1; from the header
  // alone it would be 1.7 ms, but only the parsed problem tells a sparse M from a dense one).
  if (!std::getenv("TRAILERCERT_SDP_FRONT_SOLVE_ALL") && sdp::may_choose_sparse_schur(problem, settings))
    hand_over("this problem's Schur complement is sparse, for CHOLMOD");
#endif
  back_heap_with_huge_pages(expected_solve_bytes(problem));
  const sdp::Result r = sdp::solve(problem, settings, o.verbose ? &std::cerr : nullptr);
  const sdp::Info& info = r.info;
  if (o.json) {
    nlohmann::json j;
    j["file"] = o.file;
    j["status"] = sdp::to_string(info.status);
    j["message"] = info.message;
    j["primal_objective"] = finite_or_null(info.primal_objective);
    j["dual_objective"] = finite_or_null(info.dual_objective);
    nlohmann::json d = nlohmann::json::array();
    for (double e : info.dimacs) d.push_back(finite_or_null(e));
    j["dimacs"] = d;
    j["iterations"] = info.iterations;
    j["seconds"] = info.seconds;
    j["phase_seconds"] = {{"schur", info.schur_seconds}, {"factor", info.factor_seconds}, {"step", info.step_seconds}};
    j["schur_complement"] = info.sparse_schur ? "sparse" : "dense";
    j["precision"] = info.extended_precision ? "extended" : "double";
    j["facial_reductions"] = info.facial_reductions;
    j["variables"] = problem.num_variables;
    j["blocks"] = problem.blocks.size();
    if (info.status == sdp::Status::primal_infeasible || info.status == sdp::Status::dual_infeasible)
      j["certificate_residual"] = finite_or_null(r.solution.certificate_residual);
    std::cout << j.dump(2) << '\n';
  } else {
    std::cout << info.FullReport();
  }
  return exit_code_for(info.status);
}

}  // namespace

void configure_sdp_solve(CLI::App& command, int& exit_code) {
  auto opts = std::make_shared<SdpSolveOptions>();
  command.add_option("file", opts->file, "SDPA sparse file (.dat-s)")->required();
  command.add_flag("--json", opts->json, "machine-readable output");
  command.add_option("--tol", opts->tolerance, "tolerance on all six DIMACS errors")->capture_default_str();
  command.add_option("--max-iter", opts->max_iterations, "iteration limit")->capture_default_str();
  command.add_option("--time-limit", opts->time_limit, "seconds, 0 for none")->capture_default_str();
  command.add_option("--linear-solver", opts->linear_solver, "Schur complement factorization")
      ->check(CLI::IsMember({"automatic", "dense", "sparse"}))
      ->capture_default_str();
  command.add_option("--hkm-order", opts->hkm_order, "blocks of at least this order take the HKM direction (0: none)")
      ->capture_default_str();
  command
      .add_option("--precision", opts->precision,
                  "double, extended (long double), or automatic: double, and extended again when that "
                  "falls short of the tolerance on a small problem")
      ->check(CLI::IsMember({"automatic", "double", "extended"}))
      ->capture_default_str();
  command.add_flag("--no-facial-reduction", opts->no_facial_reduction,
                   "solve as given, without restricting Y to a face that a constraint certifies");
  command.add_flag("--verbose", opts->verbose, "one line per iteration on stderr");
  command.footer("Exit codes: 0 solved, 1 primal or dual infeasible (certificate found), 2 bad input,\n"
                 "3 not solved to the tolerance (inaccurate, limits, numerical trouble).");
  command.callback([opts, &exit_code] { exit_code = run_sdp_solve(*opts); });
}

void add_sdp_commands(CLI::App& app, int& exit_code) {
  CLI::App* sdp = app.add_subcommand("sdp", "Our interior-point semidefinite programming solver");
  sdp->require_subcommand(1);
  configure_sdp_solve(*sdp->add_subcommand("solve", "Solve an SDP in SDPA sparse format (.dat-s)"), exit_code);
}

}  // namespace trailercert::cli
