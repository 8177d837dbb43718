// How results are shown: one line per certificate, JSON, and JUnit XML for CI systems.
#include <sstream>

#include "trailercert/check.hpp"

namespace trailercert::check {
namespace {

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 forbids most control characters even as references.
        out += (static_cast<unsigned char>(ch) < 0x20 && ch != '\n' && ch != '\t') ? '?' : ch;
    }
  }
  return out;
}

// A decoded hybrid certificate (its counts are reported instead of the LDI's).
bool is_hybrid(const Result& r) { return r.verdict != Verdict::malformed && r.direction == "hybrid"; }

}  // namespace

const char* to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::valid: return "valid";
    case Verdict::invalid: return "invalid";
    case Verdict::malformed: return "malformed";
  }
  return "unknown";
}

std::string Result::Summary() const {
  std::ostringstream os;
  os << source << ": " << to_string(verdict);
  if (verdict == Verdict::valid && is_hybrid(*this)) {
    os << " (" << vehicle << ", hybrid; " << modes << " modes, " << nodes << " nodes, " << edges << " edge LMIs, "
       << seconds << " s)";
  } else if (verdict == Verdict::valid) {
    os << " (" << vehicle << ", " << direction << "; " << vertices << " vertices, " << boxes << " boxes, "
       << seconds << " s)";
  } else if (verdict == Verdict::invalid) {
    os << ": claim '" << claim << "' is false at " << where << ": " << detail;
  } else {
    os << ": " << detail;
  }
  return os.str();
}

int exit_code(const std::vector<Result>& results) {
  int code = 0;
  for (const Result& r : results) {
    if (r.verdict == Verdict::malformed) return 2;
    if (r.verdict == Verdict::invalid) code = 1;
  }
  return code;
}

nlohmann::json to_json(const std::vector<Result>& results) {
  nlohmann::json list = nlohmann::json::array();
  for (const Result& r : results) {
    nlohmann::json j = {{"file", r.source}, {"verdict", to_string(r.verdict)}, {"seconds", r.seconds}};
    if (r.verdict != Verdict::valid) j.update({{"claim", r.claim}, {"where", r.where}, {"detail", r.detail}});
    if (is_hybrid(r)) {
      j.update({{"vehicle", r.vehicle}, {"direction", r.direction}, {"states", r.states}, {"modes", r.modes},
                {"nodes", r.nodes}, {"edges", r.edges}});
    } else if (r.verdict != Verdict::malformed) {
      j.update({{"vehicle", r.vehicle}, {"direction", r.direction}, {"states", r.states}, {"vertices", r.vertices},
                {"varying_entries", r.varying_entries}, {"boxes", r.boxes}});
    }
    list.push_back(std::move(j));
  }
  return {{"valid", exit_code(results) == 0}, {"exit_code", exit_code(results)}, {"certificates", list}};
}

std::string to_junit(const std::vector<Result>& results) {
  std::size_t failures = 0, errors = 0;
  double total = 0.0;
  for (const Result& r : results) {
    failures += r.verdict == Verdict::invalid;
    errors += r.verdict == Verdict::malformed;
    total += r.seconds;
  }
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
     << "<testsuites>\n<testsuite name=\"trailercert check\" tests=\"" << results.size() << "\" failures=\"" << failures
     << "\" errors=\"" << errors << "\" time=\"" << total << "\">\n";
  for (const Result& r : results) {
    os << "  <testcase classname=\"trailercert.certificate\" name=\"" << xml_escape(r.source) << "\" time=\""
       << r.seconds << "\">";
    if (r.verdict != Verdict::valid) {
      const char* tag = r.verdict == Verdict::invalid ? "failure" : "error";
      os << "\n    <" << tag << " type=\"" << xml_escape(r.claim) << "\" message=\"" << xml_escape(r.where)
         << "\">" << xml_escape(r.detail) << "</" << tag << ">";
    }
    if (is_hybrid(r)) {
      os << "\n    <system-out>hybrid: " << r.modes << " modes, " << r.nodes << " nodes, " << r.edges
         << " edge LMIs</system-out>";
    }
    if (r.verdict != Verdict::valid || is_hybrid(r)) os << "\n  ";
    os << "</testcase>\n";
  }
  os << "</testsuite>\n</testsuites>\n";
  return os.str();
}

}  // namespace trailercert::check
