// trailercert::lq — CARE (4.21) by the matrix sign function of the Hamiltonian (4.22),
// refined by Newton–Kleinman; the LQ gain (4.20).  The header documents use and checks.
#include "trailercert/lq.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <sstream>

namespace trailercert::lq {
namespace {

using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Complex = std::complex<double>;

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string num(Complex z) {
  if (z.imag() == 0) return num(z.real());
  return num(z.real()) + (z.imag() < 0 ? "-" : "+") + num(std::abs(z.imag())) + "i";
}

std::string shape(const MatrixXd& M) { return std::to_string(M.rows()) + "x" + std::to_string(M.cols()); }

MatrixXd symmetric_part(const MatrixXd& M) { return 0.5 * (M + M.transpose()); }

// The first eigenvalue λ of A, not safely in the open left half plane, at which
// rank [A − λI, B] < n (PBH), or none.  Detectability is the same test on (Aᵀ, Cᵀ).
std::optional<Complex> unreachable_mode(const MatrixXd& A, const MatrixXd& B, double tol) {
  const Index n = A.rows();
  Eigen::EigenSolver<MatrixXd> eigen(A, false);
  if (eigen.info() != Eigen::Success) throw LqError(Failure::numerical, "the eigenvalues of A did not converge");
  // Eigenvalues of a Jordan block are computed only to ~√ε, so a true 0 may come out slightly
  // negative; testing a few extra stable modes is harmless, missing an unstable one is not.
  const double margin = std::sqrt(tol) * std::max(1.0, A.norm());
  MatrixXcd M(n, n + B.cols());
  M.rightCols(B.cols()) = B.cast<Complex>();
  for (Index i = 0; i < n; ++i) {
    const Complex lambda = eigen.eigenvalues()(i);
    if (lambda.real() < -margin) continue;
    M.leftCols(n) = A.cast<Complex>() - lambda * MatrixXcd::Identity(n, n);
    // n singular values (M is n x (n+m)); min/max rather than indexing, which GCC 12 flags
    // as a potential null dereference of the vector's storage.
    const Eigen::VectorXd sv = Eigen::JacobiSVD<MatrixXcd>(M).singularValues();
    if (sv.minCoeff() <= tol * sv.maxCoeff()) return lambda;
  }
  return std::nullopt;
}

void require_pair(const MatrixXd& A, const MatrixXd& B, const char* what) {
  if (A.rows() == 0 || A.rows() != A.cols() || B.rows() != A.rows())
    throw LqError(Failure::bad_dimensions, std::string(what) + ": A is " + shape(A) + ", the other matrix is " +
                                               shape(B) + "; A must be square and non-empty, with as many rows as B");
}

double care_residual(const MatrixXd& A, const MatrixXd& G, const MatrixXd& Q, const MatrixXd& P) {
  const MatrixXd linear = A.transpose() * P + P * A;
  const MatrixXd quadratic = P * G * P;
  const double scale = std::max(1.0, Q.norm() + linear.norm() + quadratic.norm());
  return (linear - quadratic + Q).norm() / scale;
}

// sign(H) by the scaled Newton iteration; the scaling makes the early steps contract every
// eigenvalue towards ±1 at once instead of halving large ones one step at a time.
MatrixXd matrix_sign(const MatrixXd& H, int* iterations) {
  const double N = static_cast<double>(H.rows());
  MatrixXd Z = H;
  bool scale = true;
  bool last = false;
  for (int k = 1; k <= 100; ++k) {
    const Eigen::PartialPivLU<MatrixXd> lu(Z);
    const double c = scale ? std::exp(-lu.matrixLU().diagonal().array().abs().log().sum() / N) : 1.0;
    MatrixXd next = 0.5 * (c * Z + lu.inverse() / c);
    if (!next.allFinite()) throw LqError(Failure::numerical, "the sign-function iteration on H became singular");
    const double change = (next - Z).norm();
    Z = std::move(next);
    *iterations = k;
    if (last) return Z;
    // Near convergence c ≈ 1 and unscaled steps converge quadratically.
    if (change <= 1e-2 * Z.norm()) scale = false;
    // Quadratic convergence: one more step after 1e-8 reaches rounding level.
    if (change <= 1e-8 * Z.norm()) last = true;
  }
  throw LqError(Failure::numerical, "the sign-function iteration on H did not converge in 100 steps "
                                    "(eigenvalues of H close to the imaginary axis?)");
}

}  // namespace

bool Options::IsValid(std::string* reason) const {
  auto fail = [&](const std::string& why) {
    if (reason) *reason = why;
    return false;
  };
  if (!(residual_tolerance > 0 && residual_tolerance < 1))
    return fail("residual_tolerance = " + num(residual_tolerance) + " must be in (0, 1)");
  if (max_newton_steps < 0) return fail("max_newton_steps = " + std::to_string(max_newton_steps) + " must be >= 0");
  if (!(rank_tolerance > 0 && rank_tolerance < 1))
    return fail("rank_tolerance = " + num(rank_tolerance) + " must be in (0, 1)");
  return true;
}

std::string to_string(Failure failure) {
  switch (failure) {
    case Failure::bad_dimensions: return "bad-dimensions";
    case Failure::non_finite_input: return "non-finite-input";
    case Failure::r_not_positive_definite: return "r-not-positive-definite";
    case Failure::q_not_positive_semidefinite: return "q-not-positive-semidefinite";
    case Failure::not_stabilizable: return "not-stabilizable";
    case Failure::not_detectable: return "not-detectable";
    case Failure::hamiltonian_has_imaginary_eigenvalues: return "hamiltonian-has-imaginary-eigenvalues";
    case Failure::numerical: return "numerical";
  }
  return "unknown";
}

LqError::LqError(Failure failure, const std::string& message) : std::runtime_error(message), failure_(failure) {}

std::string CareSolution::FullReport() const {
  std::ostringstream s;
  s.precision(10);
  const Eigen::IOFormat fmt(Eigen::FullPrecision, 0, ", ", "\n", "    [", "]");
  s << "CARE (4.21): n = " << P.rows() << ", m = " << K.rows() << "\n"
    << "  relative residual " << residual << " (sign function " << sign_function_residual << ", "
    << sign_iterations << " sign iterations, " << newton_steps << " Newton-Kleinman steps)\n"
    << "  closed-loop eigenvalues of A + BK:";
  for (Index i = 0; i < closed_loop_eigenvalues.size(); ++i) s << " " << num(closed_loop_eigenvalues(i));
  s << "\n  K = -R^-1 B' P (4.20), u = K x:\n" << K.format(fmt) << "\n  P:\n" << P.format(fmt) << "\n";
  return s.str();
}

bool is_stabilizable(const MatrixXd& A, const MatrixXd& B, double tol) {
  require_pair(A, B, "is_stabilizable");
  return !unreachable_mode(A, B, tol).has_value();
}

bool is_detectable(const MatrixXd& A, const MatrixXd& C, double tol) {
  require_pair(A, C.transpose(), "is_detectable");
  return !unreachable_mode(A.transpose(), C.transpose(), tol).has_value();
}

MatrixXd solve_lyapunov(const MatrixXd& A, const MatrixXd& Q) {
  const Index n = A.rows();
  if (n == 0 || A.cols() != n || Q.rows() != n || Q.cols() != n)
    throw LqError(Failure::bad_dimensions, "solve_lyapunov: A is " + shape(A) + " and Q is " + shape(Q) +
                                               "; both must be square, non-empty and of the same size");
  // A = U T Uᴴ and Aᵀ = Aᴴ = U Tᴴ Uᴴ, so Y = Uᴴ X U solves Tᴴ Y + Y T = −Uᴴ Q U, which is
  // triangular column by column: (Tᴴ + T_jj I) y_j = −c_j − Σ_{k<j} T_kj y_k.
  const Eigen::ComplexSchur<MatrixXd> schur(A);
  if (schur.info() != Eigen::Success) throw LqError(Failure::numerical, "solve_lyapunov: Schur form of A failed");
  const MatrixXcd& U = schur.matrixU();
  const MatrixXcd& T = schur.matrixT();
  const MatrixXcd C = U.adjoint() * Q.cast<Complex>() * U;
  const double tiny = 1e2 * std::numeric_limits<double>::epsilon() * std::max(1.0, T.norm());
  MatrixXcd Y(n, n);
  for (Index j = 0; j < n; ++j) {
    MatrixXcd M = T.adjoint();
    M.diagonal().array() += T(j, j);
    if (M.diagonal().cwiseAbs().minCoeff() <= tiny)  // conj(λ_d) + λ_j = 0 for some d
      throw LqError(Failure::numerical, "solve_lyapunov: A and -A' share the eigenvalue " + num(T(j, j)) +
                                            " (no unique solution)");
    Eigen::VectorXcd rhs = -C.col(j);
    if (j > 0) rhs -= Y.leftCols(j) * T.col(j).head(j);
    Y.col(j) = M.triangularView<Eigen::Lower>().solve(rhs);
  }
  return (U * Y * U.adjoint()).real();
}

CareSolution solve_care(const MatrixXd& A, const MatrixXd& B, const MatrixXd& Q, const MatrixXd& R,
                        const Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("invalid LQ options: " + why);
  const Index n = A.rows();
  const Index m = B.cols();
  if (n == 0 || m == 0 || A.cols() != n || B.rows() != n || Q.rows() != n || Q.cols() != n || R.rows() != m ||
      R.cols() != m)
    throw LqError(Failure::bad_dimensions, "A is " + shape(A) + ", B " + shape(B) + ", Q " + shape(Q) + ", R " +
                                               shape(R) + "; need A n x n, B n x m, Q n x n, R m x m with n, m >= 1");
  if (!A.allFinite() || !B.allFinite() || !Q.allFinite() || !R.allFinite())
    throw LqError(Failure::non_finite_input, "A, B, Q or R has a NaN or infinite entry");
  const double tol = options.rank_tolerance;

  if ((R - R.transpose()).norm() > tol * R.norm())
    throw LqError(Failure::r_not_positive_definite, "R is not symmetric: ||R - R'||_F = " +
                                                        num((R - R.transpose()).norm()));
  const MatrixXd Rs = symmetric_part(R);
  const Eigen::LLT<MatrixXd> llt(Rs);
  if (llt.info() != Eigen::Success)
    throw LqError(Failure::r_not_positive_definite,
                  "R is not positive definite: Cholesky failed (smallest eigenvalue " +
                      num(Eigen::SelfAdjointEigenSolver<MatrixXd>(Rs, Eigen::EigenvaluesOnly).eigenvalues()(0)) + ")");

  if ((Q - Q.transpose()).norm() > tol * Q.norm())
    throw LqError(Failure::q_not_positive_semidefinite, "Q is not symmetric: ||Q - Q'||_F = " +
                                                            num((Q - Q.transpose()).norm()));
  const MatrixXd Qs = symmetric_part(Q);
  const Eigen::SelfAdjointEigenSolver<MatrixXd> qeig(Qs);
  if (qeig.eigenvalues()(0) < -tol * Qs.norm())
    throw LqError(Failure::q_not_positive_semidefinite, "Q is not positive semidefinite: eigenvalue " +
                                                            num(qeig.eigenvalues()(0)) + " < 0");

  if (const auto mode = unreachable_mode(A, B, tol))
    throw LqError(Failure::not_stabilizable, "(A, B) is not stabilizable: the mode at eigenvalue " + num(*mode) +
                                                 " (Re >= 0) is not reachable");
  const MatrixXd Qhalf = qeig.eigenvectors() * qeig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
                         qeig.eigenvectors().transpose();
  if (const auto mode = unreachable_mode(A.transpose(), Qhalf, tol))
    throw LqError(Failure::not_detectable, "(A, Q^1/2) is not detectable: the mode at eigenvalue " + num(*mode) +
                                               " (Re >= 0) is not observable through Q");

  // H (4.22) with G = B R⁻¹ Bᵀ.  Stabilizable + detectable rules out imaginary eigenvalues in
  // exact arithmetic; this catches the cases that are so only up to rounding.
  const MatrixXd G = symmetric_part(B * llt.solve(B.transpose()));
  MatrixXd H(2 * n, 2 * n);
  H << A, -G, -Qs, -A.transpose();
  const Eigen::EigenSolver<MatrixXd> heig(H, false);
  if (heig.info() != Eigen::Success) throw LqError(Failure::numerical, "the eigenvalues of H did not converge");
  Index closest = 0;
  heig.eigenvalues().real().cwiseAbs().minCoeff(&closest);
  if (std::abs(heig.eigenvalues()(closest).real()) <= tol * std::max(1.0, H.norm()))
    throw LqError(Failure::hamiltonian_has_imaginary_eigenvalues,
                  "the Hamiltonian (4.22) has the eigenvalue " + num(heig.eigenvalues()(closest)) +
                      " on the imaginary axis (up to rank_tolerance): no stabilizing solution");

  CareSolution sol;
  // span [I; P] is the stable invariant subspace, where sign(H) = −I: (S + I)[I; P] = 0, i.e.
  // [S12; S22 + I] P = −[S11 + I; S21], overdetermined and consistent, solved in least squares.
  const MatrixXd S = matrix_sign(H, &sol.sign_iterations);
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd lhs(2 * n, n), rhs(2 * n, n);
  lhs << S.topRightCorner(n, n), S.bottomRightCorner(n, n) + I;
  rhs << -(S.topLeftCorner(n, n) + I), -S.bottomLeftCorner(n, n);
  MatrixXd P = symmetric_part(lhs.colPivHouseholderQr().solve(rhs));
  double residual = care_residual(A, G, Qs, P);
  sol.sign_function_residual = residual;

  // Newton–Kleinman in defect-correction form: with A_k = A − G P the Kleinman step
  // A_kᵀ P⁺ + P⁺ A_k + Q + P G P = 0 equals P⁺ = P + Δ, A_kᵀ Δ + Δ A_k + Res(P) = 0; solving for
  // the small Δ keeps the rounding error relative to Δ, not to P.
  for (int k = 0; k < options.max_newton_steps && residual > 0; ++k) {
    MatrixXd next;
    try {
      const MatrixXd res = A.transpose() * P + P * A - P * G * P + Qs;
      next = symmetric_part(P + solve_lyapunov(A - G * P, symmetric_part(res)));
    } catch (const LqError&) {
      break;  // the current gain is not a valid Newton point; keep the last accepted P
    }
    const double r = care_residual(A, G, Qs, next);
    if (!(r < residual)) break;
    P = std::move(next);
    residual = r;
    ++sol.newton_steps;
  }
  if (!(residual <= options.residual_tolerance))
    throw LqError(Failure::numerical, "relative residual " + num(residual) + " of (4.21) exceeds residual_tolerance " +
                                          num(options.residual_tolerance));

  sol.P = P;
  sol.residual = residual;
  sol.K = -llt.solve(B.transpose() * P);  // (4.20)
  const double pmin = Eigen::SelfAdjointEigenSolver<MatrixXd>(P, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (pmin < -tol * std::max(1.0, P.norm()))
    throw LqError(Failure::numerical, "P is not positive semidefinite: eigenvalue " + num(pmin));
  const Eigen::EigenSolver<MatrixXd> cl(A + B * sol.K, false);
  if (cl.info() != Eigen::Success) throw LqError(Failure::numerical, "the eigenvalues of A + BK did not converge");
  sol.closed_loop_eigenvalues = cl.eigenvalues();
  Index worst = 0;
  if (sol.closed_loop_eigenvalues.real().maxCoeff(&worst) >= 0)
    throw LqError(Failure::numerical, "the closed loop A + BK is not Hurwitz: eigenvalue " +
                                          num(sol.closed_loop_eigenvalues(worst)));
  return sol;
}

}  // namespace trailercert::lq
