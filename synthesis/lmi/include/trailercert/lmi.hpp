// trailercert::lmi — matrix variables, affine matrix expressions and linear matrix inequalities
// compiled to trailercert::sdp's standard form, and the thesis's Lyapunov / state-feedback
// synthesis problems for a polytopic LDI (4.11)-(4.14), (4.48)-(4.50).
//
//   Program prog;
//   MatrixVariable S = prog.symmetric(2, "S");
//   MatrixVariable Y = prog.full(1, 2, "Y");
//   prog.add_psd(S, 1.0, "S >= I");                       // S − 1·I ⪰ 0
//   prog.add_psd(-(S * A.transpose() + Y.transpose() * B.transpose() + A * S + B * Y),
//                1e-7, "(4.14)");                          // margin > 0: the strict inequality
//   Solution sol = prog.solve();                           // sdp::Settings{} by default
//   if (sol.ok()) { Eigen::MatrixXd K = sol.value(Y) * sol.value(S).inverse(); }
//
// An expression is G(x) = G₀ + Σₖ xₖ Gₖ over the program's scalars xₖ (0-based here; the
// compiled sdp::Problem numbers them 1..m).  add_psd(G, margin) means G(x) − margin·I ⪰ 0 and
// becomes one PSD block with Fₖ = Gₖ, F₀ = −(G₀ − margin·I).  Products with constants and
// block assembly are exact on the coefficients; a 1×1 factor multiplies like a scalar (t * I).
// Coefficients are stored dense: the project's LMIs are small blocks (n ≤ 10) repeated over
// many LDI vertices, where dense Eigen kernels beat sparse bookkeeping.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "trailercert/sdp.hpp"

namespace trailercert::lmi {

// ------------------------------------------------------------------------- modeling layer

struct Term {
  int index = 0;                // scalar decision variable, 0-based
  Eigen::MatrixXd coefficient;  // same shape as the expression
};

class AffineMatrix {
 public:
  AffineMatrix() = default;                           // 0×0
  AffineMatrix(Eigen::Index rows, Eigen::Index cols);  // the zero expression
  template <typename Derived>
  AffineMatrix(const Eigen::MatrixBase<Derived>& constant)  // NOLINT: a constant is affine
      : constant_(constant) {}

  static AffineMatrix zero(Eigen::Index rows, Eigen::Index cols) { return {rows, cols}; }
  static AffineMatrix identity(Eigen::Index n);
  static AffineMatrix constant(const Eigen::MatrixXd& value) { return AffineMatrix(value); }

  Eigen::Index rows() const { return constant_.rows(); }
  Eigen::Index cols() const { return constant_.cols(); }
  const Eigen::MatrixXd& constant_part() const { return constant_; }
  const std::vector<Term>& terms() const { return terms_; }  // sorted by index, no duplicates

  // Adds x_index · coefficient (merged with an existing term of the same index).
  void add_term(int index, const Eigen::MatrixXd& coefficient);

  Eigen::MatrixXd evaluate(const Eigen::VectorXd& x) const;  // throws if x is too short
  AffineMatrix transpose() const;
  // ‖M − Mᵀ‖max ≤ tol·max(1, ‖M‖max) for the constant and every coefficient.
  bool is_symmetric(double relative_tolerance = 1e-12) const;
  std::string shape() const;  // "3x4"

  AffineMatrix& operator+=(const AffineMatrix& other);
  AffineMatrix& operator-=(const AffineMatrix& other);
  AffineMatrix& operator*=(double factor);

 private:
  Eigen::MatrixXd& slot(int index);  // the coefficient of index, created as zeros
  Eigen::MatrixXd constant_;
  std::vector<Term> terms_;
};

// Dimension mismatches throw std::invalid_argument naming both shapes.
AffineMatrix operator+(const AffineMatrix& a, const AffineMatrix& b);
AffineMatrix operator-(const AffineMatrix& a, const AffineMatrix& b);
AffineMatrix operator-(const AffineMatrix& a);
AffineMatrix operator*(double factor, const AffineMatrix& a);
AffineMatrix operator*(const AffineMatrix& a, double factor);
AffineMatrix left_multiply(const Eigen::MatrixXd& left, const AffineMatrix& a);    // M·G(x)
AffineMatrix right_multiply(const AffineMatrix& a, const Eigen::MatrixXd& right);  // G(x)·M
// Templates so that a constant × constant product stays Eigen's (no ambiguity with the
// implicit constant → AffineMatrix conversion).
template <typename Derived>
AffineMatrix operator*(const Eigen::MatrixBase<Derived>& left, const AffineMatrix& a) {
  return left_multiply(left, a);
}
template <typename Derived>
AffineMatrix operator*(const AffineMatrix& a, const Eigen::MatrixBase<Derived>& right) {
  return right_multiply(a, right);
}
AffineMatrix transpose(const AffineMatrix& a);

// Block assembly: every block row has one height, every block column one width.
//   block({{X, Y}, {Y.transpose(), Z}})
AffineMatrix block(const std::vector<std::vector<AffineMatrix>>& blocks);
AffineMatrix vstack(const std::vector<AffineMatrix>& parts);
AffineMatrix hstack(const std::vector<AffineMatrix>& parts);

// A matrix of decision variables; it is the expression Σ xₖ Eₖ, so it enters arithmetic directly.
class MatrixVariable : public AffineMatrix {
 public:
  MatrixVariable() = default;
  const std::string& name() const { return name_; }
  bool symmetric() const { return symmetric_; }
  int first_index() const { return first_; }  // its scalars are first_index()..+count()-1
  int count() const { return count_; }

 private:
  friend class Program;
  std::string name_;
  bool symmetric_ = false;
  int first_ = 0;
  int count_ = 0;
};

struct Constraint {
  std::string name;
  AffineMatrix expression;  // square, symmetric
  double margin = 0.0;      // expression − margin·I ⪰ 0; margin > 0 states a strict inequality
};

struct Solution {
  sdp::Status status = sdp::Status::numerical_error;
  sdp::Info info;
  Eigen::VectorXd x;   // the scalars (0-based), as the solver left them
  double objective = 0.0;  // with the objective's constant; NaN unless ok()
  // λ_min(expression(x)) − margin per constraint, by Eigen (empty without an x)
  std::vector<double> constraint_min_eigenvalues;
  std::string message;  // the solver's reason in words; for infeasibility, where Y's weight is

  bool ok() const {
    return status == sdp::Status::solved || status == sdp::Status::solved_inaccurate;
  }
  Eigen::MatrixXd value(const AffineMatrix& expression) const { return expression.evaluate(x); }
  double scalar_value(const AffineMatrix& expression) const;  // a 1×1 expression
};

class Program {
 public:
  // Scalars of S(i,j), i ≤ j, row by row of the upper triangle: n(n+1)/2 of them.
  MatrixVariable symmetric(Eigen::Index n, const std::string& name);
  MatrixVariable full(Eigen::Index rows, Eigen::Index cols, const std::string& name);  // column-major
  MatrixVariable scalar(const std::string& name);

  // expression − margin·I ⪰ 0.  Throws unless square, symmetric (to 1e-12 relative), margin ≥ 0
  // and finite, and every variable belongs to this program.  Returns the constraint's index.
  int add_psd(const AffineMatrix& expression, double margin = 0.0, std::string name = {});
  void minimize(const AffineMatrix& objective);  // 1×1; the default 0 is a feasibility problem

  int num_variables() const { return static_cast<int>(names_.size()); }
  const std::string& variable_name(int index) const { return names_.at(static_cast<std::size_t>(index)); }
  const std::vector<Constraint>& constraints() const { return constraints_; }
  const AffineMatrix& objective() const { return objective_; }

  // One PSD block per constraint, in order, entries written straight from the coefficients.
  sdp::Problem compile() const;
  Solution solve(const sdp::Settings& settings = {}) const;

 private:
  int new_scalar(std::string name);
  std::vector<std::string> names_;
  std::vector<Constraint> constraints_;
  AffineMatrix objective_ = AffineMatrix::zero(1, 1);
};

// -------------------------------------------------------------- problems from the thesis

// One vertex [A_i, B_i] of the polytope (4.11): A_i n×n, B_i n×m.
struct Vertex {
  Eigen::MatrixXd A;
  Eigen::MatrixXd B;
};

struct Options {
  // Strict inequalities are stated as ⪰ margin·I, relative to the scale fixed by S ⪰ I or P ⪰ I.
  double margin = 1e-7;
  sdp::Settings sdp;
};

struct Design {
  sdp::Status status = sdp::Status::numerical_error;
  bool feasible = false;  // the solver accepted it and every vertex margin is positive
  Eigen::MatrixXd K;      // u = K x
  Eigen::MatrixXd P;      // V(x) = xᵀ P x, symmetric
  Eigen::MatrixXd S, Y;   // synthesis variables, P = S⁻¹, K = Y S⁻¹ (empty for analyze)
  double decay_rate = 0.0;  // ε
  double objective = 0.0;   // the problem's optimal value (0 for feasibility problems)
  // λ_min(−(A_cl,iᵀP + P A_cl,i + 2εP)), A_cl,i = A_i + B_i K, per vertex, in double
  std::vector<double> vertex_margins;
  sdp::Info info;
  std::string message;  // why not feasible, in words (empty when feasible, but see max_decay_rate)
};

// (4.13) for a given K: P ⪰ I, −((A_i + B_iK)ᵀP + P(A_i + B_iK) + 2εP) ⪰ margin·I for all i,
// minimizing t with P ⪯ t·I (the smallest condition number, so the answer is well defined).
Design analyze(const std::vector<Vertex>& vertices, const Eigen::MatrixXd& K, double epsilon,
               const Options& options = {});

// (4.14) feasibility: S ⪰ I, −(SA_iᵀ + YᵀB_iᵀ + A_iS + B_iY + 2εS) ⪰ margin·I; K = YS⁻¹, P = S⁻¹.
Design synthesize(const std::vector<Vertex>& vertices, double epsilon, const Options& options = {});

// (4.49)-(4.50): minimize ‖Y − K_des S‖₂ subject to (4.48) and S ⪰ I, the norm by
// [[t·I_m, Y − K_des S], [(Y − K_des S)ᵀ, t·I_n]] ⪰ 0, minimize t.  Objective 0 means K = K_des.
Design synthesize_near_gain(const std::vector<Vertex>& vertices, const Eigen::MatrixXd& K_des,
                            double epsilon, const Options& options = {});

// The largest ε in [eps_lo, eps_hi] for which (4.14) is feasible, by bisection to `tolerance`
// (a generalized eigenvalue problem); the Design at the largest feasible ε found, decay_rate set.
// Infeasible at eps_lo: feasible = false.  Feasible at eps_hi: returned with a message saying so.
Design max_decay_rate(const std::vector<Vertex>& vertices, const Options& options = {},
                      double eps_lo = 0.0, double eps_hi = 10.0, double tolerance = 1e-4);

// minimize t subject to I ⪯ S ⪯ t·I and (4.48): t bounds the condition number of P = S⁻¹.
// Y is not in the objective, so where high gain helps (matched uncertainty, as in example
// 4.3.3) the optimal face is unbounded in Y and K comes out very large; use
// synthesize_near_gain when the gain's size matters.
Design min_condition_number(const std::vector<Vertex>& vertices, double epsilon,
                            const Options& options = {});

// λ_min(−(A_cl,iᵀP + P A_cl,i + 2εP)) per vertex, in double (the check behind Design::feasible).
std::vector<double> vertex_margins(const std::vector<Vertex>& vertices, const Eigen::MatrixXd& K,
                                   const Eigen::MatrixXd& P, double epsilon);

}  // namespace trailercert::lmi
