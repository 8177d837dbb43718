// Exact Jacobians by forward-mode automatic differentiation (Eigen::AutoDiffScalar) of the same
// templated functions that give values: no finite differences, no hand-derived formulas.
#pragma once

#include <cstddef>
#include <utility>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "trailercert/models/path_error.hpp"

namespace trailercert {

using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

// f(x, u) and its Jacobians A = df/dx, B = df/du at (x0, u0).
struct Linearization {
  Eigen::VectorXd value;
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
};

// f is called as f(const VectorX<AutoDiff>& x, const VectorX<AutoDiff>& u) -> VectorX<AutoDiff>
// (a generic lambda over the templated model is the usual argument).
template <class F>
Linearization linearize(F&& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& u0) {
  const Eigen::Index nx = x0.size(), nu = u0.size(), nv = nx + nu;
  VectorX<AutoDiff> x(nx), u(nu);
  for (Eigen::Index i = 0; i < nx; ++i) x(i) = AutoDiff(x0(i), static_cast<int>(nv), static_cast<int>(i));
  for (Eigen::Index j = 0; j < nu; ++j) u(j) = AutoDiff(u0(j), static_cast<int>(nv), static_cast<int>(nx + j));
  const VectorX<AutoDiff> y = std::forward<F>(f)(x, u);
  Linearization lin;
  lin.value.resize(y.size());
  lin.A.resize(y.size(), nx);
  lin.B.resize(y.size(), nu);
  for (Eigen::Index r = 0; r < y.size(); ++r) {
    lin.value(r) = y(r).value();
    Eigen::VectorXd g = y(r).derivatives();
    if (g.size() == 0) g = Eigen::VectorXd::Zero(nv);  // an output that does not depend on (x, u)
    lin.A.row(r) = g.head(nx).transpose();
    lin.B.row(r) = g.tail(nu).transpose();
  }
  return lin;
}

// The nominal path point with every entry converted to another scalar (constants, no derivatives).
template <class T>
NominalPathPoint<T> cast_nominal(const NominalPathPoint<double>& p) {
  NominalPathPoint<T> q;
  q.kappa = T(p.kappa);
  for (double b : p.joints) q.joints.push_back(T(b));
  for (double b : p.joint_slopes) q.joint_slopes.push_back(T(b));
  return q;
}

// Jacobian linearization of the path-following error model about x~ = 0, kappa~ = 0 at one
// nominal path point: x~' = A x~ + B kappa~ (per metre driven; A, B include the direction d).
Linearization linearize_path_error(const VehicleGeometry& vehicle, int direction,
                                   const NominalPathPoint<double>& nominal);

}  // namespace trailercert
