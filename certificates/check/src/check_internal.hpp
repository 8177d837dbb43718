// Private to the checker: the decoding helpers check.cpp and check_hybrid.cpp share (every
// failure is a certificate::FormatError naming the JSON path), and the hybrid certificate's entry
// points (docs/certificate-format.md, "Hybrid certificates").
#pragma once

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <gmpxx.h>
#include <nlohmann/json.hpp>

#include "trailercert/check.hpp"

namespace trailercert::check::detail {

using Rationals = std::vector<mpq_class>;

// A claim that does not hold: which claim, where, and why (with by how much).
struct ClaimFailure {
  std::string claim, where, detail;
};

std::string number_text(double v);
std::string number_text(const mpq_class& q);  // a double near q, for messages

std::string child(const std::string& path, const std::string& key);  // "a.b"
std::string item(const std::string& path, std::size_t i);            // "a[3]"
const nlohmann::json& member(const nlohmann::json& object, const std::string& key, const std::string& path);
const std::string& text_at(const nlohmann::json& v, const std::string& path);
mpq_class exact_at(const nlohmann::json& v, const std::string& path);
// An array; with size != 0 it must have exactly that many elements.
const nlohmann::json& array_at(const nlohmann::json& v, const std::string& path, std::size_t size);
// A rows x cols matrix of exact numbers appended row-major to `out`.
void matrix_at(const nlohmann::json& v, const std::string& path, std::size_t rows, std::size_t cols, Rationals& out);
// A version number: a JSON integer from 0 to 1000000 written without a sign.
int integer_at(const nlohmann::json& v, const std::string& path);
// The least common denominator of `values`, at most certificate::kMaxDenominatorBits bits.
mpz_class limited_denominator(const Rationals& values, const std::string& path);

// ---- Hybrid certificates (check_hybrid.cpp) ---------------------------------------------------

inline constexpr const char* kHybridFormatName = "trailercert-hybrid-certificate";
inline constexpr int kHybridFormatVersion = 1;

// Whether the document says it is a hybrid certificate (its "format" member).
bool is_hybrid(const nlohmann::json& doc);
struct Hybrid;
// Decodes a hybrid certificate; FormatError when it is malformed.
std::shared_ptr<const Hybrid> decode_hybrid(const nlohmann::json& doc);
// Fills what was checked into `r` (vehicle, direction "hybrid", states, modes, nodes, edges) and
// proves the claims in order: the first false one, or nothing when all hold.
std::optional<ClaimFailure> check_hybrid(const Hybrid& h, Result& r);

}  // namespace trailercert::check::detail
