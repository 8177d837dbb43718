// Numerical integration of x' = f(s, x) over distance or time: fixed-step classical RK4 and the
// adaptive Dormand-Prince 5(4) pair, with an event that stops the run where a margin function
// (e.g. the domain of definition, check_domain) crosses zero.  Used for falsification only:
// simulation never proves anything in trailercert.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace trailercert {

using OdeRhs = std::function<Eigen::VectorXd(double s, const Eigen::VectorXd& x)>;
// Positive while the state is admissible; the run stops where it reaches zero.
using EventMargin = std::function<double(double s, const Eigen::VectorXd& x)>;

enum class IntegrationMethod { kRk4, kDormandPrince54 };

struct IntegrationSettings {
  IntegrationMethod method = IntegrationMethod::kDormandPrince54;
  double step = 0.01;          // RK4 step; initial step of Dormand-Prince
  double relative_tolerance = 1e-9;
  double absolute_tolerance = 1e-12;
  double min_step = 1e-12;
  double max_step = 1.0;
  long max_steps = 10'000'000;
  double event_tolerance = 1e-10;  // width of the bracket that locates an event
  bool record_every_step = true;   // else only the end point (and the start) are kept

  // Empty when valid, else the reason.
  std::string IsValid() const;
};

enum class IntegrationStatus { kCompleted, kEvent, kStepTooSmall, kMaxSteps, kNonFinite };
const char* to_string(IntegrationStatus status);

struct Trajectory {
  std::vector<double> s;
  std::vector<Eigen::VectorXd> x;
  IntegrationStatus status = IntegrationStatus::kCompleted;
  long accepted_steps = 0;
  long rejected_steps = 0;
  long rhs_evaluations = 0;
};

// Integrates from (s0, x0) to s1 (s1 may be below s0).  With an event, the run ends at the first
// point where margin <= 0, located to event_tolerance; its last state is the last admissible one.
// Throws std::invalid_argument for settings that are not valid.
Trajectory integrate(const OdeRhs& rhs, double s0, double s1, const Eigen::VectorXd& x0,
                     const IntegrationSettings& settings = {}, const EventMargin& margin = {});

}  // namespace trailercert
