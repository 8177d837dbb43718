// Vehicle geometry (the fixed model; SI units: metres, radians) and its YAML file format.
//
//   name: full-scale truck with dolly-steered trailer
//   truck: {wheelbase: 4.6, hitch_offset: 1.7, max_steering_angle: 0.7854, max_steering_rate: 0.8}
//   trailers:                       # from the truck backwards
//     - {name: dolly, length: 3.9, hitch_offset: 0.0}
//     - {name: semitrailer, length: 8.0, hitch_offset: 0.0}
//
// Thesis notation (Section 2.4): L1 = truck.wheelbase, M1 = truck.hitch_offset (positive behind
// the rear axle), L(i+2) = trailers[i].length, M(i+2) = trailers[i].hitch_offset.  The hitch
// offset of the last trailer has no effect on the kinematics (nothing is hitched to it).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace trailercert {

struct TruckGeometry {
  double wheelbase = 0.0;           // L1 [m]
  double hitch_offset = 0.0;        // M1 [m], positive behind the rear axle
  double max_steering_angle = 0.0;  // alpha_max [rad], in (0, pi/2)
  double max_steering_rate = 0.0;   // omega_max [rad/s], >= 0
};

struct TrailerGeometry {
  std::string name;
  double length = 0.0;        // L(i+2) [m]: hitch (or previous axle) to this body's axle
  double hitch_offset = 0.0;  // M(i+2) [m]: this axle to the hitch of the next trailer
};

struct VehicleGeometry {
  std::string name;
  TruckGeometry truck;
  std::vector<TrailerGeometry> trailers;  // from the truck backwards

  std::size_t num_trailers() const { return trailers.size(); }
  // L_i, i = 1 .. n+1 (L1 is the truck's wheelbase).
  double length(std::size_t i) const;
  // M_i, i = 1 .. n+1 (M1 is the truck's hitch offset).
  double hitch_offset(std::size_t i) const;
  // kappa_max = tan(alpha_max) / L1, (2.12).
  double max_curvature() const;
};

// Reads and validates a vehicle file.  Unknown keys are not errors; they are appended to
// `warnings` (when given).  Throws InputError (input_error.hpp) naming the file, the field path,
// the value and the rule for a missing field, a wrong type, NaN/Inf, a non-positive length, a
// negative steering rate, a steering limit outside (0, pi/2), or a geometry whose domain of
// definition or set of circular equilibria is degenerate.
VehicleGeometry load_vehicle(const std::filesystem::path& file,
                             std::vector<std::string>* warnings = nullptr);
// The same from YAML text; `source` names it in messages.
VehicleGeometry parse_vehicle(const std::string& yaml_text, const std::string& source,
                              std::vector<std::string>* warnings = nullptr);
// The semantic rules alone (used by parse_vehicle; also for geometries built in code).
void validate_vehicle(const VehicleGeometry& vehicle, const std::string& source);

// The same kinematics: every length and hitch offset equal (the last trailer's hitch offset,
// which moves nothing, excepted); names and steering limits are not compared.
bool same_kinematics(const VehicleGeometry& a, const VehicleGeometry& b);

}  // namespace trailercert
