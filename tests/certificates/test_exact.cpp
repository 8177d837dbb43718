// The checker's exact arithmetic: number syntax, rounding of rationals to doubles, and the
// fraction-free LDL^T against a plain rational LDL^T and Sylvester's criterion.
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "exact.hpp"
#include "trailercert/certificate_format.hpp"

namespace trailercert::check {
namespace {

using certificate::FormatError;

TEST(ExactNumbers, HexFloatsRoundTripEveryDouble) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::uint64_t> bits;
  for (int i = 0; i < 20000; ++i) {
    double x = std::bit_cast<double>(bits(rng));
    if (!std::isfinite(x)) continue;
    const std::string text = certificate::hex_float(x);
    EXPECT_EQ(parse_exact(text, "f"), mpq_class(x)) << text;
    EXPECT_EQ(parse_exact_double(text, "f"), x) << text;
  }
  for (double x : {0.0, -0.0, DBL_MIN, DBL_MAX, std::numeric_limits<double>::denorm_min(), -1.5, 0.1}) {
    EXPECT_EQ(parse_exact(certificate::hex_float(x), "f"), mpq_class(x));
  }
}

TEST(ExactNumbers, RationalsAndHexForms) {
  EXPECT_EQ(parse_exact("-7/20", "f"), mpq_class(-7, 20));
  EXPECT_EQ(parse_exact("14/40", "f"), mpq_class(7, 20));  // canonical
  EXPECT_EQ(parse_exact("3", "f"), mpq_class(3));
  EXPECT_EQ(parse_exact("0x1.8p+1", "f"), mpq_class(3));
  EXPECT_EQ(parse_exact("0X.8P0", "f"), mpq_class(1, 2));
  EXPECT_EQ(parse_exact("-0x10p-4", "f"), mpq_class(-1));
  // Beyond double precision, still exact: 1 + 2^-100.
  mpq_class expected(1);
  expected += mpq_class(1, mpz_class(1) << 100);
  EXPECT_EQ(parse_exact("0x1.0000000000000000000000001p+0", "f"), expected);
  EXPECT_THROW(parse_exact_double("0x1.0000000000000000000000001p+0", "f"), FormatError);
  EXPECT_THROW(parse_exact_double("1/3", "f"), FormatError);
  EXPECT_EQ(parse_exact_double("1/4", "f"), 0.25);
}

TEST(ExactNumbers, RejectsWhatIsNotANumberOfTheFormat) {
  for (const char* bad : {"", "-", "NaN", "nan", "Inf", "-inf", "infinity", "1.5", "1e3", "0x", "0x1", "0xp+1",
                          "0x1.2.3p+0", "0x1p", "0x1p+", "0x1p+123456", "0x1p+99999", "1/0", "1/", "/2", "1/-2",
                          "--1", "+-1", " 1", "1 ", "0x1g+1", "0x1p1.5", "1/2/3"}) {
    EXPECT_THROW(parse_exact(bad, "field.path"), FormatError) << bad;
  }
  try {
    parse_exact("NaN", "lyapunov.P[0][0]");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_EQ(e.field(), "lyapunov.P[0][0]");
  }
  EXPECT_THROW(parse_exact(std::string(1000000, '7'), "f"), FormatError);  // a 10^6-digit number
  EXPECT_THROW(parse_exact_double(std::string(400, '9'), "f"), FormatError);  // beyond DBL_MAX
}

TEST(ExactNumbers, DirectedRoundingDecidesComparisonsExactly) {
  const mpq_class third(1, 3);
  const double up = round_up(third), down = round_down(third);
  EXPECT_GT(mpq_class(up), third);
  EXPECT_LT(mpq_class(down), third);
  EXPECT_EQ(std::nextafter(down, 1.0), up);
  EXPECT_EQ(round_up(mpq_class(0.5)), 0.5);
  EXPECT_EQ(round_down(mpq_class(0.5)), 0.5);
  EXPECT_EQ(round_up(mpq_class(-1, 3)), -down);
  mpq_class huge(mpz_class(1) << 2000);
  EXPECT_EQ(round_up(huge), std::numeric_limits<double>::infinity());
  EXPECT_EQ(round_down(huge), DBL_MAX);
  mpq_class tiny(mpz_class(1), mpz_class(1) << 2000);
  EXPECT_EQ(round_up(tiny), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(round_down(tiny), 0.0);
}

// Plain rational LDL^T: the reference for the fraction-free version.
std::vector<mpq_class> rational_pivots(std::vector<mpq_class> M, std::size_t n) {
  std::vector<mpq_class> d;
  for (std::size_t k = 0; k < n; ++k) {
    d.push_back(M[k * n + k]);
    if (sgn(d.back()) <= 0) break;
    for (std::size_t i = k + 1; i < n; ++i) {
      for (std::size_t j = k + 1; j < n; ++j) M[i * n + j] -= M[i * n + k] * M[k * n + j] / d.back();
    }
  }
  return d;
}

TEST(ExactLdlt, AgreesWithRationalEliminationOnRandomSymmetricMatrices) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> num(-9, 9), den(1, 7), size(1, 6);
  int definite = 0, indefinite = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t n = static_cast<std::size_t>(size(rng));
    std::vector<mpq_class> M(n * n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j <= i; ++j) {
        mpq_class q(num(rng), den(rng));
        q.canonicalize();
        M[i * n + j] = M[j * n + i] = q;
      }
      if (trial % 2 == 0) M[i * n + i] += 20;  // half of them diagonally dominant: definite
    }
    const std::vector<mpq_class> d = rational_pivots(M, n);
    const auto pivot = first_nonpositive_pivot(M, n);
    if (sgn(d.back()) > 0 && d.size() == n) {
      EXPECT_FALSE(pivot.has_value());
      ++definite;
    } else {
      ASSERT_TRUE(pivot.has_value());
      EXPECT_EQ(pivot->index, d.size() - 1);
      EXPECT_EQ(pivot->value, d.back());  // the same pivot, exactly
      ++indefinite;
    }
  }
  EXPECT_GT(definite, 150);
  EXPECT_GT(indefinite, 50);
}

TEST(ExactLdlt, SemidefiniteAndTinyMarginsAreDecidedExactly) {
  // [[1, 1], [1, 1]] is singular: the second pivot is exactly 0, not positive.
  auto p = first_nonpositive_pivot({1, 1, 1, 1}, 2);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->index, 1U);
  EXPECT_EQ(p->value, 0);
  // [[1, 1], [1, 1 + 2^-1074]] is definite, however close to singular.
  mpq_class tiny(mpz_class(1), mpz_class(1) << 1074);
  EXPECT_FALSE(first_nonpositive_pivot({1, 1, 1, mpq_class(1) + tiny}, 2));
  EXPECT_TRUE(first_nonpositive_pivot({1, 1, 1, mpq_class(1) - tiny}, 2));
  EXPECT_TRUE(first_nonpositive_pivot({-1}, 1));
}

}  // namespace
}  // namespace trailercert::check
