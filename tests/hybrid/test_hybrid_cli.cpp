// `trailercert prune` and `certify --lattice` as a user runs them: exit codes, files, bad input.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "../cli/cli_run.hpp"
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
const std::string kRoot = TRAILERCERT_SOURCE_DIR;
const std::string kTruck = kRoot + "/models/vehicles/truck-dolly-trailer.yaml";
const std::string kExamples = kRoot + "/certificates/examples/";
const std::string kCerts = kExamples + "truck-dolly-trailer-backward.json " + kExamples + "truck-dolly-trailer-forward.json";

using trailercert::test::CliRun;
using trailercert::test::slurp;
fs::path scratch() { return trailercert::test::scratch("trailercert-hybrid-cli-"); }
CliRun run(const std::string& args) { return trailercert::test::run_program(TRAILERCERT_CLI, args); }

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p.string();
}

// The tiny test lattice (tests/lattices/data), built once through the command line.
const std::string& lattice_file() {
  static const std::string file = [] {
    const std::string f = (scratch() / "tiny.json").string();
    const CliRun r = run("lattice build " + kTruck + " " + kRoot + "/tests/lattices/data/tiny.yaml --out " + f);
    EXPECT_EQ(r.code, 0) << r.err;
    return f;
  }();
  return file;
}

}  // namespace

TEST(HybridCli, PruneWritesCheckedConstraintsAndCertificate) {
  const std::string out = (scratch() / "constraints.json").string(), cert = (scratch() / "hybrid.json").string();
  const CliRun r = run("prune " + lattice_file() + " " + kCerts + " --out " + out + " --certificate " + cert + " --json");
  // The tiny lattice has forward and backward straights on every heading: like the default one it
  // needs a minimum dwell, and pruning finds it.
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.at("certified").get<bool>());
  EXPECT_GE(j.at("constraints").at("min_dwell").get<int>(), 2);
  EXPECT_TRUE(j.contains("uncovered"));
  {
    const nlohmann::json c = nlohmann::json::parse(slurp(out));
    EXPECT_EQ(c.at("format"), "trailercert-constraints");
    EXPECT_EQ(j.at("check").at("valid"), true);
    // The checker accepts the certificate on its own, and the planner reads the constraints.
    EXPECT_EQ(trailercert::test::run_program(TRAILERCERT_CHECK, cert).code, 0);
    const CliRun plan = run("lattice plan " + lattice_file() + " " + write("s.json", R"({"start": {"x": 0, "y": 0, "theta": 0},
        "goal": {"x": 4, "y": 0, "theta": 0}})") + " --constraints " + out + " --out " + (scratch() / "plan.json").string());
    EXPECT_EQ(plan.code, 0) << plan.err;
  }
  // A run that does not certify (a target no rule reaches) removes what an earlier run wrote.
  const CliRun fail = run("prune " + lattice_file() + " " + kCerts + " --out " + out + " --certificate " + cert +
                          " --target-rho 0.5 --max-min-dwell 2 --cycle-length 1");
  EXPECT_EQ(fail.code, 1) << fail.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(cert));
}

TEST(HybridCli, BadInputExitsTwo) {
  const std::string out = (scratch() / "c.json").string();
  // A certificate of another vehicle.
  CliRun r = run("prune " + lattice_file() + " " + kExamples + "car-offaxle-trailer-backward.json " + kExamples +
                 "truck-dolly-trailer-forward.json --out " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("vehicle"), std::string::npos) << r.err;
  // Only one direction certified for a lattice with both.
  r = run("prune " + lattice_file() + " " + kExamples + "truck-dolly-trailer-backward.json --out " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("needs a certificate"), std::string::npos) << r.err;
  // Not a certificate / a false certificate.
  r = run("prune " + lattice_file() + " " + kTruck + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  std::string tampered = slurp(kExamples + "truck-dolly-trailer-forward.json");
  tampered.replace(tampered.find("\"decay_rate\": \""), 15, "\"decay_rate\": \"9");
  r = run("prune " + lattice_file() + " " + kExamples + "truck-dolly-trailer-backward.json " + write("t.json", tampered) + " --out " + out);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(out));
  // Constraints with an unknown primitive id or another format, for the planner.
  const std::string scenario = write("s2.json", R"({"start": {"x": 0, "y": 0, "theta": 0}, "goal": {"x": 4, "y": 0, "theta": 0}})");
  r = run("lattice plan " + lattice_file() + " " + scenario + " --constraints " +
          write("bad.json", R"({"format": "trailercert-constraints", "version": 1, "forbidden_successions": [[0, 99999]]})") +
          " --out " + (scratch() / "p.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("forbidden_successions[0][1]"), std::string::npos) << r.err;
  r = run("lattice plan " + lattice_file() + " " + scenario + " --constraints " + write("bad2.json", R"({"format": "other", "min_dwell": 2})") +
          " --out " + (scratch() / "p.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  r = run("lattice plan " + lattice_file() + " " + scenario + " --constraints " + write("bad3.json", R"({"version": 2})") + " --out " +
          (scratch() / "p.json").string());
  EXPECT_EQ(r.code, 2) << r.err;
  // certify --lattice with a lattice of another vehicle, or of the same truck with a longer dolly.
  nlohmann::json other = nlohmann::json::parse(slurp(lattice_file()));
  other["vehicle"]["trailers"][0]["length"] = other["vehicle"]["trailers"][0]["length"].get<double>() + 0.5;
  r = run("certify " + kTruck + " --lattice " + write("longer-dolly.json", other.dump()) + " --out " + (scratch() / "cert").string());
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("vehicle"), std::string::npos) << r.err;
  r = run("certify " + kRoot + "/models/vehicles/car-offaxle-trailer.yaml --lattice " + lattice_file() + " --out " +
          (scratch() / "cert").string());
  EXPECT_EQ(r.code, 2) << r.err;
}

TEST(HybridCli, CertifyAgainstALatticeListsWhatItDoesNotCover) {
  const CliRun r = run("certify " + kTruck + " --lattice " + lattice_file() + " --max-curvature 0.03 --joint-band 0.01 --slope-bound 0.001 --no-simulate --json --out " +
                       (scratch() / "cert").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j.at("lattice").at("outside").size(), 0u);  // the turns leave the band
  EXPECT_GT(j.at("lattice").at("primitives").get<int>(), static_cast<int>(j.at("lattice").at("outside").size()));
}
