// Helpers shared by the SDP solver tests: independent checks of solutions and certificates,
// computed from the problem data only (not from the solver's internals).
#pragma once

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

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

// F_matrix, block `block`, = M (its nonzeros, upper triangle).
inline void add_dense(Problem& p, int matrix, int block, const Eigen::MatrixXd& M) {
  for (int c = 0; c < M.cols(); ++c)
    for (int r = 0; r <= c; ++r)
      if (M(r, c) != 0.0) p.add(matrix, block, r, c, M(r, c));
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

// The largest of the six DIMACS errors, in magnitude.
inline double worst_of(const std::array<double, 6>& dimacs) {
  double w = 0;
  for (double e : dimacs) w = std::max(w, std::fabs(e));
  return w;
}

inline double max_abs(const std::vector<Eigen::MatrixXd>& blocks) {
  double hi = 0;
  for (const auto& M : blocks) hi = std::max(hi, M.cwiseAbs().maxCoeff());
  return hi;
}

// A graph-partitioning relaxation shaped like SDPLIB's gpp problems: diag(Y) = 1 and ⟨J, Y⟩ = 0
// with J the all-ones matrix (constraint 1, c₁ = 0), so every feasible Y is singular along the
// ones vector (no interior) and the dual side's τ settles early, unless facial reduction
// (Settings::facial_reduction) restricts Y to that face first.  Solved as given, the end game
// lives on its refinement: before the conjugate-gradient refinement (refine_in_end_game) these
// stopped at 2.7e-7..5.5e-7.
inline Problem graph_partition(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Problem p;
  p.num_variables = n + 1;
  p.blocks.push_back({BlockKind::psd, n});
  p.c = Eigen::VectorXd::Ones(n + 1);
  p.c[0] = 0.0;
  std::vector<int> degree(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (uniform(rng) < 0.12) {
        p.add(0, 0, i, j, 0.25);
        ++degree[static_cast<std::size_t>(i)], ++degree[static_cast<std::size_t>(j)];
      }
  for (int i = 0; i < n; ++i) {
    p.add(0, 0, i, i, -0.25 * degree[static_cast<std::size_t>(i)] - 0.25);
    for (int j = i; j < n; ++j) p.add(1, 0, i, j, 1.0);
    p.add(i + 2, 0, i, i, 1.0);
  }
  return p;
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
