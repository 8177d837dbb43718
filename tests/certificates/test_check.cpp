// The independent checker: every shipped certificate passes; one mutation at a time is rejected
// with the claim it breaks (or accepted when the claims stay true); malformed input is exit 2,
// never a crash.
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "trailercert/certificate_format.hpp"
#include "trailercert/check.hpp"

namespace trailercert::check {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
const fs::path kExamples = TRAILERCERT_EXAMPLES_DIR;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const json& truck() {
  static const json doc = json::parse(slurp(kExamples / "truck-dolly-trailer-backward.json"));
  return doc;
}

// The smallest shipped certificate: 2 states, 2 vertices, 2 boxes.
const json& bicycle() {
  static const json doc = json::parse(slurp(kExamples / "bicycle-backward.json"));
  return doc;
}

Result check_json(const json& doc) { return check_certificate(doc.dump(), "<mutant>"); }

Result mutate(const std::function<void(json&)>& change, const json& original = truck()) {
  json doc = original;
  change(doc);
  return check_json(doc);
}

double value(const json& v) { return std::strtod(v.get<std::string>().c_str(), nullptr); }
std::string hex(double x) { return certificate::hex_float(x); }

// Index of a vertex entry that varies (differs between vertices 0 and some other vertex).
struct Varying {
  std::string matrix;
  std::size_t row = 0, col = 0;
};
Varying first_varying(const json& doc) {
  const json& v = doc["ldi"]["vertices"];
  for (const char* m : {"A", "B"}) {
    for (std::size_t i = 0; i < v[0][m].size(); ++i) {
      for (std::size_t j = 0; j < v[0][m][i].size(); ++j) {
        for (const json& other : v) {
          if (other[m][i][j] != v[0][m][i][j]) return {m, i, j};
        }
      }
    }
  }
  return {};
}

TEST(Check, EveryShippedCertificatePasses) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kExamples)) {
    if (entry.path().extension() != ".json") continue;
    const Result r = check_certificate_file(entry.path());
    EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();
    EXPECT_GT(r.direction == "hybrid" ? r.edges : r.boxes, 0U);  // the hybrid example has edges, not boxes
    ++count;
  }
  EXPECT_GE(count, 4);
  const Result r = check_json(truck());
  EXPECT_EQ(r.vertices, 1024U);
  EXPECT_EQ(r.varying_entries, 10U);
  EXPECT_EQ(r.states, 4U);
}

// Every claim's rejection on the smallest certificate.  CI runs this under ASan + UBSan, and
// CheckMutations.* below (the same rejections on the 1,024-vertex truck certificate, 2-3 s a check
// there) in Release only (tools/run-tests.sh).
TEST(CheckRejections, EveryClaimOfTheSmallestCertificate) {
  const json& b = bicycle();
  ASSERT_EQ(check_json(b).verdict, Verdict::valid);
  Result r = mutate([](json& d) { d["controller"]["K"][0][1] = hex(-value(d["controller"]["K"][0][1])); }, b);
  EXPECT_EQ(r.claim, "vertex-lmi") << r.Summary();
  EXPECT_NE(r.detail.find("pivot"), std::string::npos) << r.Summary();
  r = mutate([](json& d) { d["decay_rate"] = "1"; }, b);
  EXPECT_EQ(r.claim, "vertex-lmi") << r.Summary();
  r = mutate([](json& d) { d["margins"]["perturbation_bound"] = "0"; }, b);
  EXPECT_EQ(r.claim, "perturbation") << r.Summary();
  r = mutate([](json& d) { d["lyapunov"]["P"][0][0] = "-1"; }, b);
  EXPECT_EQ(r.claim, "lyapunov") << r.Summary();
  r = mutate([](json& d) { d["ldi"]["proof"]["boxes"].erase(d["ldi"]["proof"]["boxes"].begin()); }, b);
  EXPECT_EQ(r.claim, "coverage") << r.Summary();
  EXPECT_NE(r.detail.find("in no box"), std::string::npos) << r.Summary();
  const Varying e = first_varying(b);
  ASSERT_FALSE(e.matrix.empty());
  const double v0 = value(b["ldi"]["vertices"][0][e.matrix][e.row][e.col]);
  const double v1 = value(b["ldi"]["vertices"][1][e.matrix][e.row][e.col]);
  const std::size_t hi = v1 > v0 ? 1 : 0;
  // The upper end of the varying entry's range moved to its middle: the vertices still are the
  // corners of their (smaller) box, which no longer encloses the proved one.
  r = mutate([&](json& d) { d["ldi"]["vertices"][hi][e.matrix][e.row][e.col] = hex(0.5 * (v0 + v1)); }, b);
  EXPECT_EQ(r.claim, "enclosure") << r.Summary();
  EXPECT_NE(r.detail.find("sticks out by"), std::string::npos) << r.Summary();
  // Swapped rows of one vertex's A: entries that do not vary differ between the vertices.
  r = mutate([](json& d) { std::swap(d["ldi"]["vertices"][1]["A"][0], d["ldi"]["vertices"][1]["A"][1]); }, b);
  EXPECT_EQ(r.claim, "vertices") << r.Summary();
}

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

// ---- Malformed input ------------------------------------------------------------------------

Result check_text(const std::string& text) { return check_certificate(text, "<text>"); }

TEST(CheckMalformed, TextThatIsNotACertificate) {
  const std::string good = truck().dump();
  for (const std::string& text : {std::string(), std::string("   "), std::string("null"), std::string("[]"),
                                  std::string("{}"), std::string("\"a string\""), std::string("{\"format\": 1}"),
                                  good.substr(0, good.size() / 2), good + " trailing", std::string("\xff\xfe{}"),
                                  std::string("{\"format\": \"trailercert-certificate\"")}) {
    const Result r = check_text(text);
    EXPECT_EQ(r.verdict, Verdict::malformed) << text.substr(0, 40);
    EXPECT_FALSE(r.detail.empty());
  }
  const Result missing = check_certificate_file("/nonexistent/certificate.json");
  EXPECT_EQ(missing.verdict, Verdict::malformed);
  EXPECT_EQ(check_certificate_file(kExamples).verdict, Verdict::malformed);  // a directory
}

TEST(CheckMalformed, WrongTypesNamesTheField) {
  Result r = mutate([](json& d) { d["lyapunov"]["P"][0][0] = 1.5; });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  EXPECT_EQ(r.where, "lyapunov.P[0][0]");
  r = mutate([](json& d) { d["ldi"]["vertices"] = json::object(); });
  EXPECT_EQ(r.where, "ldi.vertices");
  r = mutate([](json& d) { d["lyapunov"]["P"][2].erase(d["lyapunov"]["P"][2].begin()); });
  EXPECT_EQ(r.where, "lyapunov.P[2]");
  r = mutate([](json& d) { d.erase("margins"); });
  EXPECT_EQ(r.where, "margins");
  EXPECT_NE(r.detail.find("missing"), std::string::npos);
  r = mutate([](json& d) { d["ldi"]["proof"]["boxes"][3]["lo"][1] = "1/3"; });  // not a double
  EXPECT_EQ(r.where, "ldi.proof.boxes[3].lo[1]");
  for (const char* s : {"NaN", "Inf", "-Infinity", "nan", "0x1p+99999"}) {
    r = mutate([&](json& d) { d["decay_rate"] = s; });
    EXPECT_EQ(r.verdict, Verdict::malformed) << s;
    EXPECT_EQ(r.where, "decay_rate") << s;
  }
}

TEST(CheckMalformed, ExtremeDoublesAreDecidedNotCrashedOn) {
  const std::string max = hex(std::numeric_limits<double>::max());
  Result r = mutate([&](json& d) { d["vehicle"]["truck"]["wheelbase"] = max; });
  EXPECT_EQ(r.verdict, Verdict::valid);  // the wheelbase does not enter the claims (see above)
  r = mutate([&](json& d) { d["vehicle"]["truck"]["wheelbase"] = "-" + max; });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  r = mutate([&](json& d) { d["ldi"]["proof"]["boxes"][0]["lo"][0] = "-" + max; });
  EXPECT_EQ(r.claim, "coverage");
  r = mutate([&](json& d) { d["margins"]["perturbation_bound"] = max; });
  EXPECT_EQ(r.claim, "perturbation");
  EXPECT_NE(r.detail.find("1.7976931348623157e+308"), std::string::npos) << r.detail;
  r = mutate([&](json& d) { d["ldi"]["fixed_radius"]["A"][1][1] = max; });
  EXPECT_EQ(r.claim, "perturbation");
}

TEST(CheckMalformed, ResourceLimits) {
  // More trailers than the format allows.
  Result r = mutate([](json& d) {
    for (int i = 0; i < 10; ++i) d["vehicle"]["trailers"].push_back(d["vehicle"]["trailers"][0]);
  });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  EXPECT_EQ(r.where, "vehicle.trailers");
  // Rationals whose common denominator would make exact elimination explode.
  r = mutate([](json& d) {
    d["lyapunov"]["P"][0][0] = "1/" + std::string(400, '7');
    d["lyapunov"]["P"][1][1] = "1/" + std::string(400, '3');
  });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  EXPECT_EQ(r.where, "lyapunov.P");
  // A zero decodes to +0 (messages never print -0).
  r = mutate([](json& d) { d["ldi"]["proof"]["boxes"][0]["hi"][2] = "-0x0p+0"; });
  EXPECT_EQ(r.detail.find("-0,"), std::string::npos) << r.detail;
}

TEST(CheckMalformed, InvalidUtf8StillGivesPrintableReports) {
  for (const std::string& text : {std::string("\xff\xfe{}"), std::string("{\"format\": \"\xc3\x28\"}"),
                                  std::string("{\"a\":\x01}")}) {
    // Names with a stray byte, an encoded surrogate, an overlong form, a code point > U+10FFFF.
    for (const char* name : {"bad\xffname.json", "s\xed\xa0\x80.json", "o\xe0\x80\xaf.json", "b\xf4\x90\x80\x80.json"}) {
      const Result r = check_certificate(text, name);
      EXPECT_NO_THROW((void)to_json({r}).dump()) << name;
    }
    const Result r = check_certificate(text, "bad\xffname.json");
    EXPECT_EQ(r.verdict, Verdict::malformed);
    EXPECT_NO_THROW((void)to_json({r}).dump());
    EXPECT_EQ(to_junit({r}).find('\xff'), std::string::npos);
  }
  Result r = mutate([](json& d) { d["vehicle"]["name"] = "Lastbil \xc3\xb6"; });  // valid UTF-8 is kept
  EXPECT_EQ(r.verdict, Verdict::valid);
  EXPECT_EQ(r.vehicle, "Lastbil \xc3\xb6");
}

TEST(CheckMalformed, HugeNumbersDeepNestingAndDuplicateKeys) {
  // A 10^6-digit number, as a string and as a plain JSON number.
  Result r = mutate([](json& d) { d["decay_rate"] = std::string(1000000, '3'); });
  EXPECT_EQ(r.verdict, Verdict::malformed);
  std::string text = truck().dump();
  const std::string key = "\"decay_rate\":\"";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  const auto end = text.find('"', at + key.size());
  text.replace(at + key.size() - 1, end - (at + key.size()) + 2, std::string(1000000, '9'));
  r = check_text(text);
  EXPECT_EQ(r.verdict, Verdict::malformed) << r.detail;
  // Deep nesting, in a field the checker would not even read.
  r = check_text("{\"solver\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
  EXPECT_EQ(r.verdict, Verdict::malformed);
  EXPECT_NE(r.detail.find("nesting"), std::string::npos);
  // Duplicate keys: the second P would otherwise silently win.
  text = truck().dump();
  const auto p = text.find("\"lyapunov\":{");
  ASSERT_NE(p, std::string::npos);
  text.insert(p + std::string("\"lyapunov\":{").size(), "\"P\":[[\"1\"]],");
  r = check_text(text);
  EXPECT_EQ(r.verdict, Verdict::malformed);
  EXPECT_NE(r.detail.find("duplicate key \"P\""), std::string::npos) << r.detail;
}

TEST(CheckReports, ExitCodesJsonAndJunit) {
  const Result valid = check_json(truck());
  const Result invalid = mutate([](json& d) { d["decay_rate"] = "1"; });
  const Result malformed = check_text("{");
  EXPECT_EQ(exit_code({valid}), 0);
  EXPECT_EQ(exit_code({valid, invalid}), 1);
  EXPECT_EQ(exit_code({invalid, malformed, valid}), 2);
  const json j = to_json({valid, invalid});
  EXPECT_EQ(j["exit_code"], 1);
  EXPECT_EQ(j["certificates"][1]["claim"], "vertex-lmi");
  EXPECT_EQ(j["certificates"][0]["verdict"], "valid");
  const std::string xml = to_junit({valid, invalid, malformed});
  EXPECT_NE(xml.find("tests=\"3\" failures=\"1\" errors=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure type=\"vertex-lmi\""), std::string::npos);
  EXPECT_NE(invalid.Summary().find("claim 'vertex-lmi' is false at vertex"), std::string::npos) << invalid.Summary();
}

}  // namespace
}  // namespace trailercert::check
