#include "trailercert/models/kinematics.hpp"

#include <limits>

namespace trailercert {

DomainCheck check_domain(const VehicleGeometry& vehicle, const std::vector<double>& joints,
                         double kappa) {
  const std::size_t n = vehicle.num_trailers();
  if (joints.size() != n) throw std::invalid_argument("check_domain: need one joint angle per trailer");
  DomainCheck check;
  check.margin = std::numeric_limits<double>::infinity();
  auto consider = [&](double value, std::string what) {
    if (value < check.margin) {
      check.margin = value;
      check.violated = std::move(what);
    }
  };
  for (std::size_t i = 2; i <= n + 1; ++i) {
    consider(std::cos(joints[joint_slot(n, i)]), "|beta" + std::to_string(i) + "| < pi/2");
  }
  // Curvature of each axle's path at unit truck speed, from the same recursion as the model.
  const AxleMotion<double> m = propagate_axles(vehicle, joints, 1.0, kappa);
  for (std::size_t i = 1; i <= n; ++i) {
    const double offset = vehicle.hitch_offset(i);
    if (offset == 0.0) continue;
    const double axle_curvature = m.yaw_rate[i - 1] / m.speed[i - 1];
    const double beta = joints[joint_slot(n, i + 1)];
    const std::string idx = std::to_string(i);
    consider(1.0 + offset * std::tan(beta) * axle_curvature,  // (2.21)
             "C" + idx + " = 1 + M" + idx + " tan(beta" + std::to_string(i + 1) + ") kappa" + idx + " > 0");
  }
  if (n == 0) check.margin = 1.0;
  check.inside = check.margin > 0.0;
  if (check.inside) check.violated.clear();
  return check;
}

}  // namespace trailercert
