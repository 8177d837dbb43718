#include "trailercert/models/equilibrium.hpp"

#include <cmath>
#include <limits>

namespace trailercert {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

double equilibrium_existence_limit(const VehicleGeometry& vehicle) {
  // R_{k+1}^2 = R_1^2 - S_k with S_k = sum_{i<=k} (L_{i+1}^2 - M_i^2): all real iff R_1^2 > max S_k.
  double partial = 0.0;
  double worst = -kInf;
  for (std::size_t k = 1; k <= vehicle.num_trailers(); ++k) {
    const double l = vehicle.length(k + 1), m = vehicle.hitch_offset(k);
    partial += l * l - m * m;
    if (!(partial <= worst)) worst = partial;  // also carries a NaN through
  }
  if (std::isnan(worst)) return std::numeric_limits<double>::quiet_NaN();
  if (worst <= 0.0) return kInf;
  return 1.0 / std::sqrt(worst);
}

std::optional<CircularEquilibrium> circular_equilibrium(const VehicleGeometry& vehicle, double kappa) {
  const std::size_t n = vehicle.num_trailers();
  CircularEquilibrium eq;
  eq.kappa = kappa;
  eq.joints.assign(n, 0.0);
  if (kappa == 0.0) {
    eq.radii.assign(n + 1, kInf);
    return eq;
  }
  if (!(std::abs(kappa) < equilibrium_existence_limit(vehicle))) return std::nullopt;
  const double sign = kappa > 0.0 ? 1.0 : -1.0;
  double radius = 1.0 / std::abs(kappa);
  eq.radii.push_back(radius);
  for (std::size_t i = 1; i <= n; ++i) {
    const double l = vehicle.length(i + 1), m = vehicle.hitch_offset(i);
    const double next_squared = radius * radius + m * m - l * l;
    if (!(next_squared > 0.0)) return std::nullopt;
    const double next = std::sqrt(next_squared);
    eq.joints[joint_slot(n, i + 1)] = sign * (std::atan(m / radius) + std::atan(l / next));
    eq.radii.push_back(next);
    radius = next;
  }
  eq.last_axle_curvature = sign / radius;
  return eq;
}

double equilibrium_curvature_limit(const VehicleGeometry& vehicle) {
  const double existence = equilibrium_existence_limit(vehicle);
  if (std::isnan(existence)) return existence;
  // Beyond 1000 1/m (a 1 mm turning radius) no physical vehicle steers; scan up to there.
  const double cap = std::isinf(existence) ? 1e3 : existence;
  auto admissible = [&](double kappa) {
    const auto eq = circular_equilibrium(vehicle, kappa);
    return eq && check_domain(vehicle, eq->joints, kappa).inside;
  };
  // The equilibrium curve is symmetric in kappa, so positive curvatures suffice.  A grid finds
  // the first inadmissible curvature, bisection then locates the boundary.
  constexpr int kGrid = 4096;
  double previous = 0.0;
  for (int j = 1; j < kGrid; ++j) {
    const double kappa = cap * static_cast<double>(j) / kGrid;
    if (!admissible(kappa)) {
      double lo = previous, hi = kappa;
      for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (admissible(mid) ? lo : hi) = mid;
      }
      return lo;
    }
    previous = kappa;
  }
  return existence;
}

NominalPathPoint<double> as_nominal(const CircularEquilibrium& equilibrium) {
  NominalPathPoint<double> p;
  p.kappa = equilibrium.kappa;
  p.joints = equilibrium.joints;
  p.joint_slopes.assign(equilibrium.joints.size(), 0.0);
  return p;
}

}  // namespace trailercert
