// The checker on the default certificate (1,024 vertices): one mutation at a time is rejected with
// the claim it breaks, or accepted when the claims stay true.  Each mutation checks the whole
// certificate, 2-3 s under ASan at -O0, so this executable runs in Release only (label fast, not
// sanitize); test_check.cpp's CheckRejections.* rejects every claim of the smallest certificate
// under the sanitizers instead.
#include <algorithm>
#include <cmath>
#include <utility>

#include <gtest/gtest.h>

#include "check_test_support.hpp"

namespace trailercert::check {
namespace {

using namespace test_support;

TEST(CheckMutations, LyapunovMatrix) {
  // Asymmetric P (one off-diagonal digit, or swapped rows) is rejected.
  Result r = mutate([](json& d) { d["lyapunov"]["P"][1][2] = hex(std::nextafter(value(d["lyapunov"]["P"][1][2]), 1e9)); });
  EXPECT_EQ(r.verdict, Verdict::invalid);
  EXPECT_EQ(r.claim, "lyapunov");
  r = mutate([](json& d) { std::swap(d["lyapunov"]["P"][0], d["lyapunov"]["P"][1]); });
  EXPECT_EQ(r.claim, "lyapunov");
  // P not definite.
  r = mutate([](json& d) { d["lyapunov"]["P"][0][0] = "-1"; });
  EXPECT_EQ(r.claim, "lyapunov") << r.Summary();
  // A symmetric change of the last digit of a diagonal entry leaves every claim true.
  r = mutate([](json& d) { d["lyapunov"]["P"][3][3] = hex(std::nextafter(value(d["lyapunov"]["P"][3][3]), 1e9)); });
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();
}

TEST(CheckMutations, GainDecayRateAndMargins) {
  Result r = mutate([](json& d) { d["controller"]["K"][0][1] = hex(-value(d["controller"]["K"][0][1])); });
  EXPECT_EQ(r.claim, "vertex-lmi") << r.Summary();
  EXPECT_NE(r.where.find("vertex"), std::string::npos);
  EXPECT_NE(r.detail.find("pivot"), std::string::npos);
  r = mutate([](json& d) { d["controller"]["K"][0][1] = hex(std::nextafter(value(d["controller"]["K"][0][1]), 0.0)); });
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();  // one ulp of K: still a valid certificate

  r = mutate([](json& d) { d["decay_rate"] = "1"; });
  EXPECT_EQ(r.claim, "vertex-lmi");
  r = mutate([](json& d) { d["decay_rate"] = "0"; });
  EXPECT_EQ(r.claim, "vertex-lmi");
  r = mutate([](json& d) { d["decay_rate"] = "1/200"; });  // a smaller decay rate is a weaker claim
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();

  r = mutate([](json& d) { d["margins"]["vertices"] = "1"; });
  EXPECT_EQ(r.claim, "vertex-lmi");
  r = mutate([](json& d) { d["margins"]["vertices"] = d["margins"]["perturbation_bound"]; });
  EXPECT_EQ(r.claim, "perturbation");
  r = mutate([](json& d) { d["margins"]["perturbation_bound"] = "0"; });
  EXPECT_EQ(r.claim, "perturbation");
  r = mutate([](json& d) { d["ldi"]["fixed_radius"]["A"][0][0] = "1/1000"; });
  EXPECT_EQ(r.claim, "perturbation");
  r = mutate([](json& d) { d["margins"]["lyapunov"] = "2"; });  // P is normalized to lambda_min = 1
  EXPECT_EQ(r.claim, "lyapunov");
  r = mutate([](json& d) { d["margins"]["lyapunov"] = "1/4"; });
  EXPECT_EQ(r.verdict, Verdict::valid);
}

TEST(CheckMutations, Vertices) {
  const Varying e = first_varying(truck());
  ASSERT_FALSE(e.matrix.empty());
  // One vertex moved off the corners (to the middle of the entry's range).
  auto range = [&](const json& d) {
    double lo = value(d["ldi"]["vertices"][0][e.matrix][e.row][e.col]), hi = lo;
    for (const json& v : d["ldi"]["vertices"]) {
      lo = std::min(lo, value(v[e.matrix][e.row][e.col]));
      hi = std::max(hi, value(v[e.matrix][e.row][e.col]));
    }
    return std::make_pair(lo, hi);
  };
  Result r = mutate([&](json& d) {
    const auto [lo, hi] = range(d);
    d["ldi"]["vertices"][5][e.matrix][e.row][e.col] = hex(0.5 * (lo + hi));
  });
  EXPECT_EQ(r.claim, "vertices") << r.Summary();
  EXPECT_EQ(r.where, "vertex 5");
  // A dropped vertex, a duplicated one.
  r = mutate([](json& d) { d["ldi"]["vertices"].erase(d["ldi"]["vertices"].begin() + 17); });
  EXPECT_EQ(r.claim, "vertices");
  r = mutate([](json& d) { d["ldi"]["vertices"][17] = d["ldi"]["vertices"][18]; });
  EXPECT_EQ(r.claim, "vertices");
  // Swapped rows of one vertex's A.
  r = mutate([](json& d) { std::swap(d["ldi"]["vertices"][3]["A"][1], d["ldi"]["vertices"][3]["A"][2]); });
  EXPECT_EQ(r.claim, "vertices");
  // The range of a varying entry shrunk at every vertex: the enclosure no longer fits.
  r = mutate([&](json& d) {
    const auto [lo, hi] = range(d);
    for (json& v : d["ldi"]["vertices"]) {
      json& x = v[e.matrix][e.row][e.col];
      if (value(x) == hi) x = hex(0.5 * (lo + hi));
    }
  });
  EXPECT_EQ(r.claim, "enclosure") << r.Summary();
  EXPECT_NE(r.where.find("entry"), std::string::npos);
  EXPECT_NE(r.detail.find("sticks out by"), std::string::npos);
  // Exact rationals instead of hex floats: "0" for 0x0p+0 is the same number; 1/100 is a little
  // less than the double 0.01 that was certified, a weaker claim: both valid.
  r = mutate([](json& d) {
    for (json& v : d["ldi"]["vertices"]) v["A"][0][0] = "0";
    d["decay_rate"] = "1/100";
  });
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();
  r = mutate([](json& d) { d["margins"]["lmi_synthesis"] = "anything: informational"; });
  EXPECT_EQ(r.verdict, Verdict::valid);
}

TEST(CheckMutations, BoxesAndParameterSet) {
  Result r = mutate([](json& d) { d["ldi"]["proof"]["boxes"].erase(d["ldi"]["proof"]["boxes"].begin() + 100); });
  EXPECT_EQ(r.claim, "coverage") << r.Summary();
  EXPECT_NE(r.detail.find("in no box"), std::string::npos);
  r = mutate([](json& d) {
    json& hi = d["ldi"]["proof"]["boxes"][7]["hi"][0];
    json& lo = d["ldi"]["proof"]["boxes"][7]["lo"][0];
    hi = hex(value(lo) + 0.75 * (value(hi) - value(lo)));  // no longer covers its part
  });
  EXPECT_EQ(r.claim, "coverage") << r.Summary();
  r = mutate([](json& d) { d["ldi"]["proof"]["boxes"].push_back(d["ldi"]["proof"]["boxes"][0]); });
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();  // a repeated box covers nothing less
  r = mutate([](json& d) { d["ldi"]["proof"]["boxes"] = json::array(); });
  EXPECT_EQ(r.claim, "coverage");
  // A larger declared set is not covered; a smaller one leaves boxes outside it.
  r = mutate([](json& d) {
    d["parameter_set"]["max_curvature"] = hex(value(d["parameter_set"]["max_curvature"]) * 1.01);
    d["parameter_set"].erase("lower");
    d["parameter_set"].erase("upper");
  });
  EXPECT_EQ(r.claim, "coverage") << r.Summary();
  r = mutate([](json& d) {
    d["parameter_set"]["joint_band"][0] = hex(0.005);
    d["parameter_set"].erase("lower");
    d["parameter_set"].erase("upper");
  });
  EXPECT_EQ(r.claim, "coverage") << r.Summary();
  // Inconsistent redundant bounds are malformed.
  r = mutate([](json& d) { d["parameter_set"]["lower"][0] = "0"; });
  EXPECT_EQ(r.verdict, Verdict::malformed);
}

TEST(CheckMutations, GeometryAndDirection) {
  Result r = mutate([](json& d) { d["vehicle"]["truck"]["hitch_offset"] = hex(1.5); });
  EXPECT_EQ(r.claim, "enclosure") << r.Summary();
  // The error model is written in the truck's curvature: the wheelbase only converts steering
  // angles, so changing it leaves the claims true.
  r = mutate([](json& d) { d["vehicle"]["truck"]["wheelbase"] = hex(4.0); });
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();
  r = mutate([](json& d) { d["vehicle"]["trailers"][0]["length"] = hex(3.5); });
  EXPECT_EQ(r.claim, "enclosure") << r.Summary();
  r = mutate([](json& d) { d["direction"] = "forward"; });
  EXPECT_EQ(r.verdict, Verdict::invalid) << r.Summary();
  // The last trailer's hitch offset has no effect on the kinematics: the claims stay true.
  r = mutate([](json& d) { d["vehicle"]["trailers"][1]["hitch_offset"] = hex(0.5); });
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();
  // A trailer dropped: the matrices no longer have the right size.
  r = mutate([](json& d) { d["vehicle"]["trailers"].erase(d["vehicle"]["trailers"].begin()); });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  r = mutate([](json& d) { d["vehicle"]["truck"]["wheelbase"] = hex(-4.6); });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  EXPECT_EQ(r.where, "vehicle");
}

TEST(CheckMutations, VersionsAndIdentity) {
  Result r = mutate([](json& d) { d["format_version"] = 2; });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  EXPECT_NE(r.detail.find("unknown version 2"), std::string::npos);
  r = mutate([](json& d) { d["model"]["version"] = 2; });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  r = mutate([](json& d) { d["model"]["id"] = "bicycle-kinematic"; });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  r = mutate([](json& d) { d["format"] = "other"; });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  // Versions that would wrap around in a narrower integer type are not version 1.
  for (const json& v : {json(4294967297LL), json(-4294967295LL), json(-1), json(1.0)}) {
    r = mutate([&](json& d) { d["format_version"] = v; });
    EXPECT_EQ(r.verdict, Verdict::malformed) << v.dump();
    r = mutate([&](json& d) { d["model"]["version"] = v; });
    EXPECT_EQ(r.verdict, Verdict::malformed) << v.dump();
  }
  r = mutate([](json& d) { d["tool"] = "anything"; });  // informational
  EXPECT_EQ(r.verdict, Verdict::valid);
}

}  // namespace
}  // namespace trailercert::check
