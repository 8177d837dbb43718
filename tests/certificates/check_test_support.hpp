// Helpers shared by the checker's tests (test_check.cpp, test_check_mutations.cpp): the shipped
// example certificates as JSON, and one mutation of a certificate checked.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "trailercert/certificate_format.hpp"
#include "trailercert/check.hpp"

namespace trailercert::check::test_support {

namespace fs = std::filesystem;
using nlohmann::json;
inline const fs::path kExamples = TRAILERCERT_EXAMPLES_DIR;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The default certificate: truck-dolly-trailer reversing, 4 states, 1,024 vertices.
inline const json& truck() {
  static const json doc = json::parse(slurp(kExamples / "truck-dolly-trailer-backward.json"));
  return doc;
}

// The smallest shipped certificate: 2 states, 2 vertices, 2 boxes.
inline const json& bicycle() {
  static const json doc = json::parse(slurp(kExamples / "bicycle-backward.json"));
  return doc;
}

inline Result check_json(const json& doc) { return check_certificate(doc.dump(), "<mutant>"); }

inline Result mutate(const std::function<void(json&)>& change, const json& original = truck()) {
  json doc = original;
  change(doc);
  return check_json(doc);
}

inline double value(const json& v) { return std::strtod(v.get<std::string>().c_str(), nullptr); }
inline std::string hex(double x) { return certificate::hex_float(x); }

// Index of a vertex entry that varies (differs between vertices 0 and some other vertex).
struct Varying {
  std::string matrix;
  std::size_t row = 0, col = 0;
};
inline Varying first_varying(const json& doc) {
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

}  // namespace trailercert::check::test_support
