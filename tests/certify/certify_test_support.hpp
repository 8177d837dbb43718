// Shared by the certify tests: the shipped vehicle files by name.
#pragma once

#include <string>

#include "trailercert/certify.hpp"

namespace trailercert::test {

inline VehicleGeometry load(const std::string& name) {
  return load_vehicle(std::string(TRAILERCERT_VEHICLES_DIR) + "/" + name);
}

}  // namespace trailercert::test
