// The motion-primitive OCP (3.3) on the spatial model, transcribed by trapezoidal collocation
// and solved by Ipopt through its TNLP interface with exact first and second derivatives.
//
//   min  S * int_0^1 (1 + w_a alpha^2 + w_w omega^2 + w_u u^2) dtau          (s = S tau)
//   s.t. dz/dtau = S F(z, u),  F = (f(x, tan(alpha)/L1), omega, u)          (2.14)-(2.17)
//        z(0) = z_start,  z(1) = z_end (free end position: only heading and shape fixed)
//        |alpha| <= alpha_max, |omega| <= omega_max, |u| <= u_max, |beta_i| <= beta_max,
//        0 < S <= S_max.
// u is piecewise constant (u_k on interval k).  Defects of interval k: the trapezoidal rule
// x_{k+1} - x_k - (h S / 2)(f(z_k) + f(z_{k+1})) for the vehicle states, and the exact
// solution of the steering chain, omega_{k+1} - omega_k - hS u_k and
// alpha_{k+1} - alpha_k - hS omega_k - (hS)^2 u_k / 2, so that re-integration with the same
// piecewise-constant u reproduces alpha and omega exactly (no odd-even oscillation of u).
// The vehicle part of F is the models module's templated n_trailer_spatial evaluated on
// Dual<Dual<double>>: value, gradient and Hessian over the nonlinear node variables
// (theta, beta_{n+1}..beta_2, alpha); x and y never enter F, omega and u enter linearly.
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <stdexcept>

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>

#include "trailercert/lattices.hpp"
#include "trailercert/models/dual.hpp"
#include "trailercert/models/equilibrium.hpp"
#include "trailercert/models/kinematics.hpp"

namespace trailercert::lattice {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using D1 = Dual<double>;
using D2 = Dual<D1>;

// F at one node with its Jacobian over the node variables (z, u) and the Hessians of the
// vehicle rows over the nonlinear block (z indices 2 .. n+3).
struct NodeEval {
  Eigen::VectorXd F;
  Eigen::MatrixXd J;               // nz x nv
  std::vector<Eigen::MatrixXd> H;  // n+3 vehicle rows, each nl x nl
};

NodeEval eval_node(const VehicleGeometry& vehicle, const double* v, bool hessian) {
  const int n = static_cast<int>(vehicle.num_trailers());
  const int nz = n + 5, nv = nz + 1, nl = n + 2, ia = n + 3, iw = n + 4;
  NodeEval e;
  e.F = Eigen::VectorXd::Zero(nz);
  e.J = Eigen::MatrixXd::Zero(nz, nv);
  VectorX<D2> x(n + 3);
  x(0) = D2(v[0]);
  x(1) = D2(v[1]);
  for (int j = 0; j < nl - 1; ++j) {
    x(2 + j) = D2::variable(D1::variable(v[2 + j], static_cast<std::size_t>(j), static_cast<std::size_t>(nl)),
                            static_cast<std::size_t>(j), static_cast<std::size_t>(nl));
  }
  const auto last = static_cast<std::size_t>(nl - 1);
  const D2 alpha = D2::variable(D1::variable(v[ia], last, static_cast<std::size_t>(nl)), last, static_cast<std::size_t>(nl));
  const D2 kappa = tan(alpha) / vehicle.truck.wheelbase;  // (2.12)
  const VectorX<D2> f = n_trailer_spatial(vehicle, x, +1, kappa);
  if (hessian) e.H.assign(static_cast<std::size_t>(n + 3), Eigen::MatrixXd::Zero(nl, nl));
  for (int i = 0; i < n + 3; ++i) {
    e.F(i) = f(i).value().value();
    for (int j = 0; j < nl; ++j) {
      const D1 dj = f(i).derivative(static_cast<std::size_t>(j));
      e.J(i, 2 + j) = dj.value();
      if (hessian) {
        for (int k = 0; k < nl; ++k) e.H[static_cast<std::size_t>(i)](j, k) = dj.derivative(static_cast<std::size_t>(k));
      }
    }
  }
  // The steering chain alpha' = omega, omega' = u is integrated exactly (see chain_defect);
  // its rows stay zero here.
  (void)ia;
  (void)iw;
  return e;
}

class PrimitiveNlp : public Ipopt::TNLP {
 public:
  PrimitiveNlp(const VehicleGeometry& vehicle, const LatticeSpec& spec, const Eigen::VectorXd& z0,
               const Eigen::VectorXd& z1, bool free_end, const OcpResult* guess)
      : vehicle_(vehicle), spec_(spec), z0_(z0), z1_(z1), free_end_(free_end), guess_(guess) {
    n_ = static_cast<int>(vehicle.num_trailers());
    nz_ = n_ + 5;
    nv_ = nz_ + 1;
    N_ = spec.intervals;
    h_ = 1.0 / N_;
  }

  OcpResult result;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = (N_ + 1) * nv_ + 1;
    m = N_ * nz_;
    nnz_jac = N_ * nz_ * (2 * nv_ + 1);
    nnz_h = (N_ + 1) * (nv_ * (nv_ + 1) / 2 + nv_) + 1;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    const double inf = 1e19;
    // The nodes get bounds tightened by spec.bound_margin: between nodes the states may bulge
    // a little beyond the nodes' values, and re-validation checks the true bounds everywhere.
    const double amax = alpha_max() - spec_.bound_margin, wmax = omega_max() - spec_.bound_margin;
    const double bmax = spec_.max_joint_angle - spec_.bound_margin;
    for (int k = 0; k <= N_; ++k) {
      double* lo = xl + k * nv_;
      double* hi = xu + k * nv_;
      for (int j = 0; j < 3; ++j) { lo[j] = -inf; hi[j] = inf; }
      for (int j = 3; j < 3 + n_; ++j) { lo[j] = -bmax; hi[j] = bmax; }
      lo[n_ + 3] = -amax; hi[n_ + 3] = amax;
      lo[n_ + 4] = -wmax; hi[n_ + 4] = wmax;
      lo[nz_] = -spec_.max_steering_acceleration; hi[nz_] = spec_.max_steering_acceleration;
      if (k == N_) lo[nz_] = hi[nz_] = 0.0;  // u_N has no interval
      if (k == 0 || k == N_) {
        const Eigen::VectorXd& zb = k == 0 ? z0_ : z1_;
        for (int j = 0; j < nz_; ++j) {
          if (k == N_ && free_end_ && j < 2) continue;
          lo[j] = hi[j] = zb(j);
        }
      }
    }
    // With a free end position the length is fixed at its guess: otherwise the cost, linear in
    // S, pulls S towards zero before the heading change is feasible.
    xl[n - 1] = free_end_ ? initial_length() : 0.5;
    xu[n - 1] = free_end_ ? initial_length() : spec_.max_length;
    for (int i = 0; i < m; ++i) gl[i] = gu[i] = 0.0;
    return true;
  }

  bool get_starting_point(Index n, bool, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    // Straight-line interpolation of every state; the length from the chord or, for a free end,
    // from the heading change at a third of the maximum curvature.
    if (guess_ != nullptr && static_cast<int>(guess_->z.size()) == N_ + 1) {
      // Warm start from an earlier solution, its positions sheared onto the new end.
      const Eigen::VectorXd shift = z1_ - guess_->z.back();
      for (int k = 0; k <= N_; ++k) {
        for (int j = 0; j < nz_; ++j) x[k * nv_ + j] = guess_->z[static_cast<std::size_t>(k)](j) + (j < 2 ? k * h_ * shift(j) : 0.0);
        x[k * nv_ + nz_] = guess_->u[static_cast<std::size_t>(k)];
      }
      x[n - 1] = guess_->length;
      return true;
    }
    Eigen::VectorXd z1 = z1_;
    const double length = initial_length();
    if (free_end_) {
      const double mean = 0.5 * (z0_(2) + z1_(2));
      z1(0) = z0_(0) + length * std::cos(mean);
      z1(1) = z0_(1) + length * std::sin(mean);
    }
    for (int k = 0; k <= N_; ++k) {
      const double t = k * h_;
      for (int j = 0; j < nz_; ++j) x[k * nv_ + j] = (1.0 - t) * z0_(j) + t * z1(j);
      x[k * nv_ + n_ + 4] = (z1(n_ + 3) - z0_(n_ + 3)) / length;
      x[k * nv_ + nz_] = 0.0;
    }
    x[n - 1] = length;
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    const double S = x[n - 1];
    double sum = 0.0;
    for (int k = 0; k <= N_; ++k) sum += weight(k) * running_cost(x + k * nv_) + (k < N_ ? control_cost(x + k * nv_) : 0.0);
    f = S * h_ * sum;
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    const double S = x[n - 1];
    double sum = 0.0;
    for (int k = 0; k <= N_; ++k) {
      const double* v = x + k * nv_;
      double* gk = g + k * nv_;
      for (int j = 0; j < nv_; ++j) gk[j] = 0.0;
      const double c = S * h_ * weight(k);
      gk[n_ + 3] = c * 2.0 * spec_.weights.alpha * v[n_ + 3];
      gk[n_ + 4] = c * 2.0 * spec_.weights.omega * v[n_ + 4];
      gk[nz_] = k < N_ ? S * h_ * 2.0 * spec_.weights.u * v[nz_] : 0.0;
      sum += weight(k) * running_cost(v) + (k < N_ ? control_cost(v) : 0.0);
    }
    g[n - 1] = h_ * sum;
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index, Number* g) override {
    const double S = x[n - 1];
    std::vector<Eigen::VectorXd> F(static_cast<std::size_t>(N_ + 1));
    for (int k = 0; k <= N_; ++k) F[static_cast<std::size_t>(k)] = eval_node(vehicle_, x + k * nv_, false).F;
    const int ia = n_ + 3, iw = n_ + 4;
    for (int k = 0; k < N_; ++k) {
      const double* a = x + k * nv_;
      const double* b = x + (k + 1) * nv_;
      for (int i = 0; i < n_ + 3; ++i) {
        g[k * nz_ + i] = b[i] - a[i] - 0.5 * h_ * S * (F[static_cast<std::size_t>(k)](i) + F[static_cast<std::size_t>(k + 1)](i));
      }
      const double hs = h_ * S;
      g[k * nz_ + ia] = b[ia] - a[ia] - hs * a[iw] - 0.5 * hs * hs * a[nz_];
      g[k * nz_ + iw] = b[iw] - a[iw] - hs * a[nz_];
    }
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index, Index* row, Index* col, Number* val) override {
    if (val == nullptr) {
      int e = 0;
      for (int k = 0; k < N_; ++k) {
        for (int i = 0; i < nz_; ++i) {
          for (int j = 0; j < 2 * nv_; ++j) { row[e] = k * nz_ + i; col[e] = k * nv_ + j; ++e; }
          row[e] = k * nz_ + i; col[e] = n - 1; ++e;
        }
      }
      return true;
    }
    const double S = x[n - 1];
    std::vector<NodeEval> ev;
    ev.reserve(static_cast<std::size_t>(N_ + 1));
    for (int k = 0; k <= N_; ++k) ev.push_back(eval_node(vehicle_, x + k * nv_, false));
    int e = 0;
    for (int k = 0; k < N_; ++k) {
      const NodeEval& a = ev[static_cast<std::size_t>(k)];
      const NodeEval& b = ev[static_cast<std::size_t>(k + 1)];
      for (int i = 0; i < n_ + 3; ++i) {
        for (int j = 0; j < nv_; ++j) val[e++] = (i == j ? -1.0 : 0.0) - 0.5 * h_ * S * a.J(i, j);
        for (int j = 0; j < nv_; ++j) val[e++] = (i == j ? 1.0 : 0.0) - 0.5 * h_ * S * b.J(i, j);
        val[e++] = -0.5 * h_ * (a.F(i) + b.F(i));
      }
      const int ia = n_ + 3, iw = n_ + 4;
      const double* va = x + k * nv_;
      const double hs = h_ * S;
      for (int i = ia; i <= iw; ++i) {
        for (int j = 0; j < nv_; ++j) {
          double d = i == j ? -1.0 : 0.0;
          if (i == ia && j == iw) d = -hs;
          if (i == ia && j == nz_) d = -0.5 * hs * hs;
          if (i == iw && j == nz_) d = -hs;
          val[e++] = d;
        }
        for (int j = 0; j < nv_; ++j) val[e++] = i == j ? 1.0 : 0.0;
        val[e++] = i == ia ? -h_ * va[iw] - h_ * hs * va[nz_] : -h_ * va[nz_];
      }
    }
    return true;
  }

  bool eval_h(Index n, const Number* x, bool, Number sigma, Index, const Number* lambda, bool, Index,
              Index* row, Index* col, Number* val) override {
    const int per_node = nv_ * (nv_ + 1) / 2 + nv_;
    if (val == nullptr) {
      int e = 0;
      for (int k = 0; k <= N_; ++k) {
        for (int r = 0; r < nv_; ++r) {
          for (int c = 0; c <= r; ++c) { row[e] = k * nv_ + r; col[e] = k * nv_ + c; ++e; }
        }
        for (int j = 0; j < nv_; ++j) { row[e] = n - 1; col[e] = k * nv_ + j; ++e; }
      }
      row[e] = n - 1; col[e] = n - 1;
      return true;
    }
    const double S = x[n - 1];
    const int nl = n_ + 2;
    val[(N_ + 1) * per_node] = 0.0;  // d^2/dS^2: only the steering chain's (hS)^2 term
    for (int k = 0; k <= N_; ++k) {
      const double* v = x + k * nv_;
      const NodeEval ev = eval_node(vehicle_, v, true);
      // mu_i: the multiplier of S F_i at this node, from the one or two adjacent defects.
      Eigen::VectorXd mu = Eigen::VectorXd::Zero(nz_);
      for (int i = 0; i < nz_; ++i) {
        if (k > 0) mu(i) += -0.5 * h_ * lambda[(k - 1) * nz_ + i];
        if (k < N_) mu(i) += -0.5 * h_ * lambda[k * nz_ + i];
      }
      Eigen::MatrixXd Hn = Eigen::MatrixXd::Zero(nv_, nv_);
      for (int i = 0; i < n_ + 3; ++i) Hn.block(2, 2, nl, nl) += S * mu(i) * ev.H[static_cast<std::size_t>(i)];
      const double c = sigma * S * h_ * weight(k);
      Hn(n_ + 3, n_ + 3) += c * 2.0 * spec_.weights.alpha;
      Hn(n_ + 4, n_ + 4) += c * 2.0 * spec_.weights.omega;
      if (k < N_) Hn(nz_, nz_) += sigma * S * h_ * 2.0 * spec_.weights.u;
      double* out = val + k * per_node;
      int e = 0;
      for (int r = 0; r < nv_; ++r) {
        for (int cc = 0; cc <= r; ++cc) out[e++] = Hn(r, cc);
      }
      // d^2 / dS dv_j: the objective's and the constraints' gradients without the factor S.
      Eigen::VectorXd dS = ev.J.transpose() * mu;
      const double co = sigma * h_ * weight(k);
      dS(n_ + 3) += co * 2.0 * spec_.weights.alpha * v[n_ + 3];
      dS(n_ + 4) += co * 2.0 * spec_.weights.omega * v[n_ + 4];
      double dSS = 0.0;
      if (k < N_) {
        dS(nz_) += sigma * h_ * 2.0 * spec_.weights.u * v[nz_];
        // The steering chain of interval k: -hS omega_k - (hS)^2 u_k / 2 and -hS u_k.
        const double la = lambda[k * nz_ + n_ + 3], lw = lambda[k * nz_ + n_ + 4];
        dS(n_ + 4) += -h_ * la;
        dS(nz_) += -h_ * lw - h_ * h_ * S * la;
        dSS += -h_ * h_ * v[nz_] * la;
      }
      for (int j = 0; j < nv_; ++j) out[e++] = dS(j);
      val[(N_ + 1) * per_node] += dSS;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    result.status = status_name(status);
    result.solved = status == Ipopt::SUCCESS;
    result.cost = obj;
    result.length = x[n - 1];
    result.z.clear();
    result.u.clear();
    for (int k = 0; k <= N_; ++k) {
      result.z.emplace_back(Eigen::Map<const Eigen::VectorXd>(x + k * nv_, nz_));
      result.u.push_back(x[k * nv_ + nz_]);
    }
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    result.iterations = iter;
    return true;
  }

  static std::string status_name(Ipopt::SolverReturn s) {
    switch (s) {
      case Ipopt::SUCCESS: return "SUCCESS";
      case Ipopt::MAXITER_EXCEEDED: return "MAXITER_EXCEEDED";
      case Ipopt::CPUTIME_EXCEEDED: return "CPUTIME_EXCEEDED";
      case Ipopt::STOP_AT_TINY_STEP: return "STOP_AT_TINY_STEP";
      case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "STOP_AT_ACCEPTABLE_POINT";
      case Ipopt::LOCAL_INFEASIBILITY: return "LOCAL_INFEASIBILITY";
      case Ipopt::USER_REQUESTED_STOP: return "USER_REQUESTED_STOP";
      case Ipopt::FEASIBLE_POINT_FOUND: return "FEASIBLE_POINT_FOUND";
      case Ipopt::DIVERGING_ITERATES: return "DIVERGING_ITERATES";
      case Ipopt::RESTORATION_FAILURE: return "RESTORATION_FAILURE";
      case Ipopt::ERROR_IN_STEP_COMPUTATION: return "ERROR_IN_STEP_COMPUTATION";
      case Ipopt::INVALID_NUMBER_DETECTED: return "INVALID_NUMBER_DETECTED";
      case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM: return "TOO_FEW_DEGREES_OF_FREEDOM";
      case Ipopt::INVALID_OPTION: return "INVALID_OPTION";
      case Ipopt::OUT_OF_MEMORY: return "OUT_OF_MEMORY";
      case Ipopt::INTERNAL_ERROR: return "INTERNAL_ERROR";
      default: return "UNKNOWN_ERROR";
    }
  }

 private:
  double initial_length() const {
    double length = 0.0;
    if (free_end_) {
      length = 15.0 + 3.0 * std::abs(z1_(2) - z0_(2)) / vehicle_.max_curvature();
    } else {
      length = std::max(1.0, 1.1 * std::hypot(z1_(0) - z0_(0), z1_(1) - z0_(1)));
    }
    return std::min(length, spec_.max_length);
  }
  double weight(int k) const { return (k == 0 || k == N_) ? 0.5 : 1.0; }
  // The integrand at node k: the state part by the trapezoidal rule, u^2 on interval k (the
  // quadrature weight of u_k is h, none for the unused u_N).
  double running_cost(const double* v) const {
    const double a = v[n_ + 3], w = v[n_ + 4];
    return 1.0 + spec_.weights.alpha * a * a + spec_.weights.omega * w * w;
  }
  double control_cost(const double* v) const { return spec_.weights.u * v[nz_] * v[nz_]; }
  double alpha_max() const { return spec_.max_steering_angle > 0 ? spec_.max_steering_angle : vehicle_.truck.max_steering_angle; }
  double omega_max() const { return spec_.max_steering_rate > 0 ? spec_.max_steering_rate : vehicle_.truck.max_steering_rate; }

  const VehicleGeometry& vehicle_;
  const LatticeSpec& spec_;
  Eigen::VectorXd z0_, z1_;
  bool free_end_;
  const OcpResult* guess_;
  int n_ = 0, nz_ = 0, nv_ = 0, N_ = 0;
  double h_ = 0.0;
};

}  // namespace

Eigen::VectorXd primitive_rates(const VehicleGeometry& vehicle, int direction, const Eigen::VectorXd& z, double u) {
  const Eigen::Index n = static_cast<Eigen::Index>(vehicle.num_trailers());
  const double kappa = std::tan(z(n + 3)) / vehicle.truck.wheelbase;  // (2.12)
  const Eigen::VectorXd x = z.head(n + 3);
  Eigen::VectorXd dz(n + 5);
  dz.head(n + 3) = n_trailer_spatial(vehicle, x, direction, kappa);
  dz(n + 3) = z(n + 4);
  dz(n + 4) = u;
  return dz;
}

Eigen::VectorXd primitive_step(const VehicleGeometry& vehicle, int direction, const Eigen::VectorXd& z, double u, double h) {
  const Eigen::VectorXd k1 = primitive_rates(vehicle, direction, z, u);
  const Eigen::VectorXd k2 = primitive_rates(vehicle, direction, z + 0.5 * h * k1, u);
  const Eigen::VectorXd k3 = primitive_rates(vehicle, direction, z + 0.5 * h * k2, u);
  const Eigen::VectorXd k4 = primitive_rates(vehicle, direction, z + h * k3, u);
  return z + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
}

Eigen::VectorXd vertex_vector(const VehicleGeometry& vehicle, const LatticeSpec& spec, double x, double y,
                              double theta, int state) {
  const Eigen::Index n = static_cast<Eigen::Index>(vehicle.num_trailers());
  const double kappa = spec.vertex_curvatures.at(static_cast<std::size_t>(state));
  const auto eq = circular_equilibrium(vehicle, kappa);
  if (!eq) throw std::invalid_argument("vertex_vector: no circular equilibrium for the vertex curvature");
  std::vector<double> z{x, y, theta};
  z.insert(z.end(), eq->joints.begin(), eq->joints.end());
  z.push_back(std::atan(kappa * vehicle.truck.wheelbase));  // kappa = tan(alpha) / L1
  z.push_back(0.0);                                          // omega = 0 at a vertex
  return Eigen::Map<const Eigen::VectorXd>(z.data(), n + 5);
}

OcpResult solve_ocp(const VehicleGeometry& vehicle, const LatticeSpec& spec, const Eigen::VectorXd& z0,
                    const Eigen::VectorXd& z1, bool free_end_position, int print_level, const OcpResult* guess) {
  Ipopt::SmartPtr<PrimitiveNlp> nlp = new PrimitiveNlp(vehicle, spec, z0, z1, free_end_position, guess);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", print_level);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", 1e-9);
  app->Options()->SetIntegerValue("max_iter", 1000);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetStringValue("hessian_approximation", "exact");
  if (std::getenv("TRAILERCERT_DERIVATIVE_TEST")) app->Options()->SetStringValue("derivative_test", "second-order");
  if (app->Initialize() != Ipopt::Solve_Succeeded) throw std::runtime_error("Ipopt failed to initialize");
  app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  OcpResult r = nlp->result;
  if (r.status.empty()) r.status = "NOT_RUN";
  return r;
}

}  // namespace trailercert::lattice
