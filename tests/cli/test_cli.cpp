// The command line as a user runs it: exit codes, --help, --json keys, and bad-input messages.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
const std::string kVehicles = TRAILERCERT_VEHICLES_DIR;
const std::string kTruck = kVehicles + "/truck-dolly-trailer.yaml";

using trailercert::test::CliRun;
using trailercert::test::slurp;
fs::path scratch() { return trailercert::test::scratch("trailercert-cli-"); }

CliRun run(const std::string& args, const std::string& program = TRAILERCERT_CLI) {
  return trailercert::test::run_program(program, args);
}

std::string write_vehicle(const std::string& name, const std::string& yaml) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << yaml;
  return p.string();
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"", "model", "model info", "model equilibrium", "model linearize", "sdp", "sdp solve",
                          "certify", "check"}) {
    const CliRun r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
  EXPECT_EQ(run("--version").code, 0);
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("model equilibrium " + kTruck).code, 2);  // --curvature missing
  const CliRun dir = run("model linearize " + kTruck + " --curvature 0 --direction sideways");
  EXPECT_EQ(dir.code, 2);
  EXPECT_NE(dir.err.find("--direction"), std::string::npos);
  EXPECT_NE(dir.err.find("sideways"), std::string::npos);
  const CliRun nan = run("model equilibrium " + kTruck + " --curvature nan");
  EXPECT_EQ(nan.code, 2);
  EXPECT_TRUE(nan.out.empty());
}

TEST(Cli, InfoJson) {
  const CliRun r = run("model info " + kTruck + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["num_trailers"], 2);
  EXPECT_NEAR(j["max_curvature"].get<double>(), std::tan(0.7854) / 4.6, 1e-12);
  EXPECT_NEAR(j["equilibrium_curvature_limit"].get<double>(), 1 / std::sqrt(3.9 * 3.9 + 64 - 1.7 * 1.7), 1e-12);
  EXPECT_EQ(j["state"].size(), 5u);
  // Forward every eigenvalue has re <= 0; backward one has re = 1/L2 > 0.
  double fwd_max = -1, bwd_max = -1;
  for (const auto& e : j["straight_path_eigenvalues"]["forward"]) fwd_max = std::max(fwd_max, e["re"].get<double>());
  for (const auto& e : j["straight_path_eigenvalues"]["backward"]) bwd_max = std::max(bwd_max, e["re"].get<double>());
  EXPECT_LE(fwd_max, 1e-12);
  EXPECT_NEAR(bwd_max, 1 / 3.9, 1e-12);
  // Text output names the vehicle; the bicycle has no trailer limit.
  const CliRun text = run("model info " + kTruck);
  EXPECT_EQ(text.code, 0);
  EXPECT_NE(text.out.find("full-scale truck"), std::string::npos);
  const auto bike = nlohmann::json::parse(run("model info " + kVehicles + "/bicycle.yaml --json").out);
  EXPECT_TRUE(bike["equilibrium_curvature_limit"].is_null());
}

TEST(Cli, EquilibriumJsonAndNegativeAnswer) {
  const CliRun r = run("model equilibrium " + kTruck + " --curvature 0.05 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("beta2") && j.contains("beta3"));
  // The closed form of ../shared/reference/models.md section 2.
  const double r1 = 1 / 0.05, r2 = std::sqrt(r1 * r1 + 1.7 * 1.7 - 3.9 * 3.9), r3 = std::sqrt(r2 * r2 - 64);
  EXPECT_NEAR(j["beta2"].get<double>(), std::atan(1.7 / r1) + std::atan(3.9 / r2), 1e-12);
  EXPECT_NEAR(j["beta3"].get<double>(), std::atan(8.0 / r3), 1e-12);

  const CliRun none = run("model equilibrium " + kTruck + " --curvature 0.2 --json");
  EXPECT_EQ(none.code, 1);
  EXPECT_TRUE(none.out.empty());
  EXPECT_NE(none.err.find("no circular equilibrium"), std::string::npos);
}

TEST(Cli, LinearizeJsonStraightPath) {
  for (const char* dir : {"forward", "backward"}) {
    const double d = std::string(dir) == "forward" ? 1 : -1;
    const CliRun r = run("model linearize " + kTruck + " --curvature 0 --direction " + dir + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["A"].size(), 4u);
    ASSERT_EQ(j["A"][0].size(), 4u);
    ASSERT_EQ(j["B"].size(), 4u);
    EXPECT_EQ(j["state"], nlohmann::json({"z3", "theta3", "beta3", "beta2"}));
    EXPECT_EQ(j["input"], "kappa_error");
    EXPECT_NEAR(j["A"][0][1].get<double>(), d, 1e-15);
    EXPECT_NEAR(j["A"][2][2].get<double>(), -d / 8.0, 1e-15);
    EXPECT_NEAR(j["A"][3][3].get<double>(), -d / 3.9, 1e-15);
    EXPECT_NEAR(j["B"][2][0].get<double>(), -d * 1.7 / 3.9, 1e-15);
    EXPECT_NEAR(j["B"][3][0].get<double>(), d * (3.9 + 1.7) / 3.9, 1e-15);
  }
  const CliRun curved = run("model linearize " + kTruck + " --curvature -0.08 --direction backward --json");
  ASSERT_EQ(curved.code, 0);
  EXPECT_LT(nlohmann::json::parse(curved.out)["beta2"].get<double>(), 0.0);
  EXPECT_EQ(run("model linearize " + kTruck + " --curvature 0.12 --direction backward").code, 1);
}

// Every class of bad vehicle file: exit 2, a message naming file, field, value and rule, and
// nothing on stdout.
TEST(Cli, BadVehicleFilesExitTwoWithMessage) {
  const std::string truck = "truck: {wheelbase: 4.6, hitch_offset: 1.7, max_steering_angle: 0.7854, max_steering_rate: 0.8}\n";
  struct Case {
    const char* file;
    std::string yaml;
    std::string expect;  // field = value: rule
  };
  const std::vector<Case> cases = {
      {"missing.yaml", "name: x\n" + std::string("trailers: []\n"), "truck = <missing>: is required"},
      {"nan.yaml", "name: x\n" + truck + "trailers:\n  - {name: d, length: .nan, hitch_offset: 0}\n",
       "trailers[0].length = '.nan': must be a finite number"},
      {"text.yaml", "name: x\ntruck: {wheelbase: long, hitch_offset: 1, max_steering_angle: 0.5, max_steering_rate: 1}\n",
       "truck.wheelbase = 'long': must be a number"},
      {"negative.yaml", "name: x\n" + truck + "trailers:\n  - {name: d, length: -3, hitch_offset: 0}\n",
       "trailers[0].length = -3: must be > 0"},
      {"rate.yaml", "name: x\ntruck: {wheelbase: 4, hitch_offset: 1, max_steering_angle: 0.5, max_steering_rate: -1}\n",
       "truck.max_steering_rate = -1: must be >= 0"},
      {"angle.yaml", "name: x\ntruck: {wheelbase: 4, hitch_offset: 1, max_steering_angle: 1.6, max_steering_rate: 1}\n",
       "truck.max_steering_angle = 1.6: must lie in (0, pi/2)"},
      {"degenerate.yaml", "name: x\n" + truck + "trailers:\n  - {name: d, length: 1e200, hitch_offset: 0}\n",
       "circular equilibrium configurations is empty"},
      {"broken.yaml", "name: x\ntruck: {wheelbase: 4\n", "must be valid YAML"},
  };
  for (const Case& c : cases) {
    const std::string path = write_vehicle(c.file, c.yaml);
    for (const char* cmd : {"model info ", "model equilibrium --curvature 0.01 ", "model linearize --curvature 0 --direction forward "}) {
      const CliRun r = run(std::string(cmd) + path + " --json");
      EXPECT_EQ(r.code, 2) << c.file << " " << cmd;
      EXPECT_TRUE(r.out.empty()) << c.file;
      EXPECT_NE(r.err.find(path), std::string::npos) << c.file << ": " << r.err;
      EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.file << ": " << r.err;
    }
  }
  const CliRun missing_file = run("model info /nonexistent.yaml");
  EXPECT_EQ(missing_file.code, 2);
  EXPECT_NE(missing_file.err.find("/nonexistent.yaml"), std::string::npos);
}

TEST(Cli, UnknownKeyWarnsOnStderr) {
  const std::string path = write_vehicle(
      "extra.yaml",
      "name: x\ncolor: blue\ntruck: {wheelbase: 4, hitch_offset: 1, max_steering_angle: 0.5, max_steering_rate: 1}\n");
  const CliRun r = run("model info " + path + " --json");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.err.find("warning"), std::string::npos);
  EXPECT_NE(r.err.find("color"), std::string::npos);
  EXPECT_TRUE(nlohmann::json::parse(r.out).is_object());
}

}  // namespace

namespace {
fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p;
}
}  // namespace

#ifdef TRAILERCERT_SDP_FULL_CLI
namespace {
// The JSON result without its timings: the same solve in two executables gives the same.
nlohmann::json untimed(const std::string& out) {
  nlohmann::json j = nlohmann::json::parse(out);
  j.erase("seconds");
  j.erase("phase_seconds");
  return j;
}
// min x s.t. x·I − diag(1, 2, …, n)/n ⪰ 0: x = λmax = 1, one PSD block of order n.
fs::path eigenvalue_problem(int n) {
  std::ostringstream text;
  text << "1\n1\n" << n << "\n1.0\n";
  for (int i = 1; i <= n; ++i) text << "0 1 " << i << ' ' << i << ' ' << double(i) / n << "\n1 1 " << i << ' ' << i << " 1.0\n";
  const fs::path p = scratch() / ("eigenvalue" + std::to_string(n) + ".dat-s");
  std::ofstream(p) << text.str();
  return p;
}
}  // namespace

namespace {
// What either build of the front end does with its installation: a pipe (`piped`, a problem with
// optimum 1) goes to the full executable, which reads it whole; without the full executable
// beside it, a problem that is handed over (`handed`, arguments) ends with the reason and the
// loader's exit code for a missing library while one it keeps (`kept`) is solved; installed
// under the full executable's name too, it stops instead of executing itself on.
void expect_sound_installation(const std::string& front, const std::string& full, const fs::path& piped,
                               const std::string& handed, const std::string& kept) {
  const fs::path result = scratch() / "piped.json";
  const std::string pipe = "cat " + piped.string() + " | " + front + " /dev/stdin --json > " + result.string();
  ASSERT_EQ(std::system(pipe.c_str()), 0);
  EXPECT_NEAR(nlohmann::json::parse(slurp(result))["primal_objective"].get<double>(), 1.0, 1e-7);
  const fs::path alone = scratch() / "alone";
  fs::create_directories(alone);
  fs::copy_file(front, alone / "trailercert-sdp", fs::copy_options::overwrite_existing);
  CliRun missing = run(handed, (alone / "trailercert-sdp").string());
  EXPECT_EQ(missing.code, 127);
  EXPECT_NE(missing.err.find("cannot be run"), std::string::npos) << missing.err;
  EXPECT_TRUE(missing.out.empty());
  EXPECT_EQ(run(kept, (alone / "trailercert-sdp").string()).code, 0);
  fs::copy_file(front, alone / fs::path(full).filename(), fs::copy_options::overwrite_existing);
  CliRun itself = run(handed, "timeout 30 " + (alone / "trailercert-sdp").string());
  EXPECT_EQ(itself.code, 127);  // timeout's 124 if it executed itself on
  EXPECT_NE(itself.err.find("handed over already (TRAILERCERT_SDP_HANDED_OVER is set)"), std::string::npos) << itself.err;
  EXPECT_TRUE(itself.out.empty());
}
}  // namespace

#ifdef TRAILERCERT_SDP_FRONT_BLAS
namespace {
// The front end's result against the full executable's: bit for bit where the machine's BLAS
// is the OpenBLAS release whose archive the front end links (tests/cli/CMakeLists.txt,
// TRAILERCERT_SDP_FRONT_SAME_BLAS; its single-threaded archive and the threaded library on one
// thread run the same kernels), else the same status and objectives.
void expect_full_result(const CliRun& own, const CliRun& full, const std::string& what) {
  EXPECT_EQ(own.code, full.code) << what << own.err << full.err;
#ifdef TRAILERCERT_SDP_FRONT_SAME_BLAS
  EXPECT_EQ(untimed(own.out), untimed(full.out)) << what;
#else
  const nlohmann::json a = nlohmann::json::parse(own.out), b = nlohmann::json::parse(full.out);
  EXPECT_EQ(a["status"], b["status"]) << what;
  for (const char* key : {"primal_objective", "dual_objective"})
    EXPECT_NEAR(a[key].get<double>(), b[key].get<double>(), 1e-6 * (1 + std::fabs(b[key].get<double>()))) << what << key;
#endif
}
}  // namespace

// The static trailercert-sdp with OpenBLAS linked in (tools/CMakeLists.txt,
// TRAILERCERT_SDP_FRONT_BLAS) solves every problem itself but those that factor their Schur
// complement by CHOLMOD, which it hands to trailercert-sdp-full with the same arguments; its
// result is the full executable's.
TEST(Cli, SdpStaticFrontEndHandsOverWhatNeedsCholmod) {
  const std::string front = TRAILERCERT_SDP_CLI, full = TRAILERCERT_SDP_FULL_CLI;
  // Blocks below and at the order from which the solver calls BLAS and LAPACK (64), in both
  // precisions: solved by the front end, as by the full executable.
  for (const std::string& args : {eigenvalue_problem(8).string(), eigenvalue_problem(64).string(),
                                  eigenvalue_problem(64).string() + " --precision extended"}) {
    CliRun own = run(args + " --json --verbose", front);
    ASSERT_EQ(own.code, 0) << args << own.err;
    EXPECT_EQ(own.err.find("handing over"), std::string::npos) << args << own.err;
    expect_full_result(own, run(args + " --json", full), args);
    EXPECT_NEAR(nlohmann::json::parse(own.out)["primal_objective"].get<double>(), 1.0, 1e-7) << args;
  }
  // CHOLMOD on request: handed over before the file is read, with --verbose saying so, silent
  // without.  In extended precision alone there is no CHOLMOD: the front end solves it.
  const fs::path small = eigenvalue_problem(8);
  CliRun sparse = run(small.string() + " --json --verbose --linear-solver sparse", front);
  ASSERT_EQ(sparse.code, 0) << sparse.err;
  EXPECT_NE(sparse.err.find("this problem asks for CHOLMOD: handing over to"), std::string::npos) << sparse.err;
  const CliRun sparse_full = run(small.string() + " --json --linear-solver sparse", full);
  EXPECT_EQ(nlohmann::json::parse(sparse_full.out)["schur_complement"], "sparse");
  EXPECT_EQ(untimed(sparse.out), untimed(sparse_full.out));  // the full executable's own run
  EXPECT_EQ(run(small.string() + " --json --linear-solver sparse", front).err, "");
  CliRun sparse_extended = run(small.string() + " --json --verbose --linear-solver sparse --precision extended", front);
  EXPECT_EQ(sparse_extended.code, 0) << sparse_extended.err;
  EXPECT_EQ(sparse_extended.err.find("handing over"), std::string::npos) << sparse_extended.err;
  // The automatic choice of CHOLMOD (250 variables, a diagonal Schur complement): handed over
  // after the parse (sdp::may_choose_sparse_schur), and, with that check left out, at the
  // solver's first CHOLMOD call, the solve starting again in the full executable.
  std::ostringstream lp;  // min Σ xᵢ s.t. xᵢ ≥ 1, an LP block of 250
  lp << "250\n1\n-250\n";
  for (int i = 0; i < 250; ++i) lp << "1.0 ";
  lp << "\n";
  for (int i = 1; i <= 250; ++i) lp << "0 1 " << i << ' ' << i << " 1.0\n" << i << " 1 " << i << ' ' << i << " 1.0\n";
  const fs::path diagonal = write_file("diagonal250.dat-s", lp.str());
  const CliRun chosen_full = run(diagonal.string() + " --json", full);
  EXPECT_EQ(nlohmann::json::parse(chosen_full.out)["schur_complement"], "sparse");
  CliRun chosen = run(diagonal.string() + " --json --verbose", front);
  ASSERT_EQ(chosen.code, 0) << chosen.err;
  EXPECT_NE(chosen.err.find("this problem's Schur complement is sparse, for CHOLMOD: handing over to"), std::string::npos)
      << chosen.err;
  EXPECT_EQ(untimed(chosen.out), untimed(chosen_full.out));  // the full executable's own run
  CliRun at_call = run(diagonal.string() + " --json --verbose", "TRAILERCERT_SDP_FRONT_SOLVE_ALL=1 " + front);
  ASSERT_EQ(at_call.code, 0) << at_call.err;
  EXPECT_NE(at_call.err.find("the solver called cholmod_start, which this static executable leaves to the full one: handing over to"),
            std::string::npos)
      << at_call.err;
  EXPECT_EQ(untimed(at_call.out), untimed(chosen_full.out));
  for (const std::string& prefix : {std::string(), std::string("TRAILERCERT_SDP_FRONT_SOLVE_ALL=1 ")}) {
    CliRun quiet = run(diagonal.string() + " --json", prefix + front);  // silent without --verbose
    EXPECT_EQ(quiet.err, "") << prefix;
    EXPECT_EQ(untimed(quiet.out), untimed(chosen_full.out)) << prefix;
  }
  // Every SDPLIB file (when the folder is there): none handed over, each result the full
  // executable's (OpenBLAS on one thread in both: the single-threaded archive's sums).
  if (fs::is_directory(TRAILERCERT_SDPLIB_DIR)) {
    int files = 0;
    for (const auto& entry : fs::directory_iterator(TRAILERCERT_SDPLIB_DIR)) {
      if (entry.path().extension() != ".dat-s") continue;
      ++files;
      CliRun own = run(entry.path().string() + " --json --verbose", front);
      EXPECT_EQ(own.err.find("handing over"), std::string::npos) << entry.path() << own.err;
      expect_full_result(own, run(entry.path().string() + " --json", full), entry.path().string());
    }
    EXPECT_GT(files, 0);
  }
  expect_sound_installation(front, full, small, small.string() + " --json --linear-solver sparse",
                            eigenvalue_problem(64).string() + " --json");
}
#else
// The static trailercert-sdp (tools/trailercert-sdp/hand_over.hpp) solves what needs no BLAS,
// LAPACK or METIS itself, hands the rest to trailercert-sdp-full with the same arguments, and
// its result is the full executable's.
TEST(Cli, SdpStaticFrontEndHandsOverWhatNeedsBlas) {
  const std::string front = TRAILERCERT_SDP_CLI, full = TRAILERCERT_SDP_FULL_CLI;
  const fs::path small = eigenvalue_problem(8), large = eigenvalue_problem(64);
  CliRun own = run(small.string() + " --json --verbose", front);
  ASSERT_EQ(own.code, 0) << own.err;
  EXPECT_EQ(own.err.find("handing over"), std::string::npos) << own.err;
  EXPECT_NEAR(nlohmann::json::parse(own.out)["primal_objective"].get<double>(), 1.0, 1e-7);
  EXPECT_EQ(untimed(own.out), untimed(run(small.string() + " --json", full).out));
  // A block of order 64 reaches BLAS: handed over on reading the header, with --verbose saying so.
  CliRun handed = run(large.string() + " --json --verbose", front);
  ASSERT_EQ(handed.code, 0) << handed.err;
  EXPECT_NE(handed.err.find("this problem may call BLAS, LAPACK or METIS: handing over to"), std::string::npos)
      << handed.err;
  const nlohmann::json expected = untimed(run(large.string() + " --json", full).out);
  EXPECT_EQ(untimed(handed.out), expected);
  EXPECT_NEAR(expected["primal_objective"].get<double>(), 1.0, 1e-7);
  EXPECT_EQ(run(large.string() + " --json", front).err, "");  // silent without --verbose
  // Forced by the settings: CHOLMOD on request, even for the small problem.  In extended
  // precision alone a large block still counts (its λmin in the DIMACS evaluation).
  CliRun sparse = run(small.string() + " --json --verbose --linear-solver sparse", front);
  EXPECT_NE(sparse.err.find("handing over"), std::string::npos) << sparse.err;
  CliRun extended = run(large.string() + " --json --verbose --precision extended", front);
  EXPECT_EQ(extended.code, 0) << extended.err;
  EXPECT_NE(extended.err.find("handing over"), std::string::npos) << extended.err;
  EXPECT_EQ(untimed(extended.out), untimed(run(large.string() + " --json --precision extended", full).out));
  // The trampolines' own hand-over, at the solver's first BLAS call, when the header check is
  // left out: the solve starts again in the full executable, with the same result.
  CliRun trampoline = run(large.string() + " --json --verbose", "TRAILERCERT_SDP_FRONT_SOLVE_ALL=1 " + front);
  ASSERT_EQ(trampoline.code, 0) << trampoline.err;
  EXPECT_NE(trampoline.err.find("the solver called d"), std::string::npos) << trampoline.err;
  EXPECT_NE(trampoline.err.find("which this static executable leaves to the full one: handing over to"), std::string::npos)
      << trampoline.err;
  EXPECT_EQ(untimed(trampoline.out), expected);
  // Just below the thresholds (a block of order 63, 199 variables; 300 variables in extended
  // precision), and a facially reduced problem, solved by the front end with the trampolines
  // armed: the solver calls none of the libraries there.
  auto lp_variables = [](int n) {  // min Σ xᵢ s.t. xᵢ ≥ 1, an LP block of n
    std::ostringstream text;
    text << n << "\n1\n" << -n << "\n";
    for (int i = 0; i < n; ++i) text << "1.0 ";
    text << "\n";
    for (int i = 1; i <= n; ++i) text << "0 1 " << i << ' ' << i << " 1.0\n" << i << " 1 " << i << ' ' << i << " 1.0\n";
    const fs::path p = scratch() / ("variables" + std::to_string(n) + ".dat-s");
    std::ofstream(p) << text.str();
    return p.string();
  };
  const fs::path face = write_file("face-armed.dat-s", "2\n1\n2\n0.0 1.0\n0 1 1 1 1.0\n0 1 2 2 -1.0\n1 1 1 1 1.0\n2 1 1 1 1.0\n2 1 2 2 1.0\n");
  for (const std::string& below : {eigenvalue_problem(63).string(), lp_variables(199), lp_variables(300) + " --precision extended",
                                   face.string(), face.string() + " --precision extended"}) {
    CliRun armed = run(below + " --json --verbose", "TRAILERCERT_SDP_FRONT_SOLVE_ALL=1 " + front);
    EXPECT_EQ(armed.code, 0) << below << armed.err;
    EXPECT_EQ(armed.err.find("handing over"), std::string::npos) << below << armed.err;  // said with --verbose
  }
  // Every SDPLIB file (when the folder is there) that the front end keeps: no library call when armed.
  if (fs::is_directory(TRAILERCERT_SDPLIB_DIR)) {
    int kept = 0;
    for (const auto& entry : fs::directory_iterator(TRAILERCERT_SDPLIB_DIR)) {
      if (entry.path().extension() != ".dat-s") continue;
      // One iteration is enough to see whether the front end hands the file over (on its header).
      // (OpenBLAS on one thread: its threads' start and end cost seconds on a busy machine.)
      if (run(entry.path().string() + " --json --verbose --max-iter 1", "OPENBLAS_NUM_THREADS=1 " + front)
              .err.find("handing over") != std::string::npos)
        continue;
      ++kept;
      CliRun armed = run(entry.path().string() + " --json --verbose", "TRAILERCERT_SDP_FRONT_SOLVE_ALL=1 " + front);
      EXPECT_EQ(armed.err.find("handing over"), std::string::npos) << entry.path() << armed.err;
    }
    EXPECT_GT(kept, 0);
  }
  // CHOLMOD, left out of the front end, likewise.
  CliRun cholmod = run(small.string() + " --json --verbose --linear-solver sparse", "TRAILERCERT_SDP_FRONT_SOLVE_ALL=1 " + front);
  ASSERT_EQ(cholmod.code, 0) << cholmod.err;
  EXPECT_NE(cholmod.err.find("the solver called cholmod_"), std::string::npos) << cholmod.err;
  EXPECT_EQ(untimed(cholmod.out), untimed(run(small.string() + " --json --linear-solver sparse", full).out));
  expect_sound_installation(front, full, small, large.string() + " --json", small.string() + " --json");
}
#endif  // TRAILERCERT_SDP_FRONT_BLAS
#endif

namespace {
// `trailercert sdp solve` and the standalone `trailercert-sdp` are one command: every SDP test
// runs both.
const std::string kSdpSolveCommands[] = {std::string(TRAILERCERT_CLI) + " sdp solve",
                                         std::string(TRAILERCERT_SDP_CLI)};
}  // namespace

TEST(Cli, SdpSolveJsonKeys) {
  for (const std::string& solve : kSdpSolveCommands) {
    SCOPED_TRACE(solve);
    // min x s.t. [[x, 1], [1, x]] ⪰ 0  → x = 1 (the primal objective), dual objective 1.
    const fs::path f = write_file("small.dat-s", "1\n1\n2\n1.0\n0 1 1 2 -1.0\n1 1 1 1 1.0\n1 1 2 2 1.0\n");
    CliRun r = run(f.string() + " --json", solve);
    ASSERT_EQ(r.code, 0) << r.err;
    auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["status"], "solved");
    EXPECT_NEAR(j["primal_objective"].get<double>(), 1.0, 1e-7);
    EXPECT_NEAR(j["dual_objective"].get<double>(), 1.0, 1e-7);
    ASSERT_EQ(j["dimacs"].size(), 6u);
    for (const auto& e : j["dimacs"]) EXPECT_LE(std::fabs(e.get<double>()), 1e-7);
    EXPECT_GT(j["iterations"].get<int>(), 0);
    EXPECT_GE(j["seconds"].get<double>(), 0.0);
    for (const char* key : {"message", "phase_seconds", "schur_complement", "variables", "blocks", "file"})
      EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["variables"], 1);
    EXPECT_EQ(j["schur_complement"], "dense");
    CliRun text = run(f.string() + " --tol 1e-6 --max-iter 50", solve);
    EXPECT_EQ(text.code, 0) << text.err;
    EXPECT_NE(text.out.find("primal objective"), std::string::npos);
  }
}

TEST(Cli, SdpSolveReducesToAFaceUnlessTold) {
  for (const std::string& solve : kSdpSolveCommands) {
    SCOPED_TRACE(solve);
    // min x₂ s.t. Z = x₁e₁e₁ᵀ + x₂I − diag(1, −1) ⪰ 0 → x₂ = −1.  c₁ = 0 and F₁ = e₁e₁ᵀ ⪰ 0: every
    // feasible Y has Y₁₁ = 0, a face (docs/sdp.md, "Facial reduction").
    const fs::path f = write_file("face.dat-s", "2\n1\n2\n0.0 1.0\n0 1 1 1 1.0\n0 1 2 2 -1.0\n1 1 1 1 1.0\n2 1 1 1 1.0\n2 1 2 2 1.0\n");
    for (const char* flag : {"", " --no-facial-reduction"}) {
      SCOPED_TRACE(flag);
      CliRun r = run(f.string() + " --json" + flag, solve);
      ASSERT_EQ(r.code, 0) << r.out << r.err;
      auto j = nlohmann::json::parse(r.out);
      EXPECT_EQ(j["status"], "solved");
      EXPECT_NEAR(j["primal_objective"].get<double>(), -1.0, 1e-7);
      EXPECT_EQ(j["facial_reductions"], *flag ? 0 : 1);
    }
  }
}

TEST(Cli, SdpSolveInfeasibleIsANegativeAnswer) {
  for (const std::string& solve : kSdpSolveCommands) {
    SCOPED_TRACE(solve);
    // F₁ = 0 and F₀ = diag(1, −1): Z = −F₀ is never PSD → primal infeasible, exit 1.
    const fs::path f = write_file("infeasible.dat-s", "1\n1\n2\n0.0\n0 1 1 1 1.0\n0 1 2 2 -1.0\n");
    CliRun r = run(f.string() + " --json", solve);
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["status"], "primal-infeasible");
  }
}

TEST(Cli, SdpSolveMalformedFileExitsTwoWithLine) {
  for (const std::string& solve : kSdpSolveCommands) {
    SCOPED_TRACE(solve);
    const fs::path f = write_file("bad.dat-s", "1\n1\n2\n1.0\n1 1 1 2 1.0\n1 1 2 1 2.0\n");
    CliRun r = run(f.string(), solve);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(":6:"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("already given on line 5"), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty());
    EXPECT_EQ(run("/nonexistent.dat-s", solve).code, 2);
    const fs::path good = write_file("good.dat-s", "1\n1\n1\n1.0\n1 1 1 1 1.0\n");
    CliRun tol = run(good.string() + " --tol 0", solve);
    EXPECT_EQ(tol.code, 2);
    EXPECT_NE(tol.err.find("--tol"), std::string::npos) << tol.err;
    EXPECT_EQ(run(good.string() + " --max-iter 0", solve).code, 2);
    CliRun hkm = run(good.string() + " --hkm-order -1", solve);
    EXPECT_EQ(hkm.code, 2);
    EXPECT_NE(hkm.err.find("--hkm-order = -1"), std::string::npos) << hkm.err;
    CliRun hkm_on = run(good.string() + " --hkm-order 1 --verbose", solve);  // HKM on the 1×1 block
    EXPECT_EQ(hkm_on.code, 0) << hkm_on.err;
    EXPECT_NE(hkm_on.err.find("HKM direction on 1 block(s) of order >= 1"), std::string::npos) << hkm_on.err;
  }
}

namespace {

TEST(CliCertify, BadInputExitsTwo) {
  EXPECT_EQ(run("certify " + kTruck + " --direction sideways").code, 2);
  EXPECT_EQ(run("certify " + kTruck + " --max-curvature -0.1").code, 2);
  const CliRun r = run("certify " + kTruck + " --max-curvature 0.5 --no-simulate");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("max_curvature"), std::string::npos) << r.err;
}

// ---- trailercert check ------------------------------------------------------------------------

const std::string kExamples = TRAILERCERT_EXAMPLES_DIR;
const std::string kBicycleCertificate = kExamples + "/bicycle-backward.json";

std::string write_text(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

TEST(CliCheck, ExitCodesVerdictsOnStdoutDiagnosticsOnStderr) {
  nlohmann::json doc = nlohmann::json::parse(slurp(kBicycleCertificate));
  doc["decay_rate"] = "10";
  const std::string invalid = write_text("invalid.json", doc.dump());
  const std::string malformed = write_text("malformed.json", "{\"format\": ");
  for (const std::string& program : {std::string(TRAILERCERT_CLI) + " check", std::string(TRAILERCERT_CHECK_CLI)}) {
    CliRun r = run(kBicycleCertificate, program);
    EXPECT_EQ(r.code, 0) << program << r.err;
    EXPECT_EQ(r.out, "valid: " + kBicycleCertificate + "\n");
    EXPECT_TRUE(r.err.empty());
    r = run(kBicycleCertificate + " " + invalid, program);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("invalid: " + invalid), std::string::npos);
    EXPECT_NE(r.err.find("claim 'vertex-lmi' is false at vertex"), std::string::npos) << r.err;
    r = run(invalid + " " + malformed, program);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("not valid JSON"), std::string::npos) << r.err;
    EXPECT_EQ(run("/nonexistent.json", program).code, 2);
    EXPECT_EQ(run("", program).code, 2);  // no file: usage error
  }
}

TEST(CliCheck, JsonAndJunit) {
  const std::string junit = (scratch() / "check.xml").string();
  const CliRun r = run("check --json --junit " + junit + " " + kBicycleCertificate);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_EQ(j["exit_code"], 0);
  const nlohmann::json& c = j["certificates"][0];
  for (const char* key : {"file", "verdict", "seconds", "vehicle", "direction", "states", "vertices", "boxes"}) {
    EXPECT_TRUE(c.contains(key)) << key;
  }
  EXPECT_EQ(c["verdict"], "valid");
  const std::string xml = slurp(junit);
  EXPECT_NE(xml.find("<testsuite name=\"trailercert check\" tests=\"1\" failures=\"0\" errors=\"0\""), std::string::npos)
      << xml;
}

}  // namespace
