// Path-following error models in the Frenet frame of a nominal path, (4.33)-(4.36), and the
// trajectory-tracking error model of the bicycle, (4.25).  Templated on the scalar like the
// vehicle models they are built from.
//
// The nominal path is the path of the last axle (the trailer axle; the rear axle for the bicycle),
// given pointwise by the truck's nominal curvature kappa_r, the nominal joint angles beta_r and
// their derivatives d beta_r / ds along that path.  Error state and input:
//   x~ = (z~, theta~_{n+1}, beta~_{n+1}, ..., beta~_2)    (z~3, theta~3, beta~3, beta~2 for n = 2)
//   kappa~ = kappa - kappa_r
// Derivatives are per metre driven by the truck's rear axle, direction d = +-1 (spatial form).
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "trailercert/models/kinematics.hpp"

namespace trailercert {

// Names in state order: joint_names = ("beta3", "beta2") and error_state_names =
// ("z3", "theta3", "beta3", "beta2") for the truck-dolly-trailer.
std::vector<std::string> joint_names(std::size_t num_trailers);
std::vector<std::string> joint_names(const VehicleGeometry& vehicle);
std::vector<std::string> error_state_names(const VehicleGeometry& vehicle);

template <class T>
struct NominalPathPoint {
  T kappa{};                      // kappa_r [1/m], the truck's nominal curvature
  std::vector<T> joints;          // beta_r in state order (beta_{n+1,r}, ..., beta_{2,r}) [rad]
  std::vector<T> joint_slopes;    // d beta_r / ds along the nominal last-axle path [rad/m]
};

// Curvature of the nominal last-axle path, kappa_{n+1,r} = theta_{n+1}' / v_{n+1}
// (tan(beta3_r) / L3 for the truck-dolly-trailer).
template <class T>
T nominal_path_curvature(const VehicleGeometry& vehicle, const NominalPathPoint<T>& nominal) {
  const AxleMotion<T> m = propagate_axles(vehicle, nominal.joints, T(1.0), nominal.kappa);
  return m.yaw_rate.back() / m.speed.back();
}

// The error dynamics (4.33)-(4.35).  `progress_rate`, when given, receives s' (4.33a): the rate
// at which the nominal path is covered, per metre driven by the truck.
template <class T>
VectorX<T> path_error_rates(const VehicleGeometry& vehicle, int direction,
                            const NominalPathPoint<T>& nominal, const VectorX<T>& error,
                            const T& kappa_error, T* progress_rate = nullptr) {
  using std::cos;
  using std::sin;
  const std::size_t n = vehicle.num_trailers();
  if (static_cast<std::size_t>(error.size()) != n + 2 || nominal.joints.size() != n ||
      nominal.joint_slopes.size() != n) {
    throw std::invalid_argument("path_error_rates: error state must have n + 2 entries and the nominal n joints");
  }
  std::vector<T> joints(n);
  for (std::size_t k = 0; k < n; ++k) joints[k] = nominal.joints[k] + error(2 + k);
  const T d(static_cast<double>(direction));
  const AxleMotion<T> m = propagate_axles(vehicle, joints, d, T(nominal.kappa + kappa_error));
  const T path_curvature = nominal_path_curvature(vehicle, nominal);

  const T& z = error(0);
  const T& heading_error = error(1);
  const T s_rate = m.speed[n] * cos(heading_error) / (T(1.0) - path_curvature * z);  // (4.33a)
  VectorX<T> de(error.size());
  de(0) = m.speed[n] * sin(heading_error);           // (4.33b)
  de(1) = m.yaw_rate[n] - path_curvature * s_rate;   // (4.34)
  for (std::size_t i = 2; i <= n + 1; ++i) {         // the eta~ states of (4.35)
    const std::size_t k = joint_slot(n, i);
    de(2 + k) = (m.yaw_rate[i - 2] - m.yaw_rate[i - 1]) - nominal.joint_slopes[k] * s_rate;
  }
  if (progress_rate != nullptr) *progress_rate = s_rate;
  return de;
}

// The bicycle's path-following error model written out as (4.41b)-(4.41c), time form:
// error = (z~, theta~1), input the curvature kappa, nominal path curvature kappa0.
template <class T>
VectorX<T> bicycle_path_error_rates(const VectorX<T>& error, const T& v1, const T& kappa,
                                    const T& kappa0) {
  using std::cos;
  using std::sin;
  VectorX<T> de(2);
  de(0) = v1 * sin(error(1));                                                 // (4.41b)
  de(1) = v1 * (kappa - kappa0 * cos(error(1)) / (T(1.0) - kappa0 * error(0)));  // (4.41c)
  return de;
}

// Trajectory-tracking error of the bicycle in the vehicle frame, (4.24)-(4.25):
// error = (x1e, y1e, theta1e), input = (v1, kappa1), nominal = (v10, kappa10).
template <class T>
VectorX<T> tracking_error_rates(const VectorX<T>& error, const VectorX<T>& input,
                                const VectorX<T>& nominal) {
  using std::cos;
  using std::sin;
  const T& v1 = input(0);
  const T& kappa1 = input(1);
  const T& v10 = nominal(0);
  const T& kappa10 = nominal(1);
  VectorX<T> de(3);
  de(0) = error(1) * v1 * kappa1 + v1 - v10 * cos(error(2));  // (4.25a)
  de(1) = -error(0) * v1 * kappa1 + v10 * sin(error(2));      // (4.25b)
  de(2) = v1 * kappa1 - v10 * kappa10;                          // (4.25c)
  return de;
}

}  // namespace trailercert
