// Shared helpers for the model tests: seeded random geometries and states.
#pragma once

#include <random>
#include <string>

#include "trailercert/models.hpp"

namespace trailercert::test {

inline VehicleGeometry default_truck() {
  return load_vehicle(std::string(TRAILERCERT_VEHICLES_DIR) + "/truck-dolly-trailer.yaml");
}

// A random general n-trailer: lengths in [1, 10] m, hitch offsets in [-1.5, 2.5] m (or 0).
inline VehicleGeometry random_vehicle(std::mt19937& rng, std::size_t n, bool on_axle_trailers) {
  std::uniform_real_distribution<double> length(1.0, 10.0), offset(-1.5, 2.5), angle(0.3, 1.2);
  VehicleGeometry v;
  v.name = "random";
  v.truck = {length(rng), offset(rng), angle(rng), 0.5};
  for (std::size_t i = 0; i < n; ++i) {
    v.trailers.push_back({"t" + std::to_string(i), length(rng), on_axle_trailers ? 0.0 : offset(rng)});
  }
  return v;
}

inline double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace trailercert::test
