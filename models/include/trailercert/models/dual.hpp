// Forward-mode dual numbers over any scalar T: value + gradient, both of type T.  With
// T = Interval the result encloses the exact derivative over a whole box of inputs, which is
// how the LDI bounds are proved (verify/ldi) and re-checked (certificates/check); with
// T = double it is an exact derivative like Eigen's AutoDiffScalar.  Only the operations the
// templated models use are defined: + - * / with T and double, sin, cos, tan, atan, sqrt.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace trailercert {

template <class T>
class Dual {
 public:
  Dual() = default;
  Dual(double constant) : value_(constant) {}  // NOLINT(google-explicit-constructor): models write T(1.0)
  Dual(T value, std::vector<T> gradient) : value_(std::move(value)), gradient_(std::move(gradient)) {}
  // The variable number `index` of `count`, at `value`.
  static Dual variable(T value, std::size_t index, std::size_t count) {
    std::vector<T> g(count, T(0.0));
    g[index] = T(1.0);
    return Dual(std::move(value), std::move(g));
  }

  const T& value() const { return value_; }
  // Empty for a constant; otherwise one entry per variable.
  const std::vector<T>& gradient() const { return gradient_; }
  T derivative(std::size_t index) const { return index < gradient_.size() ? gradient_[index] : T(0.0); }

  // value' = a v + ...: the chain rule with outer derivative `outer` (T).
  Dual chain(T new_value, const T& outer) const {
    std::vector<T> g(gradient_.size());
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = outer * gradient_[i];
    return Dual(std::move(new_value), std::move(g));
  }

  friend Dual operator+(const Dual& a, const Dual& b) { return add(a, b, a.value_ + b.value_, false); }
  friend Dual operator-(const Dual& a, const Dual& b) { return add(a, b, a.value_ - b.value_, true); }
  friend Dual operator*(const Dual& a, const Dual& b) { return combine(a, b, a.value_ * b.value_, b.value_, a.value_); }
  friend Dual operator/(const Dual& a, const Dual& b) {
    const T q = a.value_ / b.value_;
    // (a/b)' = a'/b - (a/b) b'/b
    return combine(a, b, q, T(1.0) / b.value_, -q / b.value_);
  }
  friend Dual operator-(const Dual& a) {
    std::vector<T> g(a.gradient_.size());
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = -a.gradient_[i];
    return Dual(-a.value_, std::move(g));
  }
  Dual& operator+=(const Dual& b) { return *this = *this + b; }
  Dual& operator-=(const Dual& b) { return *this = *this - b; }
  Dual& operator*=(const Dual& b) { return *this = *this * b; }
  Dual& operator/=(const Dual& b) { return *this = *this / b; }

  friend Dual sin(const Dual& a) {
    using std::cos;
    using std::sin;
    return a.chain(sin(a.value_), cos(a.value_));
  }
  friend Dual cos(const Dual& a) {
    using std::cos;
    using std::sin;
    return a.chain(cos(a.value_), -sin(a.value_));
  }
  friend Dual tan(const Dual& a) {
    using std::tan;
    const T t = tan(a.value_);
    return a.chain(t, T(1.0) + t * t);
  }
  friend Dual atan(const Dual& a) {
    using std::atan;
    return a.chain(atan(a.value_), T(1.0) / (T(1.0) + a.value_ * a.value_));
  }
  friend Dual sqrt(const Dual& a) {
    using std::sqrt;
    const T r = sqrt(a.value_);
    return a.chain(r, T(0.5) / r);
  }

 private:
  // value with gradient a' + b' or a' - b' (no products: exact in any T that negates exactly).
  static Dual add(const Dual& a, const Dual& b, T value, bool subtract) {
    const Dual& longer = a.gradient_.size() >= b.gradient_.size() ? a : b;
    std::vector<T> g(longer.gradient_.size());
    for (std::size_t i = 0; i < g.size(); ++i) {
      const bool in_a = i < a.gradient_.size(), in_b = i < b.gradient_.size();
      if (in_a && in_b) {
        g[i] = subtract ? a.gradient_[i] - b.gradient_[i] : a.gradient_[i] + b.gradient_[i];
      } else if (in_a) {
        g[i] = a.gradient_[i];
      } else {
        g[i] = subtract ? -b.gradient_[i] : b.gradient_[i];
      }
    }
    return Dual(std::move(value), std::move(g));
  }

  // value with gradient da * a' + db * b'; a constant operand contributes nothing.
  static Dual combine(const Dual& a, const Dual& b, T value, const T& da, const T& db) {
    const std::size_t n = a.gradient_.size() > b.gradient_.size() ? a.gradient_.size() : b.gradient_.size();
    std::vector<T> g(n, T(0.0));
    for (std::size_t i = 0; i < a.gradient_.size(); ++i) g[i] = da * a.gradient_[i];
    for (std::size_t i = 0; i < b.gradient_.size(); ++i) g[i] = g[i] + db * b.gradient_[i];
    return Dual(std::move(value), std::move(g));
  }

  T value_{0.0};
  std::vector<T> gradient_;
};

}  // namespace trailercert
