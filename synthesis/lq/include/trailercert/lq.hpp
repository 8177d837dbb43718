// trailercert::lq — the continuous-time algebraic Riccati equation (CARE) and the LQ gain.
// Self-contained: Eigen only, nothing else of trailercert.
//
// For ẋ = A x + B u with cost ∫ xᵀQx + uᵀRu dt (Q ⪰ 0, R ≻ 0), solve_care returns the
// stabilizing solution P of
//   AᵀP + PA − PBR⁻¹BᵀP + Q = 0                                                    (4.21)
// and the gain
//   K = −R⁻¹BᵀP                                                                    (4.20)
// Sign convention: u = K x, so the closed loop is ẋ = (A + B K) x (K already carries the minus).
//
// Use:
//   trailercert::lq::Options options;                  // options.IsValid(&why) before use
//   trailercert::lq::CareSolution s = trailercert::lq::solve_care(A, B, Q, R, options);
//   u = s.K * x;   std::cout << s.FullReport();
//
// Method:
//   1. Checks: dimensions, finite entries, R symmetric and Cholesky-factorable (R ≻ 0), Q
//      symmetric with eigenvalues ≥ −rank_tolerance·‖Q‖, then the PBH tests: (A, B)
//      stabilizable and (A, Q^½) detectable.  Eigenvalues of A with
//      Re λ ≥ −√rank_tolerance·max(1, ‖A‖) are tested (eigenvalues of a defective A are only
//      accurate to about √ε, so a computed −1e-9 may be a true 0); rank [A − λI, B] is
//      deficient when σ_n ≤ rank_tolerance·σ_1.
//   2. The stable invariant subspace span [I; P] of the Hamiltonian
//        H = [A, −BR⁻¹Bᵀ; −Q, −Aᵀ]                                                 (4.22)
//      from its matrix sign function (Newton iteration Z ← (cZ + (cZ)⁻¹)/2 with determinant
//      scaling c = |det Z|^(−1/2n)); P solves (sign(H) + I)[I; P] = 0 in least squares.
//   3. Newton–Kleinman refinement: the closed-loop Lyapunov equation of the current gain,
//      in defect-correction form, while the residual decreases (at most max_newton_steps).
//   4. Final checks: relative residual ≤ residual_tolerance, P ⪰ 0, A + BK Hurwitz.
//
// Errors: every failure of solve_care is an LqError whose failure() says which check failed
// and whose what() says what and why, e.g. "(A, B) is not stabilizable: the mode at
// eigenvalue 0.25 (Re >= 0) is not reachable".  Invalid Options throw std::invalid_argument.
#pragma once

#include <stdexcept>
#include <string>

#include <Eigen/Dense>

namespace trailercert::lq {

struct Options {
  double residual_tolerance = 1e-9;  // relative residual (see CareSolution::residual) accepted
  int max_newton_steps = 20;         // Newton–Kleinman refinement steps (0: sign function only)
  double rank_tolerance = 1e-9;      // relative: PBH ranks, symmetry, Q ⪰ 0, imaginary axis

  // True when every field is in range; otherwise false and *reason names field, value, rule.
  bool IsValid(std::string* reason = nullptr) const;
};

enum class Failure {
  bad_dimensions,               // A not n×n, B not n×m, Q not n×n, R not m×m, or n, m = 0
  non_finite_input,             // NaN or ±inf in A, B, Q or R
  r_not_positive_definite,      // R not symmetric or Cholesky fails
  q_not_positive_semidefinite,  // Q not symmetric or has a negative eigenvalue
  not_stabilizable,             // an eigenvalue of A with Re λ ≥ 0 is not reachable by B
  not_detectable,               // an eigenvalue of A with Re λ ≥ 0 is not observable by Q^½
  hamiltonian_has_imaginary_eigenvalues,  // H (4.22) has |Re λ| ≤ rank_tolerance·‖H‖
  numerical,                    // residual too large, P not ⪰ 0, A + BK not Hurwitz, ...
};

std::string to_string(Failure failure);  // "bad-dimensions", "not-stabilizable", …

class LqError : public std::runtime_error {
 public:
  LqError(Failure failure, const std::string& message);
  Failure failure() const { return failure_; }

 private:
  Failure failure_;
};

struct CareSolution {
  Eigen::MatrixXd P;                          // symmetric, ⪰ 0, stabilizing solution of (4.21)
  Eigen::MatrixXd K;                          // −R⁻¹BᵀP (4.20), m×n, u = K x
  Eigen::VectorXcd closed_loop_eigenvalues;   // of A + B K, all with Re < 0
  // ‖AᵀP+PA−PBR⁻¹BᵀP+Q‖_F / max(1, ‖Q‖_F + ‖AᵀP+PA‖_F + ‖PBR⁻¹BᵀP‖_F)
  double residual = 0;
  double sign_function_residual = 0;  // the same residual before Newton–Kleinman
  int sign_iterations = 0;            // Newton steps of the matrix sign function
  int newton_steps = 0;               // accepted Newton–Kleinman refinement steps

  std::string FullReport() const;  // multi-line: sizes, residuals, steps, eigenvalues, K, P
};

CareSolution solve_care(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                        const Options& options = {});

// PBH: rank [A − λI, B] = n for every eigenvalue λ of A with Re λ ≥ −√tol·max(1, ‖A‖).
bool is_stabilizable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double tol = 1e-9);
// PBH on (A, C): rank [A − λI; C] = n for the same eigenvalues; use C = Q^½ for the CARE.
bool is_detectable(const Eigen::MatrixXd& A, const Eigen::MatrixXd& C, double tol = 1e-9);

// AᵀX + XA + Q = 0 (Bartels–Stewart on the complex Schur form of A).  Throws LqError:
// bad_dimensions, or numerical when A and −Aᵀ share an eigenvalue (no unique solution).
Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace trailercert::lq
