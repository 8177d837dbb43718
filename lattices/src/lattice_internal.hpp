// Pieces shared by the lattice sources (not installed).
#pragma once

#include <array>

#include <Eigen/Core>

#include "trailercert/lattices.hpp"

namespace trailercert::lattice {

// An element of the dihedral group of the square: mirror y -> -y first, then rotate by
// rotation * 90 degrees.
struct Symmetry {
  int rotation = 0;
  bool mirror = false;
  std::array<int, 2> apply(std::array<int, 2> v) const;
  int heading(const LatticeSpec& spec, int k) const;
  int state(const LatticeSpec& spec, int v) const;
  Eigen::VectorXd apply(const Eigen::VectorXd& z) const;  // z = (x, y, theta, joints, alpha, omega)
};
std::vector<Symmetry> all_symmetries();

double wrap_angle(double a);  // to [-pi, pi]

// The backward primitive of a forward one (time reversal with the steering rate negated).
Primitive reversed(const LatticeSpec& spec, const Primitive& p);

// Deterministic order (forward first, by start, end) and ids 0..N-1.
void sort_and_number(Lattice& lattice);

// JSON key names of the state components: x3, y3, theta3, beta3, beta2, alpha, omega for n = 2.
std::vector<std::string> state_keys(std::size_t num_trailers);

}  // namespace trailercert::lattice
