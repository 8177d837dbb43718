// `trailercert certify` run whole, as a user runs it: a certificate and a report that the
// checker accepts, and a negative answer that leaves no stale certificate behind. Its own
// executable, labelled slow: under ASan + UBSan each test takes 25–40 s, so the sanitizer job
// leaves them to the Release run (as it does the whole certify job, tests/certify).
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "cli_run.hpp"
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;
const std::string kTruck = std::string(TRAILERCERT_VEHICLES_DIR) + "/truck-dolly-trailer.yaml";

using trailercert::test::CliRun;
using trailercert::test::slurp;
fs::path scratch() { return trailercert::test::scratch("trailercert-cli-certify-"); }

CliRun run(const std::string& args) { return trailercert::test::run_program(TRAILERCERT_CLI, args); }

TEST(CliCertify, CertifiesTheDefaultTruckAndWritesBothFiles) {
  const fs::path out = scratch() / "certify-ok";
  const CliRun r = run("certify " + kTruck + " --monte-carlo 2 --json --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_TRUE(j["checked"].get<bool>());
  EXPECT_TRUE(fs::exists(out / "certificate.json"));
  // The independent checker accepts what certify wrote, through both commands.
  EXPECT_EQ(run("check " + (out / "certificate.json").string()).code, 0);
  const std::string html = slurp(out / "report.html");
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0U);
  EXPECT_NE(html.find("<svg"), std::string::npos);
  EXPECT_NE(r.err.find("interval proof"), std::string::npos);  // the timing split
}

TEST(CliCertify, NotCertifiedExitsOneAndWritesNothing) {
  const fs::path out = scratch() / "certify-no";
  fs::create_directories(out);
  std::ofstream(out / "certificate.json") << "{}";  // a stale certificate from an earlier run
  const CliRun r = run("certify " + kTruck + " --decay-rate 2 --no-simulate --out " + out.string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("not certified"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out / "certificate.json"));
}

}  // namespace
