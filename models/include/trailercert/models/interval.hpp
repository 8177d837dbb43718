// Interval arithmetic with outward rounding, the third scalar type of the templated models.
//
// Every operation returns an interval that contains the exact real result for every choice of
// real numbers in its operands.  How that is ensured, without changing the FPU rounding mode:
//  * +, -, *, /, sqrt are correctly rounded in IEEE 754 round-to-nearest, so the exact result lies
//    within half an ulp of the computed one; one step of std::nextafter outwards encloses it.
//  * sin, cos, tan, atan come from the C library.  glibc documents errors of at most 1-2 ulp for
//    these on x86-64 ("Known Maximum Errors in Math Functions"); we widen by kLibmUlps = 4 ulp.
//    Extrema of sin and cos inside an interval are found from enclosures of multiples of pi, so
//    their location is never decided by a rounded comparison.
// Division by an interval that contains zero, and tan over a possible pole, give the whole real
// line: still an enclosure, and the caller (a branch-and-bound proof) splits the box.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <stdexcept>

namespace trailercert {

class Interval {
 public:
  constexpr Interval() = default;
  // Implicit on purpose: templated model code mixes scalars and constants, e.g. T(1) / L2.
  constexpr Interval(double value) : lo_(value), hi_(value) {}  // NOLINT(google-explicit-constructor)
  Interval(double lo, double hi) : lo_(lo), hi_(hi) {
    if (!(lo <= hi)) throw std::invalid_argument("Interval: need lo <= hi and no NaN");
  }

  static Interval entire() {
    constexpr double inf = std::numeric_limits<double>::infinity();
    return Interval(-inf, inf);
  }
  // An enclosure of pi (the double nearest pi is below pi).
  static Interval pi() {
    constexpr double p = 3.141592653589793;
    return Interval(p, std::nextafter(p, 4.0));
  }

  double lo() const { return lo_; }
  double hi() const { return hi_; }
  double mid() const { return lo_ == hi_ ? lo_ : 0.5 * lo_ + 0.5 * hi_; }
  double width() const { return hi_ - lo_; }
  bool contains(double x) const { return lo_ <= x && x <= hi_; }
  bool contains(const Interval& x) const { return lo_ <= x.lo_ && x.hi_ <= hi_; }
  bool is_finite() const { return std::isfinite(lo_) && std::isfinite(hi_); }

  Interval& operator+=(const Interval& b);
  Interval& operator-=(const Interval& b);
  Interval& operator*=(const Interval& b);
  Interval& operator/=(const Interval& b);

 private:
  double lo_ = 0.0;
  double hi_ = 0.0;
};

namespace interval_detail {
// One ulp outwards: encloses a correctly rounded (round-to-nearest) elementary operation.  The
// same as std::nextafter(x, +-inf), on the bit pattern (the hot path of every interval proof):
// IEEE 754 doubles of one sign are ordered like their bit patterns.
inline double up(double x) {
  if (std::isnan(x) || x == std::numeric_limits<double>::infinity()) return x;
  if (x == 0.0) return std::numeric_limits<double>::denorm_min();
  const auto bits = std::bit_cast<std::uint64_t>(x);
  return std::bit_cast<double>(x > 0.0 ? bits + 1 : bits - 1);
}
inline double down(double x) { return -up(-x); }
inline bool is_zero(const Interval& a) { return a.lo() == 0.0 && a.hi() == 0.0; }
// 0 * inf occurs only for unbounded operands; the product of a zero bound is zero then.
inline double mul_or_zero(double a, double b) { return (a == 0.0 || b == 0.0) ? 0.0 : a * b; }
}  // namespace interval_detail

// + - * are inline: they are most of the work of an interval proof.  Adding or multiplying by an
// exact 0, or multiplying by an exact +-1, is exact and is not widened.
inline Interval operator-(const Interval& a) { return Interval(-a.hi(), -a.lo()); }
inline Interval operator+(const Interval& a) { return a; }
inline Interval operator+(const Interval& a, const Interval& b) {
  using namespace interval_detail;
  if (is_zero(a)) return b;
  if (is_zero(b)) return a;
  return Interval(down(a.lo() + b.lo()), up(a.hi() + b.hi()));
}
inline Interval operator-(const Interval& a, const Interval& b) {
  using namespace interval_detail;
  if (is_zero(b)) return a;
  if (is_zero(a)) return -b;
  return Interval(down(a.lo() - b.hi()), up(a.hi() - b.lo()));
}
inline Interval operator*(const Interval& a, const Interval& b) {
  using namespace interval_detail;
  const bool a_point = a.lo() == a.hi(), b_point = b.lo() == b.hi();
  if ((a_point && a.lo() == 0.0) || (b_point && b.lo() == 0.0)) return Interval(0.0);
  if (a_point && (a.lo() == 1.0 || a.lo() == -1.0)) return a.lo() > 0.0 ? b : -b;
  if (b_point && (b.lo() == 1.0 || b.lo() == -1.0)) return b.lo() > 0.0 ? a : -a;
  if (a_point && b_point) {
    // A product that is exact needs no widening.  The FMA residual a b - p is itself exact only
    // when p does not underflow (|p| >= 2^-969 leaves room for its 106 bits); below that, widen.
    const double p = a.lo() * b.lo();
    const bool exact = std::abs(p) >= 0x1p-969 && std::fma(a.lo(), b.lo(), -p) == 0.0;
    return exact ? Interval(p) : Interval(down(p), up(p));
  }
  const double p0 = mul_or_zero(a.lo(), b.lo()), p1 = mul_or_zero(a.lo(), b.hi()), p2 = mul_or_zero(a.hi(), b.lo()),
               p3 = mul_or_zero(a.hi(), b.hi());
  return Interval(down(std::min(std::min(p0, p1), std::min(p2, p3))), up(std::max(std::max(p0, p1), std::max(p2, p3))));
}
Interval operator/(const Interval& a, const Interval& b);

// Hull of two intervals.
Interval hull(const Interval& a, const Interval& b);

// Elementary functions (found by argument-dependent lookup from templated model code).
Interval sqrt(const Interval& x);  // throws std::domain_error when x lies entirely below 0
Interval sin(const Interval& x);
Interval cos(const Interval& x);
Interval tan(const Interval& x);
Interval atan(const Interval& x);
Interval abs(const Interval& x);
Interval square(const Interval& x);  // tighter than x * x when x contains 0

std::ostream& operator<<(std::ostream& os, const Interval& x);

}  // namespace trailercert
