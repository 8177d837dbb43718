// The independent checker: every shipped certificate passes; a mutation of each claim of the
// smallest certificate is rejected with that claim (test_check_mutations.cpp mutates the default
// certificate); malformed input is exit 2, never a crash.
#include <limits>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "check_test_support.hpp"

namespace trailercert::check {
namespace {

using namespace test_support;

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
// CheckMutations.* (test_check_mutations.cpp: the same rejections on the 1,024-vertex truck
// certificate, 2-3 s a check there) in Release only.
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
