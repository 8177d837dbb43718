#include "exact.hpp"

#include <cctype>
#include <cfloat>
#include <cmath>
#include <limits>

#include "trailercert/certificate_format.hpp"

namespace trailercert::check {
namespace {

using certificate::FormatError;

bool all_digits(const std::string& s, int base) {
  if (s.empty()) return false;
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (base == 16 ? !std::isxdigit(u) : !std::isdigit(u)) return false;
  }
  return true;
}

constexpr long kMaxBinaryExponent = 16384;

// "[-+]0x<hex>[.<hex>]p[-+]<dec>" exactly: mantissa * 2^(exponent - 4 * fraction digits).
mpq_class parse_hex(const std::string& text, std::size_t at, bool negative, const std::string& field) {
  const std::size_t p = text.find_first_of("pP", at);
  if (p == std::string::npos) throw FormatError(field, "\"" + text + "\": a hex float needs a binary exponent (p...)");
  const std::string mantissa = text.substr(at, p - at);
  const std::size_t dot = mantissa.find('.');
  std::string digits = mantissa, fraction;
  if (dot != std::string::npos) {
    digits = mantissa.substr(0, dot);
    fraction = mantissa.substr(dot + 1);
  }
  if ((digits.empty() && fraction.empty()) || (!digits.empty() && !all_digits(digits, 16)) ||
      (!fraction.empty() && !all_digits(fraction, 16))) {
    throw FormatError(field, "\"" + text + "\": the mantissa of a hex float must be hex digits with at most one point");
  }
  std::string exponent = text.substr(p + 1);
  bool exponent_negative = false;
  if (!exponent.empty() && (exponent[0] == '+' || exponent[0] == '-')) {
    exponent_negative = exponent[0] == '-';
    exponent.erase(0, 1);
  }
  if (!all_digits(exponent, 10) || exponent.size() > 5) {
    throw FormatError(field, "\"" + text + "\": the binary exponent must be 1 to 5 decimal digits");
  }
  long e = std::stol(exponent);
  if (e > kMaxBinaryExponent) {
    throw FormatError(field, "\"" + text + "\": binary exponent beyond +-" + std::to_string(kMaxBinaryExponent));
  }
  if (exponent_negative) e = -e;
  e -= 4 * static_cast<long>(fraction.size());
  mpz_class m(digits + fraction, 16);
  if (negative) m = -m;
  mpq_class q(m);
  if (e >= 0) {
    mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(e));
  } else {
    mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-e));
  }
  return q;
}

}  // namespace

mpq_class parse_exact(const std::string& text, const std::string& field) {
  if (text.size() > certificate::kMaxNumberLength) {
    throw FormatError(field, "a number of " + std::to_string(text.size()) + " characters; at most " +
                                 std::to_string(certificate::kMaxNumberLength) + " are accepted");
  }
  std::size_t at = 0;
  bool negative = false;
  if (!text.empty() && (text[0] == '-' || text[0] == '+')) {
    negative = text[0] == '-';
    at = 1;
  }
  if (text.size() > at + 1 && text[at] == '0' && (text[at + 1] == 'x' || text[at + 1] == 'X')) {
    return parse_hex(text, at + 2, negative, field);
  }
  const std::size_t slash = text.find('/', at);
  const std::string numerator = text.substr(at, slash == std::string::npos ? std::string::npos : slash - at);
  const std::string denominator = slash == std::string::npos ? "1" : text.substr(slash + 1);
  if (!all_digits(numerator, 10) || !all_digits(denominator, 10)) {
    throw FormatError(field, "\"" + text + "\" is not an exact number (a C99 hex float such as \"0x1.8p+1\" or a rational such as \"-7/20\")");
  }
  const mpz_class den(denominator, 10);
  if (den == 0) throw FormatError(field, "\"" + text + "\": zero denominator");
  mpq_class q(mpz_class(numerator, 10), den);
  q.canonicalize();
  return negative ? mpq_class(-q) : q;
}

double parse_exact_double(const std::string& text, const std::string& field) {
  const mpq_class q = parse_exact(text, field);
  const double d = round_down(q);
  if (!std::isfinite(d) || mpq_class(d) != q) {
    throw FormatError(field, "\"" + text + "\" is not exactly a finite double (this field must be one)");
  }
  return d;
}

double round_up(const mpq_class& q) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (q > mpq_class(DBL_MAX)) return inf;
  if (q < mpq_class(-DBL_MAX)) return -DBL_MAX;
  double d = q.get_d();  // truncates towards zero: within an ulp or two of q
  while (mpq_class(d) < q) d = std::nextafter(d, inf);  // stays finite: q <= DBL_MAX
  // Step down while the double below is still >= q; never to -inf (GMP has no infinities).
  for (double below = std::nextafter(d, -inf); std::isfinite(below) && mpq_class(below) >= q;
       below = std::nextafter(d, -inf)) {
    d = below;
  }
  return d;
}

double round_down(const mpq_class& q) {
  const double d = -round_up(-q);
  return d == 0.0 ? 0.0 : d;  // +0, not -0, in messages
}

double approximate(const mpq_class& q) { return round_down(q); }

std::optional<Pivot> first_nonpositive_pivot_scaled(std::vector<mpz_class> N, std::size_t n, const mpz_class& scale) {
  // Bareiss' fraction-free elimination: after step k, N(k, k) is the leading principal minor
  // Delta_{k+1} of the integer matrix and every division is exact.  The LDL^T pivots of
  // M = N / scale are d_k = Delta_{k+1} / (Delta_k scale), so the first minor that is not
  // positive is the first pivot that is not (Sylvester's criterion, minor by minor).
  auto at = [&](std::size_t i, std::size_t j) -> mpz_class& { return N[i * n + j]; };
  mpz_class previous = 1;
  for (std::size_t k = 0; k < n; ++k) {
    if (sgn(at(k, k)) <= 0) {
      mpq_class d(at(k, k), previous * scale);
      d.canonicalize();
      return Pivot{k, d};
    }
    for (std::size_t i = k + 1; i < n; ++i) {
      for (std::size_t j = k + 1; j <= i; ++j) {  // the lower triangle; N stays symmetric
        mpz_class t = at(k, k) * at(i, j) - at(i, k) * at(j, k);
        mpz_divexact(at(i, j).get_mpz_t(), t.get_mpz_t(), previous.get_mpz_t());
      }
    }
    previous = at(k, k);
  }
  return std::nullopt;
}

mpz_class common_denominator(const std::vector<mpq_class>& values) {
  mpz_class d = 1;
  for (const mpq_class& q : values) mpz_lcm(d.get_mpz_t(), d.get_mpz_t(), q.get_den_mpz_t());
  return d;
}

std::vector<mpz_class> scaled_to_integers(const std::vector<mpq_class>& values, const mpz_class& denominator) {
  std::vector<mpz_class> out;
  out.reserve(values.size());
  for (const mpq_class& q : values) out.push_back(q.get_num() * (denominator / q.get_den()));
  return out;
}

std::optional<Pivot> first_nonpositive_pivot(const std::vector<mpq_class>& M, std::size_t n) {
  const mpz_class d = common_denominator(M);
  return first_nonpositive_pivot_scaled(scaled_to_integers(M, d), n, d);
}

}  // namespace trailercert::check
