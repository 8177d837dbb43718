#include "trailercert/models/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace trailercert {

std::string IntegrationSettings::IsValid() const {
  if (!(step > 0.0) || !std::isfinite(step)) return "step must be a positive finite number";
  if (!(relative_tolerance > 0.0)) return "relative_tolerance must be > 0";
  if (!(absolute_tolerance >= 0.0)) return "absolute_tolerance must be >= 0";
  if (!(min_step > 0.0) || !(max_step >= min_step)) return "need 0 < min_step <= max_step";
  if (max_steps <= 0) return "max_steps must be > 0";
  if (!(event_tolerance > 0.0)) return "event_tolerance must be > 0";
  return {};
}

const char* to_string(IntegrationStatus status) {
  switch (status) {
    case IntegrationStatus::kCompleted: return "completed";
    case IntegrationStatus::kEvent: return "event";
    case IntegrationStatus::kStepTooSmall: return "step-too-small";
    case IntegrationStatus::kMaxSteps: return "max-steps";
    case IntegrationStatus::kNonFinite: return "non-finite";
  }
  return "unknown";
}

namespace {

using Eigen::VectorXd;

// One classical Runge-Kutta 4 step.
VectorXd rk4_step(const OdeRhs& f, double s, const VectorXd& x, double h, long& evals) {
  const VectorXd k1 = f(s, x);
  const VectorXd k2 = f(s + 0.5 * h, x + 0.5 * h * k1);
  const VectorXd k3 = f(s + 0.5 * h, x + 0.5 * h * k2);
  const VectorXd k4 = f(s + h, x + h * k3);
  evals += 4;
  return x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// Dormand-Prince 5(4): the fifth-order solution and the embedded error estimate.
struct DopriResult {
  VectorXd x;
  VectorXd error;
  VectorXd k7;  // f at the new point (first-same-as-last)
};

DopriResult dopri_step(const OdeRhs& f, double s, const VectorXd& x, const VectorXd& k1, double h,
                       long& evals) {
  const VectorXd k2 = f(s + h / 5.0, x + h * (k1 / 5.0));
  const VectorXd k3 = f(s + 3.0 * h / 10.0, x + h * (3.0 / 40.0 * k1 + 9.0 / 40.0 * k2));
  const VectorXd k4 = f(s + 4.0 * h / 5.0, x + h * (44.0 / 45.0 * k1 - 56.0 / 15.0 * k2 + 32.0 / 9.0 * k3));
  const VectorXd k5 = f(s + 8.0 * h / 9.0,
                        x + h * (19372.0 / 6561.0 * k1 - 25360.0 / 2187.0 * k2 +
                                 64448.0 / 6561.0 * k3 - 212.0 / 729.0 * k4));
  const VectorXd k6 = f(s + h, x + h * (9017.0 / 3168.0 * k1 - 355.0 / 33.0 * k2 +
                                        46732.0 / 5247.0 * k3 + 49.0 / 176.0 * k4 -
                                        5103.0 / 18656.0 * k5));
  DopriResult r;
  r.x = x + h * (35.0 / 384.0 * k1 + 500.0 / 1113.0 * k3 + 125.0 / 192.0 * k4 -
                 2187.0 / 6784.0 * k5 + 11.0 / 84.0 * k6);
  r.k7 = f(s + h, r.x);
  r.error = h * (71.0 / 57600.0 * k1 - 71.0 / 16695.0 * k3 + 71.0 / 1920.0 * k4 -
                 17253.0 / 339200.0 * k5 + 22.0 / 525.0 * k6 - 1.0 / 40.0 * r.k7);
  evals += 6;
  return r;
}

double error_norm(const VectorXd& err, const VectorXd& x0, const VectorXd& x1,
                  const IntegrationSettings& st) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < err.size(); ++i) {
    const double scale = st.absolute_tolerance +
                         st.relative_tolerance * std::max(std::abs(x0(i)), std::abs(x1(i)));
    const double e = err(i) / scale;
    sum += e * e;
  }
  return err.size() == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(err.size()));
}

}  // namespace

Trajectory integrate(const OdeRhs& rhs, double s0, double s1, const VectorXd& x0,
                     const IntegrationSettings& st, const EventMargin& margin) {
  if (const std::string why = st.IsValid(); !why.empty()) {
    throw std::invalid_argument("IntegrationSettings: " + why);
  }
  Trajectory traj;
  traj.s.push_back(s0);
  traj.x.push_back(x0);
  if (margin && !(margin(s0, x0) > 0.0)) {
    traj.status = IntegrationStatus::kEvent;
    return traj;
  }
  const double dir = s1 >= s0 ? 1.0 : -1.0;
  double s = s0;
  VectorXd x = x0;
  double h = std::min(st.step, st.max_step);
  VectorXd k1;
  if (st.method == IntegrationMethod::kDormandPrince54) {
    k1 = rhs(s, x);
    ++traj.rhs_evaluations;
  }
  // One step of size hh from (s, x) without error control, for locating events.
  auto plain_step = [&](double hh) {
    if (st.method == IntegrationMethod::kRk4) return rk4_step(rhs, s, x, hh, traj.rhs_evaluations);
    return dopri_step(rhs, s, x, k1, hh, traj.rhs_evaluations).x;
  };
  auto record = [&](double ss, const VectorXd& xx, bool force) {
    if (st.record_every_step || force) {
      traj.s.push_back(ss);
      traj.x.push_back(xx);
    }
  };

  while (dir * (s1 - s) > 0.0) {
    if (traj.accepted_steps + traj.rejected_steps >= st.max_steps) {
      traj.status = IntegrationStatus::kMaxSteps;
      record(s, x, !st.record_every_step);
      return traj;
    }
    const double remaining = std::abs(s1 - s);
    const double hh = dir * std::min(h, remaining);
    VectorXd next;
    VectorXd next_k;
    if (st.method == IntegrationMethod::kRk4) {
      next = rk4_step(rhs, s, x, hh, traj.rhs_evaluations);
    } else {
      const DopriResult r = dopri_step(rhs, s, x, k1, hh, traj.rhs_evaluations);
      const double err = error_norm(r.error, x, r.x, st);
      if (!std::isfinite(err) || err > 1.0) {
        ++traj.rejected_steps;
        const double factor = std::isfinite(err) ? std::max(0.2, 0.9 * std::pow(err, -0.2)) : 0.2;
        h = std::abs(hh) * factor;
        if (h < st.min_step) {
          traj.status = IntegrationStatus::kStepTooSmall;
          record(s, x, !st.record_every_step);
          return traj;
        }
        continue;
      }
      next = r.x;
      next_k = r.k7;
      const double factor = err == 0.0 ? 5.0 : std::min(5.0, std::max(0.2, 0.9 * std::pow(err, -0.2)));
      h = std::min(st.max_step, std::abs(hh) * factor);
    }
    if (!next.allFinite()) {
      traj.status = IntegrationStatus::kNonFinite;
      record(s, x, !st.record_every_step);
      return traj;
    }
    const double s_next = (std::abs(s1 - (s + hh)) <= 1e-14 * std::max(1.0, std::abs(s1))) ? s1 : s + hh;
    if (margin && !(margin(s_next, next) > 0.0)) {
      // Bisect the step length for the first point where the margin reaches zero.
      double lo = 0.0, hi = std::abs(hh);
      VectorXd x_lo = x;
      while (hi - lo > st.event_tolerance) {
        const double mid = 0.5 * (lo + hi);
        const VectorXd x_mid = plain_step(dir * mid);
        if (x_mid.allFinite() && margin(s + dir * mid, x_mid) > 0.0) {
          lo = mid;
          x_lo = x_mid;
        } else {
          hi = mid;
        }
      }
      ++traj.accepted_steps;
      record(s + dir * lo, x_lo, true);
      traj.status = IntegrationStatus::kEvent;
      return traj;
    }
    s = s_next;
    x = next;
    if (st.method == IntegrationMethod::kDormandPrince54) k1 = next_k;
    ++traj.accepted_steps;
    record(s, x, dir * (s1 - s) <= 0.0 && !st.record_every_step);
  }
  traj.status = IntegrationStatus::kCompleted;
  return traj;
}

}  // namespace trailercert
