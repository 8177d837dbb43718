// A user's program built against the installed trailercert package.
#include <cmath>
#include <cstdio>

#include <trailercert/models.hpp>

int main() {
  const trailercert::VehicleGeometry v = trailercert::load_vehicle(VEHICLES_DIR "/truck-dolly-trailer.yaml");
  const double limit = trailercert::equilibrium_curvature_limit(v);
  const double expected = 1.0 / std::sqrt(3.9 * 3.9 + 8.0 * 8.0 - 1.7 * 1.7);
  std::printf("%s: equilibrium curvature limit %.6f 1/m\n", v.name.c_str(), limit);
  return std::abs(limit - expected) < 1e-12 ? 0 : 1;
}
