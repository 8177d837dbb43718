// Circular equilibrium configurations: the joint angles at which a vehicle driving with constant
// truck curvature kappa keeps its shape (all beta_i' = 0).  Closed form from the turning radii of
// the axles about the common centre (../shared/reference/models.md section 2, generalised to n
// trailers and off-axle hitches at every joint):
//   R_1 = 1/|kappa|,   R_{i+1}^2 = R_i^2 + M_i^2 - L_{i+1}^2,
//   beta_{i+1} = sign(kappa) (atan(M_i / R_i) + atan(L_{i+1} / R_{i+1})).
#pragma once

#include <optional>
#include <vector>

#include "trailercert/models/path_error.hpp"

namespace trailercert {

struct CircularEquilibrium {
  double kappa = 0.0;           // truck curvature [1/m]
  std::vector<double> joints;   // beta in state order (beta_{n+1}, ..., beta_2) [rad]
  std::vector<double> radii;    // R_1 .. R_{n+1} [m]; +inf for kappa = 0
  double last_axle_curvature = 0.0;  // signed curvature of the last axle's circle [1/m]
};

// sup |kappa| for which every R_i above is real: 1 / sqrt(max_k sum_{i<=k} (L_{i+1}^2 - M_i^2));
// +inf when no trailer limits it (e.g. the bicycle).
double equilibrium_existence_limit(const VehicleGeometry& vehicle);

// The equilibrium for kappa, or nullopt when |kappa| is at or beyond the existence limit.
std::optional<CircularEquilibrium> circular_equilibrium(const VehicleGeometry& vehicle,
                                                        double kappa);

// sup c such that for every |kappa| < c the equilibrium exists and lies inside the domain of
// definition (check_domain).  At most the existence limit; +inf when nothing limits it.
double equilibrium_curvature_limit(const VehicleGeometry& vehicle);

// The equilibrium as a nominal path point: constant joint angles, zero slopes.
NominalPathPoint<double> as_nominal(const CircularEquilibrium& equilibrium);

}  // namespace trailercert
