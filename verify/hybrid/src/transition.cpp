// Nominal paths of primitives, their parameter extents and the transition maps Phi_m.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "trailercert/hybrid.hpp"

namespace trailercert::hybrid {

NominalPathPoint<double> nominal_point(const VehicleGeometry& vehicle, int direction, const Eigen::VectorXd& z) {
  const std::size_t n = vehicle.num_trailers();
  const Eigen::Index ni = static_cast<Eigen::Index>(n);
  NominalPathPoint<double> nominal;
  nominal.kappa = std::tan(z(ni + 3)) / vehicle.truck.wheelbase;  // (2.12)
  nominal.joints.assign(z.data() + 3, z.data() + 3 + n);
  // The joint slopes per metre of the last axle's path: beta' per metre driven divided by the
  // last axle's signed speed, as the error model (4.35) expects (both carry the direction).
  const Eigen::VectorXd rates = n_trailer_spatial<double>(vehicle, z.head(ni + 3), direction, nominal.kappa);
  const double v_last = propagate_axles<double>(vehicle, nominal.joints, direction, nominal.kappa).speed[n];
  nominal.joint_slopes.resize(n);
  for (std::size_t k = 0; k < n; ++k) nominal.joint_slopes[k] = rates(static_cast<Eigen::Index>(3 + k)) / v_last;
  return nominal;
}

std::vector<double> primitive_parameters(const VehicleGeometry& vehicle, int direction, const Eigen::VectorXd& z,
                                         double curvature_limit) {
  const NominalPathPoint<double> nominal = nominal_point(vehicle, direction, z);
  std::vector<double> p{nominal.kappa};
  if (curvature_limit < 0.0) curvature_limit = equilibrium_curvature_limit(vehicle);
  if (std::abs(nominal.kappa) < curvature_limit) {
    const std::vector<double> eq = equilibrium_joints(vehicle, nominal.kappa);
    for (std::size_t k = 0; k < eq.size(); ++k) p.push_back(nominal.joints[k] - eq[k]);
  } else {
    p.insert(p.end(), nominal.joints.size(), std::numeric_limits<double>::infinity());  // no beta_e
  }
  p.insert(p.end(), nominal.joint_slopes.begin(), nominal.joint_slopes.end());
  return p;
}

namespace {

// The joint, steering-angle and steering-rate states (beta..., alpha, omega) of z: the only ones
// the parameters depend on (positions and heading do not enter their dynamics).
using IVec = std::vector<Interval>;

// f restricted to (beta, alpha, omega) in intervals; positions do not matter for these rates.
IVec reduced_rates(const VehicleGeometry& vehicle, int direction, const IVec& q, double u) {
  const std::size_t n = vehicle.num_trailers();
  VectorX<Interval> x(static_cast<Eigen::Index>(n + 3));
  x(0) = x(1) = x(2) = Interval(0.0);
  for (std::size_t k = 0; k < n; ++k) x(static_cast<Eigen::Index>(3 + k)) = q[k];
  const Interval kappa = tan(q[n]) / vehicle.truck.wheelbase;
  const VectorX<Interval> r = n_trailer_spatial<Interval>(vehicle, x, direction, kappa);
  IVec out(n + 2);
  for (std::size_t k = 0; k < n; ++k) out[k] = r(static_cast<Eigen::Index>(3 + k));
  out[n] = q[n + 1];
  out[n + 1] = Interval(u);
  return out;
}

bool inside(const Interval& a, const Interval& b) { return a.lo() >= b.lo() && a.hi() <= b.hi(); }

double magnitude(const Interval& x) { return std::max(std::abs(x.lo()), std::abs(x.hi())); }

// The parameters (kappa, delta, sigma) enclosed on the box q of (beta, alpha, omega).  Beyond
// the equilibrium curvature limit beta_e does not exist: delta is then unbounded (infinite).
IVec parameters_on(const VehicleGeometry& vehicle, int direction, const IVec& q, double curvature_limit) {
  const std::size_t n = vehicle.num_trailers();
  const Interval kappa = tan(q[n]) / vehicle.truck.wheelbase;
  const IVec joints(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(n));
  const bool representable = magnitude(kappa) < curvature_limit;
  const IVec eq = representable ? equilibrium_joints(vehicle, kappa) : IVec(n, Interval::entire());
  const IVec rates = reduced_rates(vehicle, direction, q, 0.0);
  const Interval v_last = propagate_axles<Interval>(vehicle, joints, Interval(static_cast<double>(direction)), kappa).speed[n];
  IVec p{kappa};
  for (std::size_t k = 0; k < n; ++k) p.push_back(joints[k] - eq[k]);
  for (std::size_t k = 0; k < n; ++k) p.push_back(rates[k] / v_last);
  return p;
}

}  // namespace

PrimitiveExtent primitive_extent(const VehicleGeometry& vehicle, const lattice::Primitive& primitive) {
  const std::size_t n = vehicle.num_trailers();
  const std::size_t dim = 1 + 2 * n;
  PrimitiveExtent e;
  e.primitive = primitive.id;
  e.direction = primitive.direction;
  e.sample_max.assign(dim, 0.0);
  e.proved_max.assign(dim, 0.0);
  const double limit = equilibrium_curvature_limit(vehicle);  // a scan: once per primitive
  for (const Eigen::VectorXd& z : primitive.z) {
    const std::vector<double> p = primitive_parameters(vehicle, primitive.direction, z, limit);
    for (std::size_t i = 0; i < dim; ++i) e.sample_max[i] = std::max(e.sample_max[i], std::abs(p[i]));
  }
  const Eigen::Index off = 3;
  for (std::size_t k = 0; k + 1 < primitive.s.size(); ++k) {
    // The interval's length rounded up (s_{k+1} - s_k is not exact for arbitrary doubles).
    const double h = (Interval(primitive.s[k + 1]) - Interval(primitive.s[k])).hi();
    if (!(h >= 0.0)) {
      throw InputError("(lattice)", "primitives[id " + std::to_string(primitive.id) + "].samples", std::to_string(k), "s must increase");
    }
    // The steering states are polynomials in s (u is constant on the interval): exact
    // enclosures omega_k + u [0, h] and alpha_k + omega_k [0, h] + u [0, h^2] / 2.
    const Eigen::VectorXd& zk = primitive.z[k];
    const Eigen::Index ia = off + static_cast<Eigen::Index>(n);
    const double u = primitive.u[k];
    const Interval span(0.0, h);
    const Interval alpha = Interval(zk(ia)) + Interval(zk(ia + 1)) * span + Interval(u) * (span * span) / Interval(2.0);
    const Interval omega = Interval(zk(ia + 1)) + Interval(u) * span;
    // The joints by Picard: if beta_k + [0, h] f(box) lies in box, the solution stays in it (and
    // then in beta_k + [0, h] f(box), which is used).
    IVec box(n + 2);
    for (std::size_t i = 0; i < n; ++i) {
      const double a = zk(off + static_cast<Eigen::Index>(i));
      const double b = primitive.z[k + 1](off + static_cast<Eigen::Index>(i));
      const double w = 1e-9 + 0.05 * std::abs(b - a) + 1e-9 * std::abs(a);
      box[i] = Interval(std::min(a, b) - w, std::max(a, b) + w);
    }
    box[n] = alpha;
    box[n + 1] = omega;
    IVec proved;
    constexpr int kPicardIterations = 40;
    for (int iter = 0; iter < kPicardIterations && proved.empty(); ++iter) {
      const IVec f = reduced_rates(vehicle, primitive.direction, box, u);
      IVec next = box;
      bool ok = true;
      for (std::size_t i = 0; i < n; ++i) {
        next[i] = Interval(zk(off + static_cast<Eigen::Index>(i))) + span * f[i];
        const bool inside_i = inside(next[i], box[i]);
        ok = ok && inside_i;
        if (!inside_i) {
          const Interval joined = hull(box[i], next[i]);
          const double w = 0.1 * (joined.hi() - joined.lo()) + 1e-9;
          box[i] = Interval(joined.lo() - w, joined.hi() + w);
        }
        if (!(box[i].hi() - box[i].lo() < 1.0)) {  // diverging: no enclosure this way
          ok = false;
          iter = kPicardIterations;
          break;
        }
      }
      if (ok) proved = next;
    }
    if (proved.empty()) {
      throw InputError("(lattice)", "primitives[id " + std::to_string(primitive.id) + "].samples", std::to_string(k),
                       "sample interval too long for the a-priori (Picard) enclosure of the joints; sample the primitive more densely");
    }
    const IVec p = parameters_on(vehicle, primitive.direction, proved, limit);
    for (std::size_t i = 0; i < dim; ++i) e.proved_max[i] = std::max(e.proved_max[i], magnitude(p[i]));
  }
  e.representable = std::isfinite(e.proved_max[1]);
  return e;
}

ParameterSet lattice_parameter_set(const lattice::Lattice& lattice, int direction, double relative_margin,
                                   std::vector<PrimitiveExtent>* extents) {
  const std::size_t n = lattice.vehicle.num_trailers();
  std::vector<double> hi(1 + 2 * n, 0.0);
  bool any = false;
  for (const lattice::Primitive& p : lattice.primitives) {
    if (p.direction != direction) continue;
    any = true;
    PrimitiveExtent e = primitive_extent(lattice.vehicle, p);
    if (e.representable) {
      for (std::size_t i = 0; i < hi.size(); ++i) hi[i] = std::max(hi[i], e.proved_max[i]);
    }
    if (extents != nullptr) extents->push_back(std::move(e));
  }
  if (!any) {
    throw InputError("(lattice)", "primitives", "", "must contain a primitive of direction " + std::to_string(direction));
  }
  ParameterSet set{direction, 0.0, std::vector<double>(n), std::vector<double>(n)};
  auto widen = [&](double v) { return v * (1.0 + relative_margin) + 1e-9; };
  // Representable primitives stay strictly below the equilibrium limit; the widening must not
  // push the set past it (validate_parameter_set requires max_curvature < the limit).
  set.max_curvature = std::min(widen(hi[0]), std::nextafter(equilibrium_curvature_limit(lattice.vehicle), 0.0));
  for (std::size_t k = 0; k < n; ++k) {
    set.joint_band[k] = widen(hi[1 + k]);
    set.slope_bound[k] = widen(hi[1 + n + k]);
  }
  return set;
}

std::vector<Outside> primitives_outside(const lattice::Lattice& lattice, const ParameterSet& set) {
  const std::vector<std::string> names = set.names();
  const std::vector<double> upper = set.upper();
  std::vector<Outside> out;
  for (const lattice::Primitive& p : lattice.primitives) {
    if (p.direction != set.direction) continue;
    const PrimitiveExtent e = primitive_extent(lattice.vehicle, p);
    Outside o{p.id, {}};
    for (std::size_t i = 0; i < upper.size(); ++i) {
      if (e.proved_max[i] > upper[i]) o.parameters.push_back(names[i]);
    }
    if (!o.parameters.empty()) out.push_back(std::move(o));
  }
  return out;
}

namespace {

// d/ds of (z, Phi) along the primitive: the nominal dynamics and Phi' = (A + B K) Phi.
void map_rates(const VehicleGeometry& vehicle, int direction, const Eigen::RowVectorXd& K, const Eigen::VectorXd& z,
               const Eigen::MatrixXd& Phi, double u, Eigen::VectorXd& dz, Eigen::MatrixXd& dPhi) {
  const Eigen::Index nx = K.size();
  dz = lattice::primitive_rates(vehicle, direction, z, u);
  const std::vector<double> e = error_jacobian_entries<double>(vehicle, direction, nominal_point(vehicle, direction, z));
  Eigen::MatrixXd Acl(nx, nx);
  for (Eigen::Index r = 0; r < nx; ++r) {
    for (Eigen::Index c = 0; c < nx; ++c) Acl(r, c) = e[static_cast<std::size_t>(r * nx + c)];
  }
  for (Eigen::Index r = 0; r < nx; ++r) Acl.row(r) += e[static_cast<std::size_t>(nx * nx + r)] * K;
  dPhi = Acl * Phi;
}

Eigen::MatrixXd integrate_map(const VehicleGeometry& vehicle, const lattice::Primitive& p, const Eigen::RowVectorXd& K,
                              int substeps) {
  const Eigen::Index nx = K.size();
  Eigen::MatrixXd Phi = Eigen::MatrixXd::Identity(nx, nx);
  Eigen::VectorXd d1, d2, d3, d4;
  Eigen::MatrixXd P1, P2, P3, P4;
  for (std::size_t k = 0; k + 1 < p.s.size(); ++k) {
    Eigen::VectorXd z = p.z[k];  // the nominal restarts at every sample (hybrid.hpp)
    const double h = (p.s[k + 1] - p.s[k]) / substeps;
    for (int i = 0; i < substeps; ++i) {
      map_rates(vehicle, p.direction, K, z, Phi, p.u[k], d1, P1);
      map_rates(vehicle, p.direction, K, z + 0.5 * h * d1, Phi + 0.5 * h * P1, p.u[k], d2, P2);
      map_rates(vehicle, p.direction, K, z + 0.5 * h * d2, Phi + 0.5 * h * P2, p.u[k], d3, P3);
      map_rates(vehicle, p.direction, K, z + h * d3, Phi + h * P3, p.u[k], d4, P4);
      z += h / 6.0 * (d1 + 2.0 * d2 + 2.0 * d3 + d4);
      Phi += h / 6.0 * (P1 + 2.0 * P2 + 2.0 * P3 + P4);
    }
  }
  return Phi;
}

}  // namespace

Eigen::MatrixXd transition_map(const VehicleGeometry& vehicle, const lattice::Primitive& primitive,
                               const Eigen::RowVectorXd& K, const TransitionOptions& options, double* error_estimate) {
  if (options.substeps < 1) throw std::invalid_argument("TransitionOptions::substeps must be >= 1");
  if (K.size() != static_cast<Eigen::Index>(vehicle.num_trailers() + 2)) {
    throw std::invalid_argument("transition_map: K must have n + 2 entries");
  }
  const Eigen::MatrixXd fine = integrate_map(vehicle, primitive, K, 2 * options.substeps);
  if (error_estimate != nullptr) {
    const Eigen::MatrixXd coarse = integrate_map(vehicle, primitive, K, options.substeps);
    *error_estimate = (fine - coarse).cwiseAbs().maxCoeff();
  }
  return fine;
}

}  // namespace trailercert::hybrid
