// Shared by the LMI problem tests: extreme eigenvalues and a printout of a design.
#pragma once

#include <algorithm>
#include <cstddef>
#include <iostream>
#include <vector>

#include <Eigen/Eigenvalues>

#include "trailercert/lmi.hpp"

namespace trailercert::lmi::test {

using Eigen::MatrixXd;

inline double min_of(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
inline double min_eig(const MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (m + m.transpose())).eigenvalues()(0);
}
inline double max_eig(const MatrixXd& m) {
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (m + m.transpose())).eigenvalues().maxCoeff();
}

inline void print(const char* what, const Design& d) {
  std::cout << "[" << what << "] status " << sdp::to_string(d.status) << ", feasible " << d.feasible
            << ", objective " << d.objective << ", eps " << d.decay_rate << ", iterations "
            << d.info.iterations << ", seconds " << d.info.seconds << "\n  K = " << d.K
            << "\n  P = " << d.P.row(0) << " / " << (d.P.rows() > 1 ? d.P.row(1) : d.P.row(0))
            << "\n  vertex margins:";
  for (std::size_t i = 0; i < std::min<std::size_t>(d.vertex_margins.size(), 4); ++i)
    std::cout << " " << d.vertex_margins[i];
  if (!d.vertex_margins.empty()) std::cout << " (min " << min_of(d.vertex_margins) << ")";
  std::cout << "\n  message: " << d.message << "\n  solver: " << d.info.message << "\n";
}

}  // namespace trailercert::lmi::test
