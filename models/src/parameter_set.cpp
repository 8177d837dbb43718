#include "trailercert/models/parameter_set.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "trailercert/models/equilibrium.hpp"
#include "trailercert/models/input_error.hpp"

namespace trailercert {
namespace {

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

std::vector<std::string> joint_names(std::size_t num_trailers) {
  std::vector<std::string> names;
  for (std::size_t i = num_trailers + 1; i >= 2; --i) names.push_back("beta" + std::to_string(i));
  return names;
}

std::vector<std::string> joint_names(const VehicleGeometry& vehicle) { return joint_names(vehicle.num_trailers()); }

std::vector<std::string> error_state_names(const VehicleGeometry& vehicle) {
  const std::string last = std::to_string(vehicle.num_trailers() + 1);
  std::vector<std::string> names = {"z" + last, "theta" + last};
  for (std::string& b : joint_names(vehicle)) names.push_back(std::move(b));
  return names;
}

std::vector<double> ParameterSet::lower() const {
  std::vector<double> lo{-max_curvature};
  for (double b : joint_band) lo.push_back(-b);
  for (double s : slope_bound) lo.push_back(-s);
  return lo;
}

std::vector<double> ParameterSet::upper() const {
  std::vector<double> hi{max_curvature};
  for (double b : joint_band) hi.push_back(b);
  for (double s : slope_bound) hi.push_back(s);
  return hi;
}

std::vector<std::string> ParameterSet::names() const {
  const std::vector<std::string> joints = joint_names(joint_band.size());  // one band per joint
  std::vector<std::string> names{"kappa_r"};
  for (const std::string& j : joints) names.push_back("delta_" + j);
  for (const std::string& j : joints) names.push_back("sigma_" + j);
  return names;
}

void validate_parameter_set(const VehicleGeometry& vehicle, const ParameterSet& set,
                            const std::string& source) {
  const std::size_t n = vehicle.num_trailers();
  if (set.direction != 1 && set.direction != -1) {
    throw InputError(source, "direction", std::to_string(set.direction), "must be forward (+1) or backward (-1)");
  }
  const double limit = equilibrium_curvature_limit(vehicle);
  if (!std::isfinite(set.max_curvature) || set.max_curvature < 0.0 || !(set.max_curvature < limit)) {
    throw InputError(source, "max_curvature", number_text(set.max_curvature),
                     "must be finite, >= 0 and below the vehicle's equilibrium curvature limit " +
                         number_text(limit) + " 1/m");
  }
  if (set.joint_band.size() != n) {
    throw InputError(source, "joint_band", std::to_string(set.joint_band.size()) + " entries",
                     "needs one band per joint (" + std::to_string(n) + ")");
  }
  if (set.slope_bound.size() != n) {
    throw InputError(source, "slope_bound", std::to_string(set.slope_bound.size()) + " entries",
                     "needs one bound per joint (" + std::to_string(n) + ")");
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double b = set.joint_band[k], s = set.slope_bound[k];
    if (!std::isfinite(b) || b < 0.0 || b >= std::numbers::pi / 2) {
      throw InputError(source, "joint_band[" + std::to_string(k) + "]", number_text(b),
                       "must be finite, >= 0 and below pi/2 rad");
    }
    if (!std::isfinite(s) || s < 0.0) {
      throw InputError(source, "slope_bound[" + std::to_string(k) + "]", number_text(s),
                       "must be finite and >= 0 rad/m");
    }
  }
}

std::string jacobian_entry_name(std::size_t num_states, std::size_t e) {
  if (e < num_states * num_states) {
    return "A[" + std::to_string(e / num_states) + "][" + std::to_string(e % num_states) + "]";
  }
  return "B[" + std::to_string(e - num_states * num_states) + "][0]";
}

std::vector<Interval> natural_jacobian_enclosure(const VehicleGeometry& vehicle, int direction,
                                                 const std::vector<double>& lo, const std::vector<double>& hi) {
  if (lo.size() != hi.size()) throw std::invalid_argument("jacobian enclosure: lo and hi differ in length");
  std::vector<Interval> p;
  p.reserve(lo.size());
  for (std::size_t i = 0; i < lo.size(); ++i) p.emplace_back(lo[i], hi[i]);
  return error_jacobian_entries(vehicle, direction, nominal_at(vehicle, p));
}

std::vector<Interval> jacobian_enclosure(const VehicleGeometry& vehicle, int direction, const std::vector<double>& lo,
                                         const std::vector<double>& hi, std::vector<Dual<Interval>>* gradients) {
  std::vector<Interval> result = natural_jacobian_enclosure(vehicle, direction, lo, hi);
  refine_by_mean_value(vehicle, direction, lo, hi, result, gradients);
  return result;
}

void refine_by_mean_value(const VehicleGeometry& vehicle, int direction, const std::vector<double>& lo,
                          const std::vector<double>& hi, std::vector<Interval>& natural,
                          std::vector<Dual<Interval>>* gradients) {
  const std::size_t dim = lo.size();
  // Gradients over the box: nested duals (outer: error state and input, inner: parameters).
  std::vector<Dual<Interval>> p;
  p.reserve(dim);
  for (std::size_t i = 0; i < dim; ++i) p.push_back(Dual<Interval>::variable(Interval(lo[i], hi[i]), i, dim));
  std::vector<Dual<Interval>> graded = error_jacobian_entries(vehicle, direction, nominal_at(vehicle, p));
  std::vector<Interval> centre(dim);
  bool finite_centre = true;
  for (std::size_t i = 0; i < dim; ++i) {
    centre[i] = Interval(lo[i] + 0.5 * (hi[i] - lo[i]));
    finite_centre = finite_centre && std::isfinite(centre[i].lo());
  }
  // A box too wide for its centre to be a double has no mean-value form: the natural one stands.
  if (finite_centre) {
    const std::vector<Interval> at_centre = error_jacobian_entries(vehicle, direction, nominal_at(vehicle, centre));
    for (std::size_t k = 0; k < natural.size(); ++k) {
      Interval mv = at_centre[k];
      for (std::size_t i = 0; i < dim; ++i) {
        mv = mv + graded[k].derivative(i) * (Interval(lo[i], hi[i]) - centre[i]);  // X_i - c_i, rounded outwards
      }
      const double l = std::max(natural[k].lo(), mv.lo()), h = std::min(natural[k].hi(), mv.hi());
      if (!(l <= h)) throw std::logic_error("jacobian enclosure: disjoint enclosures of one entry (an unsound interval operation)");
      natural[k] = Interval(l, h);
    }
  }
  if (gradients != nullptr) *gradients = std::move(graded);
}

}  // namespace trailercert
