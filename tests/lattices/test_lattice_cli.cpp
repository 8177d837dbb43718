// `trailercert lattice build | plan` as a user runs them: exit codes, --json keys, files.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "../cli/cli_run.hpp"
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
const std::string kData = TRAILERCERT_LATTICE_TEST_DATA;
const std::string kTruck = std::string(TRAILERCERT_VEHICLES_DIR) + "/truck-dolly-trailer.yaml";
const std::string kRoot = TRAILERCERT_SOURCE_DIR;

using trailercert::test::CliRun;
using trailercert::test::slurp;
fs::path scratch() { return trailercert::test::scratch("trailercert-lattice-cli-"); }

CliRun run(const std::string& args) { return trailercert::test::run_program(TRAILERCERT_CLI, args); }

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p.string();
}

// Built once: the tiny lattice through the command line.
const std::string& lattice_file() {
  static const std::string file = [] {
    const std::string f = (scratch() / "tiny.json").string();
    const CliRun r = run("lattice build " + kTruck + " " + kData + "/tiny.yaml --out " + f + " --json");
    EXPECT_EQ(r.code, 0) << r.err;
    return f;
  }();
  return file;
}

TEST(LatticeCli, Help) {
  for (const char* sub : {"lattice", "lattice build", "lattice plan"}) {
    const CliRun r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(LatticeCli, BuildWritesTheLatticeFormat) {
  const std::string f = (scratch() / "built.json").string();
  const CliRun r = run("lattice build " + kTruck + " " + kData + "/tiny.yaml --out " + f + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_GT(summary["primitives"].get<int>(), 0);
  EXPECT_TRUE(summary["failures"].empty());
  EXPECT_NE(r.err.find("heading 0 -> 2"), std::string::npos);  // progress on stderr
  const auto j = nlohmann::json::parse(slurp(f));
  ASSERT_FALSE(j["primitives"].empty());
  const auto& p = j["primitives"][0];
  for (const char* key : {"id", "direction", "start", "end", "cost", "samples"}) EXPECT_TRUE(p.contains(key)) << key;
  for (const char* key : {"s", "x3", "y3", "theta3", "beta3", "beta2", "alpha", "omega"}) EXPECT_TRUE(p["samples"][0].contains(key)) << key;
  for (const char* key : {"x3", "y3", "theta3", "beta3", "beta2", "alpha"}) EXPECT_TRUE(p["start"].contains(key)) << key;
}

TEST(LatticeCli, PlanWritesPlanAndSvg) {
  const std::string sc = write("free.json", R"({"start": {"x": 0, "y": 0, "theta": 0}, "goal": {"x": 30, "y": 8, "theta": 0.7853981633974483}, "obstacles": []})");
  const std::string out = (scratch() / "plan.json").string(), svg = (scratch() / "plan.svg").string();
  const CliRun r = run("lattice plan " + lattice_file() + " " + sc + " --out " + out + " --svg " + svg + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_TRUE(summary["found"].get<bool>());
  const auto plan = nlohmann::json::parse(slurp(out));
  EXPECT_FALSE(plan["primitives"].empty());
  EXPECT_GT(plan["cost"].get<double>(), 0.0);
  EXPECT_FALSE(plan["path"].empty());
  EXPECT_NEAR(plan["path"].back()["x3"].get<double>(), 30.0, 0.2);
  EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);
}

TEST(LatticeCli, NoPlanExitsOne) {
  const std::string sc = write("walled.json", R"({"start": {"x": 0, "y": 0, "theta": 0}, "goal": {"x": 40, "y": 0, "theta": 0},
    "bounds": [-14, -20, 60, 20], "obstacles": [[[30, -20], [32, -20], [32, 20], [30, 20]]]})");
  const std::string out = (scratch() / "none.json").string();
  std::ofstream(out) << "stale";
  const CliRun r = run("lattice plan " + lattice_file() + " " + sc + " --out " + out);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("unreachable"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(LatticeCli, BadInputExitsTwoNamingTheField) {
  const std::string spec = write("bad.yaml", "resolution: 0\nheadings: [[1,0],[0,1],[-1,0],[0,-1]]\nmaneuvers: [{from: 0, to: 1}]\n");
  const CliRun a = run("lattice build " + kTruck + " " + spec + " --out " + (scratch() / "x.json").string());
  EXPECT_EQ(a.code, 2);
  EXPECT_NE(a.err.find("resolution"), std::string::npos) << a.err;
  EXPECT_TRUE(a.out.empty());
  const std::string sc = write("bad-scenario.json", R"({"start": {"x": 0, "y": 0}, "goal": {"x": 1, "y": 0, "theta": 0}})");
  const CliRun b = run("lattice plan " + lattice_file() + " " + sc + " --out " + (scratch() / "y.json").string());
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("start.theta"), std::string::npos) << b.err;
  const std::string cons = write("bad-constraints.json", R"({"min_dwell": "two"})");
  const std::string ok = write("ok.json", R"({"start": {"x": 0, "y": 0, "theta": 0}, "goal": {"x": 10, "y": 0, "theta": 0}})");
  const CliRun c = run("lattice plan " + lattice_file() + " " + ok + " --constraints " + cons + " --out " + (scratch() / "z.json").string());
  EXPECT_EQ(c.code, 2);
  EXPECT_NE(c.err.find("min_dwell"), std::string::npos) << c.err;
  const std::string lat = write("bad-lattice.json", R"({"format": "trailercert-lattice", "vehicle": {}})");
  const CliRun d = run("lattice plan " + lat + " " + ok + " --out " + (scratch() / "w.json").string());
  EXPECT_EQ(d.code, 2);
  EXPECT_NE(d.err.find("vehicle.truck"), std::string::npos) << d.err;
}

}  // namespace
