// Exact numbers for the checker: the format's number strings read into GMP rationals, rationals
// rounded to doubles in a chosen direction, and positive definiteness by exact LDL^T.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <gmpxx.h>

namespace trailercert::check {

// A hex float ("-0x1.8p+1") or an exact rational ("3", "-7/20"); FormatError (naming `field`)
// for anything else, including NaN/Inf spellings, exponents beyond +-16384 and strings longer
// than certificate::kMaxNumberLength.
mpq_class parse_exact(const std::string& text, const std::string& field);
// The same, and the value must be a finite double exactly (geometry, parameter set, boxes).
double parse_exact_double(const std::string& text, const std::string& field);

// The smallest double >= q and the largest double <= q (+-infinity beyond the double range).
double round_up(const mpq_class& q);
double round_down(const mpq_class& q);
// A double near q for messages (the nearest up to rounding; never used to decide).
double approximate(const mpq_class& q);

// The first pivot of the exact LDL^T factorization of the symmetric n x n matrix M (row-major)
// that is not positive, or nothing when M is positive definite: M = L D L^T with unit lower
// triangular L and D = diag(d_k) exists with every d_k > 0 exactly when M > 0.  Computed
// fraction-free over the integers (Bareiss): M = N / scale with N integer, scale > 0.
struct Pivot {
  std::size_t index = 0;
  mpq_class value;  // d_index <= 0
};
std::optional<Pivot> first_nonpositive_pivot(const std::vector<mpq_class>& M, std::size_t n);
std::optional<Pivot> first_nonpositive_pivot_scaled(std::vector<mpz_class> N, std::size_t n, const mpz_class& scale);

// The least common multiple of the denominators, and the values times it (integers).
mpz_class common_denominator(const std::vector<mpq_class>& values);
std::vector<mpz_class> scaled_to_integers(const std::vector<mpq_class>& values, const mpz_class& denominator);

}  // namespace trailercert::check
