#include "trailercert/models/interval.hpp"

#include <array>
#include <ostream>

namespace trailercert {
namespace {

constexpr int kLibmUlps = 4;

using interval_detail::down;
using interval_detail::up;

double down_n(double x, int n) {
  for (int i = 0; i < n; ++i) x = down(x);
  return x;
}
double up_n(double x, int n) {
  for (int i = 0; i < n; ++i) x = up(x);
  return x;
}


// Range of sin (phase = 1) or cos (phase = 0) over x.  Extrema of cos lie at k*pi, those of sin
// at pi/2 + k*pi.  A candidate extremum counts as inside when its enclosure meets x.
Interval trig_range(const Interval& x, bool is_sin) {
  if (!x.is_finite()) return Interval(-1.0, 1.0);
  const Interval pi = Interval::pi();
  if (x.width() >= 6.0 || std::abs(x.lo()) > 1e9 || std::abs(x.hi()) > 1e9) {
    return Interval(-1.0, 1.0);
  }
  auto f = [is_sin](double v) { return is_sin ? std::sin(v) : std::cos(v); };
  const double flo = f(x.lo());
  const double fhi = f(x.hi());
  double lo = std::max(-1.0, down_n(std::min(flo, fhi), kLibmUlps));
  double hi = std::min(1.0, up_n(std::max(flo, fhi), kLibmUlps));

  const Interval offset = is_sin ? pi / Interval(2.0) : Interval(0.0);
  const double k0 = std::floor(x.lo() / 3.141592653589793) - 2.0;
  for (int j = 0; j < 6; ++j) {
    const double k = k0 + j;
    const Interval critical = offset + Interval(k) * pi;
    if (critical.hi() < x.lo() || critical.lo() > x.hi()) continue;
    // cos(k pi) = (-1)^k; sin(pi/2 + k pi) = (-1)^k.
    const bool even = std::fmod(std::abs(k), 2.0) == 0.0;
    if (even) hi = 1.0; else lo = -1.0;
  }
  return Interval(lo, hi);
}

}  // namespace

Interval& Interval::operator+=(const Interval& b) { return *this = *this + b; }
Interval& Interval::operator-=(const Interval& b) { return *this = *this - b; }
Interval& Interval::operator*=(const Interval& b) { return *this = *this * b; }
Interval& Interval::operator/=(const Interval& b) { return *this = *this / b; }


Interval operator/(const Interval& a, const Interval& b) {
  if (b.lo() <= 0.0 && b.hi() >= 0.0) return Interval::entire();
  const std::array<double, 4> q = {a.lo() / b.lo(), a.lo() / b.hi(), a.hi() / b.lo(),
                                   a.hi() / b.hi()};
  const auto [mn, mx] = std::minmax_element(q.begin(), q.end());
  return Interval(down(*mn), up(*mx));
}

Interval hull(const Interval& a, const Interval& b) {
  return Interval(std::min(a.lo(), b.lo()), std::max(a.hi(), b.hi()));
}

Interval sqrt(const Interval& x) {
  if (x.hi() < 0.0) throw std::domain_error("Interval sqrt of a negative interval");
  const double lo = x.lo() <= 0.0 ? 0.0 : std::max(0.0, down(std::sqrt(x.lo())));
  return Interval(lo, up(std::sqrt(x.hi())));
}

Interval sin(const Interval& x) { return trig_range(x, true); }
Interval cos(const Interval& x) { return trig_range(x, false); }

Interval tan(const Interval& x) {
  if (!x.is_finite() || x.width() >= 3.0) return Interval::entire();
  // tan is increasing between its poles pi/2 + k pi; a pole that may lie in x gives everything.
  const Interval pi = Interval::pi();
  const Interval half_pi = pi / Interval(2.0);
  const double k0 = std::floor(x.lo() / 3.141592653589793) - 2.0;
  for (int j = 0; j < 6; ++j) {
    const Interval pole = half_pi + Interval(k0 + j) * pi;
    if (!(pole.hi() < x.lo() || pole.lo() > x.hi())) return Interval::entire();
  }
  return Interval(down_n(std::tan(x.lo()), kLibmUlps), up_n(std::tan(x.hi()), kLibmUlps));
}

Interval atan(const Interval& x) {
  const double bound = up(1.5707963267948966);
  return Interval(std::max(-bound, down_n(std::atan(x.lo()), kLibmUlps)),
                  std::min(bound, up_n(std::atan(x.hi()), kLibmUlps)));
}

Interval abs(const Interval& x) {
  if (x.lo() >= 0.0) return x;
  if (x.hi() <= 0.0) return -x;
  return Interval(0.0, std::max(-x.lo(), x.hi()));
}

Interval square(const Interval& x) {
  const Interval a = abs(x);
  const double lo = a.lo() == 0.0 ? 0.0 : std::max(0.0, down(a.lo() * a.lo()));
  return Interval(lo, up(a.hi() * a.hi()));
}

std::ostream& operator<<(std::ostream& os, const Interval& x) {
  return os << '[' << x.lo() << ", " << x.hi() << ']';
}

}  // namespace trailercert
