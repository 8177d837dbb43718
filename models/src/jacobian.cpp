#include "trailercert/models/jacobian.hpp"

namespace trailercert {

Linearization linearize_path_error(const VehicleGeometry& vehicle, int direction,
                                   const NominalPathPoint<double>& nominal) {
  const Eigen::Index nx = static_cast<Eigen::Index>(vehicle.num_trailers()) + 2;
  const NominalPathPoint<AutoDiff> nominal_ad = cast_nominal<AutoDiff>(nominal);
  auto f = [&](const VectorX<AutoDiff>& x, const VectorX<AutoDiff>& u) {
    return path_error_rates(vehicle, direction, nominal_ad, x, u(0));
  };
  return linearize(f, Eigen::VectorXd::Zero(nx), Eigen::VectorXd::Zero(1));
}

}  // namespace trailercert
