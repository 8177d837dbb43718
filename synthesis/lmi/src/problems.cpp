// The thesis's LMI problems for a polytopic LDI (4.11): analysis of a given gain (4.13),
// synthesis (4.14)/(4.48), the gain nearest a desired one (4.49)-(4.50), the largest decay rate
// and the best-conditioned Lyapunov matrix — each a Program, then checked again in double.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "trailercert/lmi.hpp"

namespace trailercert::lmi {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

struct Dims {
  Index n = 0, m = 0;
};

Dims check_vertices(const std::vector<Vertex>& vertices, const char* who) {
  const std::string where = std::string("lmi: ") + who + ": ";
  if (vertices.empty()) throw std::invalid_argument(where + "no vertices");
  const Dims d{vertices.front().A.rows(), vertices.front().B.cols()};
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vertex& v = vertices[i];
    if (v.A.rows() != d.n || v.A.cols() != d.n || v.B.rows() != d.n || v.B.cols() != d.m || d.n == 0) {
      std::ostringstream os;
      os << where << "vertex " << i << " has A " << v.A.rows() << "x" << v.A.cols() << " and B "
         << v.B.rows() << "x" << v.B.cols() << ", expected A " << d.n << "x" << d.n << " and B "
         << d.n << "x" << d.m;
      throw std::invalid_argument(os.str());
    }
    if (!v.A.allFinite() || !v.B.allFinite())
      throw std::invalid_argument(where + "vertex " + std::to_string(i) + " is not finite");
  }
  return d;
}

void check_epsilon(double epsilon, const char* who) {
  if (!std::isfinite(epsilon))
    throw std::invalid_argument(std::string("lmi: ") + who + ": decay rate is not finite");
}

// −(S A_iᵀ + Yᵀ B_iᵀ + A_i S + B_i Y + 2εS) ⪰ margin·I, i = 1..L  (4.14) = (4.48)
void add_synthesis_lmis(Program& prog, const std::vector<Vertex>& vertices, const AffineMatrix& S,
                        const AffineMatrix& Y, double epsilon, double margin) {
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const AffineMatrix X = vertices[i].A * S + vertices[i].B * Y;
    prog.add_psd(-(X + X.transpose() + (2.0 * epsilon) * S), margin,
                 "(4.14) vertex " + std::to_string(i));
  }
}

MatrixXd symmetrized_inverse(const MatrixXd& S) {
  const MatrixXd inv = S.ldlt().solve(MatrixXd::Identity(S.rows(), S.cols()));
  return 0.5 * (inv + inv.transpose());
}

// Fills the outcome of a solve; K and P (when the solver produced them) are checked in double.
void finish(Design& d, const Solution& sol, const std::vector<Vertex>& vertices, double epsilon,
            const std::string& what) {
  d.status = sol.status;
  d.info = sol.info;
  d.decay_rate = epsilon;
  if (sol.ok()) {
    d.objective = sol.objective;
    d.vertex_margins = vertex_margins(vertices, d.K, d.P, epsilon);
    const bool positive = std::all_of(d.vertex_margins.begin(), d.vertex_margins.end(),
                                      [](double v) { return v > 0.0; });
    d.feasible = positive && d.P.allFinite() && d.K.allFinite();
    if (!d.feasible) {
      d.message = what + ": the solver reported " + sdp::to_string(sol.status) +
                  " but K and P fail the vertex inequalities in double (smallest margin " +
                  std::to_string(*std::min_element(d.vertex_margins.begin(), d.vertex_margins.end())) + ")";
    }
  } else if (sol.status == sdp::Status::primal_infeasible) {
    d.message = what + " is infeasible; " + sol.message;  // names the certificate and its blocks
  } else {
    d.message = what + ": the SDP solver stopped with status " + sdp::to_string(sol.status) + " — " +
                sol.message;
  }
}

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

std::string at_epsilon(const char* what, double epsilon) {
  return std::string(what) + " at decay rate " + number(epsilon);
}

// The synthesis-form problems share S ⪰ I, Y and (4.48); `extra` adds the objective's part.
template <typename Extra>
Design solve_synthesis(const std::vector<Vertex>& vertices, double epsilon, const Options& options,
                       const char* what, Extra&& extra) {
  const Dims dims = check_vertices(vertices, what);
  check_epsilon(epsilon, what);
  Program prog;
  const MatrixVariable S = prog.symmetric(dims.n, "S");
  const MatrixVariable Y = prog.full(dims.m, dims.n, "Y");
  prog.add_psd(S, 1.0, "S >= I");  // fixes the scale of the homogeneous (4.14)
  add_synthesis_lmis(prog, vertices, S, Y, epsilon, options.margin);
  extra(prog, S, Y, dims);
  const Solution sol = prog.solve(options.sdp);
  Design d;
  if (sol.ok()) {
    d.S = sol.value(S);
    d.S = 0.5 * (d.S + d.S.transpose());
    d.Y = sol.value(Y);
    d.P = symmetrized_inverse(d.S);
    d.K = d.Y * d.P;  // Y S⁻¹
  }
  finish(d, sol, vertices, epsilon, at_epsilon(what, epsilon));
  return d;
}

}  // namespace

std::vector<double> vertex_margins(const std::vector<Vertex>& vertices, const MatrixXd& K,
                                   const MatrixXd& P, double epsilon) {
  const Dims d = check_vertices(vertices, "vertex_margins");
  if (K.rows() != d.m || K.cols() != d.n || P.rows() != d.n || P.cols() != d.n)
    throw std::invalid_argument("lmi: vertex_margins: K is " + std::to_string(K.rows()) + "x" +
                                std::to_string(K.cols()) + " and P " + std::to_string(P.rows()) +
                                "x" + std::to_string(P.cols()) + " for n = " + std::to_string(d.n) +
                                ", m = " + std::to_string(d.m));
  std::vector<double> out;
  out.reserve(vertices.size());
  for (const Vertex& v : vertices) {
    const MatrixXd Acl = v.A + v.B * K;
    const MatrixXd X = P * Acl;
    const MatrixXd G = -(X + X.transpose() + 2.0 * epsilon * P);  // (4.13)
    out.push_back(Eigen::SelfAdjointEigenSolver<MatrixXd>(0.5 * (G + G.transpose()),
                                                          Eigen::EigenvaluesOnly)
                      .eigenvalues()(0));
  }
  return out;
}

Design analyze(const std::vector<Vertex>& vertices, const MatrixXd& K, double epsilon,
               const Options& options) {
  const Dims dims = check_vertices(vertices, "analyze");
  check_epsilon(epsilon, "analyze");
  if (K.rows() != dims.m || K.cols() != dims.n)
    throw std::invalid_argument("lmi: analyze: K is " + std::to_string(K.rows()) + "x" +
                                std::to_string(K.cols()) + ", expected " + std::to_string(dims.m) +
                                "x" + std::to_string(dims.n));
  Program prog;
  const MatrixVariable P = prog.symmetric(dims.n, "P");
  const MatrixVariable t = prog.scalar("t");
  prog.add_psd(P, 1.0, "P >= I");
  prog.add_psd(t * MatrixXd::Identity(dims.n, dims.n) - P, 0.0, "P <= t I");
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const AffineMatrix X = P * (vertices[i].A + vertices[i].B * K);
    prog.add_psd(-(X + X.transpose() + (2.0 * epsilon) * P), options.margin,
                 "(4.13) vertex " + std::to_string(i));
  }
  prog.minimize(t);
  const Solution sol = prog.solve(options.sdp);
  Design d;
  d.K = K;
  if (sol.ok()) {
    d.P = sol.value(P);
    d.P = 0.5 * (d.P + d.P.transpose());
  }
  finish(d, sol, vertices, epsilon, at_epsilon("analyze (4.13)", epsilon));
  return d;
}

Design synthesize(const std::vector<Vertex>& vertices, double epsilon, const Options& options) {
  return solve_synthesis(vertices, epsilon, options, "synthesize (4.14)",
                         [](Program&, const AffineMatrix&, const AffineMatrix&, Dims) {});
}

Design synthesize_near_gain(const std::vector<Vertex>& vertices, const MatrixXd& K_des,
                            double epsilon, const Options& options) {
  const Dims dims = check_vertices(vertices, "synthesize_near_gain");
  if (K_des.rows() != dims.m || K_des.cols() != dims.n)
    throw std::invalid_argument("lmi: synthesize_near_gain: K_des is " + std::to_string(K_des.rows()) +
                                "x" + std::to_string(K_des.cols()) + ", expected " +
                                std::to_string(dims.m) + "x" + std::to_string(dims.n));
  return solve_synthesis(
      vertices, epsilon, options, "synthesize_near_gain (4.49)-(4.50)",
      [&](Program& prog, const AffineMatrix& S, const AffineMatrix& Y, Dims d) {
        // ‖W‖₂ ≤ t  ⇔  [[t·I_m, W], [Wᵀ, t·I_n]] ⪰ 0 (Schur complement), W = Y − K_des S  (4.49)
        const MatrixVariable t = prog.scalar("t");
        const AffineMatrix W = Y - K_des * S;
        prog.add_psd(block({{t * MatrixXd::Identity(d.m, d.m), W},
                            {W.transpose(), t * MatrixXd::Identity(d.n, d.n)}}),
                     0.0, "||Y - K_des S|| <= t");
        prog.minimize(t);
      });
}

Design min_condition_number(const std::vector<Vertex>& vertices, double epsilon,
                            const Options& options) {
  return solve_synthesis(vertices, epsilon, options, "min_condition_number",
                         [](Program& prog, const AffineMatrix& S, const AffineMatrix&, Dims d) {
                           const MatrixVariable t = prog.scalar("t");
                           prog.add_psd(t * MatrixXd::Identity(d.n, d.n) - S, 0.0, "S <= t I");
                           prog.minimize(t);
                         });
}

Design max_decay_rate(const std::vector<Vertex>& vertices, const Options& options, double eps_lo,
                      double eps_hi, double tolerance) {
  check_vertices(vertices, "max_decay_rate");
  if (!(std::isfinite(eps_lo) && std::isfinite(eps_hi) && eps_lo <= eps_hi && tolerance > 0.0))
    throw std::invalid_argument("lmi: max_decay_rate: need finite eps_lo <= eps_hi and tolerance > 0");
  Design best = synthesize(vertices, eps_lo, options);
  if (!best.feasible) {
    best.message = "max_decay_rate: not feasible even at eps_lo = " + number(eps_lo) + ": " +
                   best.message;
    return best;
  }
  Design top = synthesize(vertices, eps_hi, options);
  if (top.feasible) {
    top.message = "max_decay_rate: feasible at the upper end eps_hi = " + number(eps_hi) +
                  "; the largest decay rate may be larger";
    return top;
  }
  // A solver failure that is not a certificate counts as infeasible: the answer is then a
  // lower bound, and the Design returned is always one that passed the double-precision check.
  double lo = eps_lo, hi = eps_hi;
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    Design d = synthesize(vertices, mid, options);
    if (d.feasible) {
      lo = mid;
      best = std::move(d);
    } else {
      hi = mid;
    }
  }
  best.decay_rate = lo;
  return best;
}

}  // namespace trailercert::lmi
