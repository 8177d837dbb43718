// trailercert::certificate — the certificate format's names, versions, number encoding and JSON
// reader (the full specification is docs/certificate-format.md; the schema is
// docs/certificate.schema.json).  The bottom of the dependency graph: nlohmann-json only.
//
//   std::string s = certificate::hex_float(0.1);          // "0x1.999999999999ap-4"
//   nlohmann::json doc = certificate::parse_strict(text);  // FormatError on duplicate keys etc.
//
// Exact numbers.  Every value a certificate's claims depend on is a JSON string holding either a
// C99 hexadecimal floating constant ("-0x1.8p+1") or an exact rational ("-3", "7/20").  Plain
// JSON numbers appear only in the integer fields "format_version" and "model.version" and in the
// informational sections ("solver", "simulation", the "ldi.proof" counters).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace trailercert::certificate {

inline constexpr std::string_view kFormatName = "trailercert-certificate";
inline constexpr int kFormatVersion = 1;
inline constexpr std::string_view kModelId = "n-trailer-frenet-path-error";
inline constexpr int kModelVersion = 1;

// Reader limits (docs/certificate-format.md, "Limits"): anything beyond is malformed.
inline constexpr int kMaxDepth = 16;                         // nesting of arrays and objects
inline constexpr std::size_t kMaxNumberLength = 1100;        // characters in one exact number
inline constexpr std::size_t kMaxDocumentBytes = std::size_t{1} << 30;
inline constexpr std::size_t kMaxTrailers = 10;
// Exact matrices: the least common denominator of each of P, K, all vertices' A, all vertices'
// B may have at most this many bits (every set of doubles has at most 1074), which keeps the
// exact elimination polynomial in the document's size.
inline constexpr std::size_t kMaxDenominatorBits = 1100;

// A certificate that breaks the format: `field` is the JSON path ("ldi.vertices[3].A[0][1]"),
// empty for errors of the JSON text itself.
class FormatError : public std::runtime_error {
 public:
  FormatError(std::string field, const std::string& reason)
      : std::runtime_error((field.empty() ? std::string() : field + ": ") + reason), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

// A double written so that it round-trips exactly: printf's "%a", e.g. "0x1.4p+2", "-0x0p+0".
std::string hex_float(double value);

// Parses JSON text with the format's extra rules: no duplicate keys in an object, nesting at most
// kMaxDepth, at most kMaxDocumentBytes, nothing after the document.  Throws FormatError.
nlohmann::json parse_strict(std::string_view text);

// Writes a temporary file in the same directory, flushes it to disk and renames it over `path`,
// so readers see either the old or the new contents, never a half-written file.  On failure throws
// std::runtime_error naming `path` and the errno text, and removes the temporary file.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace trailercert::certificate
