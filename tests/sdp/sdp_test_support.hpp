// Helpers shared by the SDP solver tests: independent checks of solutions and certificates,
// computed from the problem data only (not from the solver's internals).
#pragma once

#include <cctype>
#include <string>

#include <Eigen/Dense>

#include "trailercert/sdp.hpp"

namespace trailercert::sdp::testing {

// Σ coeff(i) Fᵢ per block; coeff(0) multiplies F₀.
template <class Coeff>
std::vector<Eigen::MatrixXd> combine(const Problem& p, Coeff coeff) {
  std::vector<Eigen::MatrixXd> out;
  for (const Block& b : p.blocks) out.push_back(Eigen::MatrixXd::Zero(b.dim, b.dim));
  for (const Entry& e : p.entries) {
    const double v = coeff(e.matrix) * e.value;
    auto& M = out[static_cast<std::size_t>(e.block)];
    M(e.row, e.col) += v;
    if (e.row != e.col) M(e.col, e.row) += v;
  }
  return out;
}

// ⟨Fₖ, Y⟩ for k = 0..m.
inline Eigen::VectorXd inner_products(const Problem& p, const std::vector<Eigen::MatrixXd>& Y) {
  Eigen::VectorXd r = Eigen::VectorXd::Zero(p.num_variables + 1);
  for (const Entry& e : p.entries)
    r[e.matrix] += (e.row == e.col ? 1.0 : 2.0) * e.value * Y[static_cast<std::size_t>(e.block)](e.row, e.col);
  return r;
}

inline double min_eigenvalue(const std::vector<Eigen::MatrixXd>& blocks) {
  double lo = std::numeric_limits<double>::infinity();
  for (const auto& M : blocks) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly);
    lo = std::min(lo, es.eigenvalues()[0]);
  }
  return lo;
}

inline double max_abs(const std::vector<Eigen::MatrixXd>& blocks) {
  double hi = 0;
  for (const auto& M : blocks) hi = std::max(hi, M.cwiseAbs().maxCoeff());
  return hi;
}

// gtest parameter names from a display name: "entry twice" → "entry_twice".
struct NameOf {
  template <class Info>
  std::string operator()(const Info& param) const {
    std::string n = param.param.name;
    for (char& ch : n)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    return n;
  }
};

}  // namespace trailercert::sdp::testing
