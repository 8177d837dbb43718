// The set of nominal paths a certificate covers, and the model expressions that map it to the
// linearized error model — shared by the LDI prover (verify/ldi) and the independent checker
// (certificates/check), so both evaluate exactly the same templated code.
//
// A nominal path point is described by the parameter vector (state order for the joints)
//   p = (kappa_r, delta_{n+1}, ..., delta_2, sigma_{n+1}, ..., sigma_2)      dimension 1 + 2n
// with truck curvature kappa_r, joint angles beta_r = beta_e(kappa_r) + delta (a band around the
// circular-equilibrium curve beta_e) and path derivatives d beta_r / ds = sigma.  The parameter
// set is the box |kappa_r| <= max_curvature, |delta_j| <= joint_band[j], |sigma_j| <= slope_bound[j].
// Treating the slopes as free parameters encloses every model-consistent path in the band.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "trailercert/models/dual.hpp"
#include "trailercert/models/interval.hpp"
#include "trailercert/models/path_error.hpp"

namespace trailercert {

struct ParameterSet {
  int direction = -1;                // +1 forward, -1 backward (d of the spatial form)
  double max_curvature = 0.0;        // kappa-bar [1/m]
  std::vector<double> joint_band;    // [rad], state order (beta_{n+1} .. beta_2)
  std::vector<double> slope_bound;   // [rad/m], state order

  std::size_t dimension() const { return 1 + joint_band.size() + slope_bound.size(); }
  std::vector<double> lower() const;  // the parameter box
  std::vector<double> upper() const;
  // Names of the parameters: "kappa_r", "delta_beta3", ..., "sigma_beta2".
  std::vector<std::string> names() const;
};

// Throws InputError (source, field, value, rule) unless the set fits the vehicle: direction
// +-1, 0 <= max_curvature < the equilibrium curvature limit, one band and slope bound per joint,
// each finite and >= 0, bands below pi/2.
void validate_parameter_set(const VehicleGeometry& vehicle, const ParameterSet& set,
                            const std::string& source);

// The circular-equilibrium joint angles beta_e(kappa) in state order, written without the
// turning radii so that it is smooth through kappa = 0 and usable with intervals:
//   kappa_1 = kappa,  kappa_{i+1} = kappa_i / sqrt(1 + (M_i^2 - L_{i+1}^2) kappa_i^2),
//   beta_{i+1} = atan(M_i kappa_i) + atan(L_{i+1} kappa_{i+1})
// (the same as circular_equilibrium's sign(kappa) (atan(M_i/R_i) + atan(L_{i+1}/R_{i+1}))).
template <class T>
std::vector<T> equilibrium_joints(const VehicleGeometry& vehicle, const T& kappa) {
  using std::atan;
  using std::sqrt;
  const std::size_t n = vehicle.num_trailers();
  std::vector<T> joints(n, T(0.0));
  T k = kappa;
  for (std::size_t i = 1; i <= n; ++i) {
    const double l = vehicle.length(i + 1), m = vehicle.hitch_offset(i);
    const T next = k / sqrt(T(1.0) + (T(m) * T(m) - T(l) * T(l)) * (k * k));  // no rounded constant
    joints[joint_slot(n, i + 1)] = atan(m * k) + atan(l * next);
    k = next;
  }
  return joints;
}

// The nominal path point of parameter vector p (see the top of this file).
template <class T>
NominalPathPoint<T> nominal_at(const VehicleGeometry& vehicle, const std::vector<T>& p) {
  const std::size_t n = vehicle.num_trailers();
  if (p.size() != 1 + 2 * n) throw std::invalid_argument("nominal_at: parameter vector must have 1 + 2n entries");
  NominalPathPoint<T> nominal;
  nominal.kappa = p[0];
  nominal.joints = equilibrium_joints(vehicle, p[0]);
  for (std::size_t k = 0; k < n; ++k) nominal.joints[k] = nominal.joints[k] + p[1 + k];
  nominal.joint_slopes.assign(p.begin() + static_cast<std::ptrdiff_t>(1 + n), p.end());
  return nominal;
}

// The Jacobian linearization (A, B) of path_error_rates about x~ = 0, kappa~ = 0, as a flat
// list of entries: A row-major ((n+2)^2 entries), then B ((n+2) entries).  T = double gives
// values, T = Interval an enclosure over a box of nominal points.
template <class T>
std::vector<T> error_jacobian_entries(const VehicleGeometry& vehicle, int direction,
                                      const NominalPathPoint<T>& nominal) {
  using D = Dual<T>;
  const std::size_t nx = vehicle.num_trailers() + 2, nv = nx + 1;
  NominalPathPoint<D> nd;
  nd.kappa = D(nominal.kappa, {});
  for (const T& b : nominal.joints) nd.joints.push_back(D(b, {}));
  for (const T& b : nominal.joint_slopes) nd.joint_slopes.push_back(D(b, {}));
  VectorX<D> error(static_cast<Eigen::Index>(nx));
  for (std::size_t i = 0; i < nx; ++i) error(static_cast<Eigen::Index>(i)) = D::variable(T(0.0), i, nv);
  const D kappa_error = D::variable(T(0.0), nx, nv);
  const VectorX<D> rates = path_error_rates(vehicle, direction, nd, error, kappa_error);
  std::vector<T> entries;
  entries.reserve(nx * nv);
  for (std::size_t r = 0; r < nx; ++r) {
    for (std::size_t c = 0; c < nx; ++c) entries.push_back(rates(static_cast<Eigen::Index>(r)).derivative(c));
  }
  for (std::size_t r = 0; r < nx; ++r) entries.push_back(rates(static_cast<Eigen::Index>(r)).derivative(nx));
  return entries;
}

// Enclosures of every entry of error_jacobian_entries over the parameter box [lo, hi], the one
// evaluation rule that the LDI prover and the certificate checker share:
//   natural:     the interval extension of error_jacobian_entries<Interval> on the box;
//   mean-value:  J(c) + sum_i dJ/dp_i(X) (X_i - c_i) with c_i = lo_i + 0.5 (hi_i - lo_i) in
//                double, J(c) enclosed in intervals, X_i - c_i rounded outwards;
//   result:      natural intersected with mean-value (both contain the range, so they meet;
//                disjoint enclosures would be an unsound operation and throw std::logic_error).
// `gradients` (when given) receives the enclosures of dJ/dp over the box.
std::vector<Interval> natural_jacobian_enclosure(const VehicleGeometry& vehicle, int direction,
                                                 const std::vector<double>& lo, const std::vector<double>& hi);
std::vector<Interval> jacobian_enclosure(const VehicleGeometry& vehicle, int direction, const std::vector<double>& lo,
                                         const std::vector<double>& hi,
                                         std::vector<Dual<Interval>>* gradients = nullptr);
// The second step alone: intersects `natural` (the natural enclosure on [lo, hi], computed by
// the caller) with the mean-value form, in place.
void refine_by_mean_value(const VehicleGeometry& vehicle, int direction, const std::vector<double>& lo,
                          const std::vector<double>& hi, std::vector<Interval>& natural,
                          std::vector<Dual<Interval>>* gradients = nullptr);

// "A[i][j]" or "B[i][0]" for entry index e of error_jacobian_entries (0-based indices).
std::string jacobian_entry_name(std::size_t num_states, std::size_t e);

}  // namespace trailercert
