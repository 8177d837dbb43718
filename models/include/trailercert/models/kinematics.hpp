// Kinematic vehicle models, written once and templated on the scalar T, so that the same code
// gives values (double), exact derivatives (Eigen::AutoDiffScalar) and enclosures (Interval).
//
// State of the general n-trailer, last trailer first (the order of (2.20) for n = 2):
//   x = (x_{n+1}, y_{n+1}, theta_{n+1}, beta_{n+1}, ..., beta_2)        dimension n + 3
// where (x_{n+1}, y_{n+1}) is the last axle's position [m], theta_{n+1} its heading [rad] and
// beta_{i+1} = theta_i - theta_{i+1} the joint angle between body i and body i+1 [rad] (body 1 is
// the truck).  For n = 0 this is the bicycle state (x1, y1, theta1).  Inputs: the speed v1 of the
// truck's rear axle [m/s] and its curvature kappa = tan(alpha) / L1 [1/m], (2.12).
//
// Time form: derivatives per second at speed v1.  Spatial form (time-scaling, (2.13)):
// derivatives per metre driven by the truck's rear axle, i.e. the time form at v1 = d = +-1.
#pragma once

#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trailercert/models/vehicle.hpp"

namespace trailercert {

template <class T>
using VectorX = Eigen::Matrix<T, Eigen::Dynamic, 1>;

// Joint angles are stored in state order: joints[k] = beta_{n+1-k}, k = 0 .. n-1.
inline std::size_t joint_slot(std::size_t num_trailers, std::size_t i) { return num_trailers + 1 - i; }

// Speeds v_i and yaw rates theta_i' of every axle i = 1 .. n+1 (index i-1).
template <class T>
struct AxleMotion {
  std::vector<T> speed;
  std::vector<T> yaw_rate;
};

// The recursion (2.14) from the truck (theta_1' = v1 kappa, (2.11)) backwards.
template <class T>
AxleMotion<T> propagate_axles(const VehicleGeometry& vehicle, const std::vector<T>& joints,
                              const T& v1, const T& kappa) {
  using std::cos;
  using std::sin;
  const std::size_t n = vehicle.num_trailers();
  if (joints.size() != n) throw std::invalid_argument("propagate_axles: need one joint angle per trailer");
  AxleMotion<T> m;
  m.speed.reserve(n + 1);
  m.yaw_rate.reserve(n + 1);
  m.speed.push_back(v1);
  m.yaw_rate.push_back(v1 * kappa);
  for (std::size_t i = 1; i <= n; ++i) {  // hitch i joins body i to body i+1
    const T& beta = joints[joint_slot(n, i + 1)];
    const double length = vehicle.length(i + 1);  // L_{i+1}
    const double offset = vehicle.hitch_offset(i);  // M_i
    const T s = sin(beta);
    const T c = cos(beta);
    const T& v = m.speed[i - 1];
    const T& w = m.yaw_rate[i - 1];
    m.yaw_rate.push_back((v * s - offset * c * w) / length);  // (2.14a)
    m.speed.push_back(v * c + offset * s * w);                 // (2.14b)
  }
  return m;
}

// General n-trailer, time form: x' = v1 f(x, kappa), (2.14)-(2.17).
template <class T>
VectorX<T> n_trailer_rates(const VehicleGeometry& vehicle, const VectorX<T>& x, const T& v1,
                           const T& kappa) {
  using std::cos;
  using std::sin;
  const std::size_t n = vehicle.num_trailers();
  if (static_cast<std::size_t>(x.size()) != n + 3) throw std::invalid_argument("n_trailer_rates: state size must be n + 3");
  std::vector<T> joints(x.data() + 3, x.data() + 3 + n);
  const AxleMotion<T> m = propagate_axles(vehicle, joints, v1, kappa);
  VectorX<T> dx(x.size());
  dx(0) = m.speed[n] * cos(x(2));  // (2.16a)
  dx(1) = m.speed[n] * sin(x(2));  // (2.16b)
  dx(2) = m.yaw_rate[n];
  for (std::size_t i = 2; i <= n + 1; ++i) {  // (2.15): beta_i' = theta_{i-1}' - theta_i'
    dx(3 + joint_slot(n, i)) = m.yaw_rate[i - 2] - m.yaw_rate[i - 1];
  }
  return dx;
}

// Spatial form: derivative per metre driven by the truck's rear axle, direction d = +1 or -1.
template <class T>
VectorX<T> n_trailer_spatial(const VehicleGeometry& vehicle, const VectorX<T>& x, int direction,
                             const T& kappa) {
  return n_trailer_rates(vehicle, x, T(static_cast<double>(direction)), kappa);
}

// Kinematic bicycle, (2.11), with the steering angle alpha as input: x = (x1, y1, theta1).
template <class T>
VectorX<T> bicycle_rates(double wheelbase, const VectorX<T>& x, const T& v1, const T& alpha) {
  using std::cos;
  using std::sin;
  using std::tan;
  VectorX<T> dx(3);
  dx(0) = v1 * cos(x(2));
  dx(1) = v1 * sin(x(2));
  dx(2) = v1 * tan(alpha) / wheelbase;
  return dx;
}

// Truck with a dolly-steered trailer written out as in (2.20): x = (x3, y3, theta3, beta3,
// beta2).  Needs exactly two trailers and M2 = 0; the general recursion must agree with it.
template <class T>
VectorX<T> truck_dolly_trailer_rates(const VehicleGeometry& vehicle, const VectorX<T>& x,
                                     const T& v1, const T& kappa) {
  using std::cos;
  using std::sin;
  using std::tan;
  if (vehicle.num_trailers() != 2 || vehicle.hitch_offset(2) != 0.0 || x.size() != 5) {
    throw std::invalid_argument("truck_dolly_trailer_rates: needs two trailers, M2 = 0, 5 states");
  }
  const double m1 = vehicle.hitch_offset(1), l2 = vehicle.length(2), l3 = vehicle.length(3);
  const T& theta3 = x(2);
  const T& beta3 = x(3);
  const T& beta2 = x(4);
  const T c1 = T(1.0) + m1 * tan(beta2) * kappa;  // (2.21) requires c1 > 0
  const T v3 = v1 * cos(beta3) * cos(beta2) * c1;
  VectorX<T> dx(5);
  dx(0) = v3 * cos(theta3);                                                            // (2.20a)
  dx(1) = v3 * sin(theta3);                                                            // (2.20b)
  dx(2) = v1 * sin(beta3) * cos(beta2) / l3 * c1;                                      // (2.20c)
  dx(3) = v1 * cos(beta2) * ((tan(beta2) - m1 * kappa) / l2 - sin(beta3) / l3 * c1);  // (2.20d)
  dx(4) = v1 * (kappa - sin(beta2) / l2 + m1 / l2 * cos(beta2) * kappa);              // (2.20e)
  return dx;
}

// The domain of definition, (2.21) generalised to n trailers: |beta_i| < pi/2 for every joint
// and C_i = 1 + M_i tan(beta_{i+1}) kappa_i > 0 for every off-axle hitch, where kappa_i is the
// curvature of axle i's path (kappa_1 = kappa).  C_i > 0 keeps every axle moving in the truck's
// direction (v_{i+1} = v_i cos(beta_{i+1}) C_i).
struct DomainCheck {
  bool inside = true;
  double margin = 1.0;   // min over cos(beta_i) and C_i; > 0 exactly when inside
  std::string violated;  // which condition has the smallest margin, e.g. "C1 = 1 + M1 tan(beta2) kappa"
};
DomainCheck check_domain(const VehicleGeometry& vehicle, const std::vector<double>& joints,
                         double kappa);

}  // namespace trailercert
