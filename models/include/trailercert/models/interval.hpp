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
#include <cmath>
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

Interval operator+(const Interval& a, const Interval& b);
Interval operator-(const Interval& a, const Interval& b);
Interval operator*(const Interval& a, const Interval& b);
Interval operator/(const Interval& a, const Interval& b);
Interval operator-(const Interval& a);
inline Interval operator+(const Interval& a) { return a; }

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
