// The modeling layer: affine matrix expressions over scalar decision variables and their
// compilation to one PSD block per LMI of sdp's standard form.
#include "trailercert/lmi.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace trailercert::lmi {
namespace {

using Eigen::Index;
using Eigen::MatrixXd;

std::string shape_of(Index rows, Index cols) {
  return std::to_string(rows) + "x" + std::to_string(cols);
}

[[noreturn]] void mismatch(const char* what, const AffineMatrix& a, const std::string& b) {
  throw std::invalid_argument(std::string("lmi: ") + what + ": shapes " + a.shape() + " and " + b +
                              " do not match");
}

// Merges two sorted term lists, b scaled by `sign`, dropping nothing: a cancelled term keeps a
// zero coefficient, which compile() skips entry by entry.
std::vector<Term> merge(const std::vector<Term>& a, const std::vector<Term>& b, double sign) {
  std::vector<Term> out;
  out.reserve(a.size() + b.size());
  std::size_t i = 0, j = 0;
  while (i < a.size() || j < b.size()) {
    if (j == b.size() || (i < a.size() && a[i].index < b[j].index)) {
      out.push_back(a[i++]);
    } else if (i == a.size() || b[j].index < a[i].index) {
      out.push_back({b[j].index, sign * b[j].coefficient});
      ++j;
    } else {
      out.push_back({a[i].index, a[i].coefficient + sign * b[j].coefficient});
      ++i;
      ++j;
    }
  }
  return out;
}

// A product by a constant is linear in each coefficient; exactly-zero results (B = 0, say) are
// dropped so they cost nothing later.
template <typename F>
AffineMatrix map_linear(const AffineMatrix& a, MatrixXd constant, F&& f) {
  AffineMatrix out(std::move(constant));
  for (const Term& t : a.terms()) {
    MatrixXd c = f(t.coefficient);
    if (!c.isZero(0.0)) out.add_term(t.index, c);
  }
  return out;
}

double max_abs(const MatrixXd& m) { return m.size() == 0 ? 0.0 : m.cwiseAbs().maxCoeff(); }

}  // namespace

// ------------------------------------------------------------------------------ AffineMatrix

AffineMatrix::AffineMatrix(Index rows, Index cols) {
  if (rows < 0 || cols < 0)
    throw std::invalid_argument("lmi: negative shape " + shape_of(rows, cols));
  constant_ = MatrixXd::Zero(rows, cols);
}

AffineMatrix AffineMatrix::identity(Index n) { return AffineMatrix(MatrixXd::Identity(n, n)); }

std::string AffineMatrix::shape() const { return shape_of(rows(), cols()); }

MatrixXd& AffineMatrix::slot(int index) {
  if (index < 0) throw std::invalid_argument("lmi: negative variable index");
  auto it = std::lower_bound(terms_.begin(), terms_.end(), index,
                             [](const Term& t, int i) { return t.index < i; });
  if (it == terms_.end() || it->index != index)
    it = terms_.insert(it, Term{index, MatrixXd::Zero(rows(), cols())});
  return it->coefficient;
}

void AffineMatrix::add_term(int index, const MatrixXd& coefficient) {
  if (coefficient.rows() != rows() || coefficient.cols() != cols())
    mismatch("add_term", *this, shape_of(coefficient.rows(), coefficient.cols()));
  slot(index) += coefficient;
}

MatrixXd AffineMatrix::evaluate(const Eigen::VectorXd& x) const {
  MatrixXd out = constant_;
  for (const Term& t : terms_) {
    if (t.index >= x.size())
      throw std::invalid_argument("lmi: evaluate: variable " + std::to_string(t.index) +
                                  " but x has size " + std::to_string(x.size()));
    out += x[t.index] * t.coefficient;
  }
  return out;
}

AffineMatrix AffineMatrix::transpose() const {
  return map_linear(*this, constant_.transpose(), [](const MatrixXd& c) -> MatrixXd { return c.transpose(); });
}

bool AffineMatrix::is_symmetric(double relative_tolerance) const {
  if (rows() != cols()) return false;
  const auto ok = [&](const MatrixXd& m) {
    return max_abs(m - m.transpose()) <= relative_tolerance * std::max(1.0, max_abs(m));
  };
  return ok(constant_) && std::all_of(terms_.begin(), terms_.end(),
                                      [&](const Term& t) { return ok(t.coefficient); });
}

AffineMatrix& AffineMatrix::operator+=(const AffineMatrix& other) {
  if (other.rows() != rows() || other.cols() != cols()) mismatch("+", *this, other.shape());
  constant_ += other.constant_;
  terms_ = merge(terms_, other.terms_, 1.0);
  return *this;
}

AffineMatrix& AffineMatrix::operator-=(const AffineMatrix& other) {
  if (other.rows() != rows() || other.cols() != cols()) mismatch("-", *this, other.shape());
  constant_ -= other.constant_;
  terms_ = merge(terms_, other.terms_, -1.0);
  return *this;
}

AffineMatrix& AffineMatrix::operator*=(double factor) {
  constant_ *= factor;
  for (Term& t : terms_) t.coefficient *= factor;
  return *this;
}

AffineMatrix operator+(const AffineMatrix& a, const AffineMatrix& b) { return AffineMatrix(a) += b; }
AffineMatrix operator-(const AffineMatrix& a, const AffineMatrix& b) { return AffineMatrix(a) -= b; }
AffineMatrix operator-(const AffineMatrix& a) { return AffineMatrix(a) *= -1.0; }
AffineMatrix operator*(double factor, const AffineMatrix& a) { return AffineMatrix(a) *= factor; }
AffineMatrix operator*(const AffineMatrix& a, double factor) { return AffineMatrix(a) *= factor; }
AffineMatrix transpose(const AffineMatrix& a) { return a.transpose(); }

// A 1×1 factor on either side multiplies like a scalar (t·I), as in YALMIP; where the ordinary
// product is also defined (a vector) the two agree.
AffineMatrix left_multiply(const MatrixXd& left, const AffineMatrix& a) {
  if (a.rows() == 1 && a.cols() == 1 && left.cols() != 1)
    return map_linear(a, a.constant_part()(0, 0) * left,
                      [&](const MatrixXd& c) -> MatrixXd { return c(0, 0) * left; });
  if (left.rows() == 1 && left.cols() == 1 && a.rows() != 1) return left(0, 0) * a;
  if (left.cols() != a.rows()) {
    throw std::invalid_argument("lmi: constant * expression: shapes " +
                                shape_of(left.rows(), left.cols()) + " and " + a.shape() +
                                " do not match");
  }
  return map_linear(a, left * a.constant_part(),
                    [&](const MatrixXd& c) -> MatrixXd { return left * c; });
}

AffineMatrix right_multiply(const AffineMatrix& a, const MatrixXd& right) {
  if (a.rows() == 1 && a.cols() == 1 && right.rows() != 1) return left_multiply(right, a);
  if (right.rows() == 1 && right.cols() == 1 && a.cols() != 1) return right(0, 0) * a;
  if (a.cols() != right.rows()) mismatch("expression * constant", a, shape_of(right.rows(), right.cols()));
  return map_linear(a, a.constant_part() * right,
                    [&](const MatrixXd& c) -> MatrixXd { return c * right; });
}

AffineMatrix block(const std::vector<std::vector<AffineMatrix>>& blocks) {
  if (blocks.empty() || blocks.front().empty())
    throw std::invalid_argument("lmi: block: no blocks");
  const std::size_t nc = blocks.front().size();
  std::vector<Index> heights, widths;
  for (const auto& row : blocks) {
    if (row.size() != nc)
      throw std::invalid_argument("lmi: block: block rows of " + std::to_string(nc) + " and " +
                                  std::to_string(row.size()) + " blocks");
    heights.push_back(row.front().rows());
  }
  for (const AffineMatrix& b : blocks.front()) widths.push_back(b.cols());
  AffineMatrix out(std::accumulate(heights.begin(), heights.end(), Index{0}),
                   std::accumulate(widths.begin(), widths.end(), Index{0}));
  Index r0 = 0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    Index c0 = 0;
    for (std::size_t j = 0; j < nc; ++j) {
      const AffineMatrix& b = blocks[i][j];
      if (b.rows() != heights[i] || b.cols() != widths[j]) {
        throw std::invalid_argument("lmi: block (" + std::to_string(i) + ", " + std::to_string(j) +
                                    "): shape " + b.shape() + " but its block row/column needs " +
                                    shape_of(heights[i], widths[j]));
      }
      MatrixXd piece = MatrixXd::Zero(out.rows(), out.cols());
      piece.block(r0, c0, b.rows(), b.cols()) = b.constant_part();
      AffineMatrix placed(piece);
      for (const Term& t : b.terms()) {
        piece.setZero();
        piece.block(r0, c0, b.rows(), b.cols()) = t.coefficient;
        placed.add_term(t.index, piece);
      }
      out += placed;
      c0 += widths[j];
    }
    r0 += heights[i];
  }
  return out;
}

AffineMatrix vstack(const std::vector<AffineMatrix>& parts) {
  std::vector<std::vector<AffineMatrix>> rows;
  for (const AffineMatrix& p : parts) rows.push_back({p});
  return block(rows);
}

AffineMatrix hstack(const std::vector<AffineMatrix>& parts) { return block({parts}); }

// ----------------------------------------------------------------------------------- Program

int Program::new_scalar(std::string name) {
  names_.push_back(std::move(name));
  return num_variables() - 1;
}

MatrixVariable Program::symmetric(Index n, const std::string& name) {
  if (n <= 0) throw std::invalid_argument("lmi: symmetric '" + name + "' of size " + std::to_string(n));
  MatrixVariable v;
  static_cast<AffineMatrix&>(v) = AffineMatrix::zero(n, n);
  v.name_ = name;
  v.symmetric_ = true;
  v.first_ = num_variables();
  for (Index i = 0; i < n; ++i) {
    for (Index j = i; j < n; ++j) {
      MatrixXd e = MatrixXd::Zero(n, n);
      e(i, j) = e(j, i) = 1.0;
      v.add_term(new_scalar(name + "(" + std::to_string(i) + "," + std::to_string(j) + ")"), e);
    }
  }
  v.count_ = num_variables() - v.first_;
  return v;
}

MatrixVariable Program::full(Index rows, Index cols, const std::string& name) {
  if (rows <= 0 || cols <= 0)
    throw std::invalid_argument("lmi: full '" + name + "' of shape " + shape_of(rows, cols));
  MatrixVariable v;
  static_cast<AffineMatrix&>(v) = AffineMatrix::zero(rows, cols);
  v.name_ = name;
  v.first_ = num_variables();
  for (Index j = 0; j < cols; ++j) {
    for (Index i = 0; i < rows; ++i) {
      MatrixXd e = MatrixXd::Zero(rows, cols);
      e(i, j) = 1.0;
      v.add_term(new_scalar(name + "(" + std::to_string(i) + "," + std::to_string(j) + ")"), e);
    }
  }
  v.count_ = num_variables() - v.first_;
  return v;
}

MatrixVariable Program::scalar(const std::string& name) {
  MatrixVariable v;
  static_cast<AffineMatrix&>(v) = AffineMatrix::zero(1, 1);
  v.name_ = name;
  v.first_ = num_variables();
  v.count_ = 1;
  v.add_term(new_scalar(name), MatrixXd::Ones(1, 1));
  return v;
}

int Program::add_psd(const AffineMatrix& expression, double margin, std::string name) {
  const int k = static_cast<int>(constraints_.size());
  if (name.empty()) name = "constraint " + std::to_string(k);
  const std::string where = "lmi: add_psd '" + name + "': ";
  if (expression.rows() == 0 || expression.rows() != expression.cols())
    throw std::invalid_argument(where + "expression is " + expression.shape() + ", not square");
  if (!expression.is_symmetric())
    throw std::invalid_argument(where + "expression is not symmetric (to 1e-12 relative)");
  if (!std::isfinite(margin) || margin < 0.0)
    throw std::invalid_argument(where + "margin " + std::to_string(margin) + " must be finite and >= 0");
  for (const Term& t : expression.terms()) {
    if (t.index >= num_variables())
      throw std::invalid_argument(where + "variable " + std::to_string(t.index) +
                                  " is not one of this program's " + std::to_string(num_variables()));
  }
  constraints_.push_back({std::move(name), expression, margin});
  return k;
}

void Program::minimize(const AffineMatrix& objective) {
  if (objective.rows() != 1 || objective.cols() != 1)
    throw std::invalid_argument("lmi: minimize: objective is " + objective.shape() + ", not 1x1");
  for (const Term& t : objective.terms()) {
    if (t.index >= num_variables())
      throw std::invalid_argument("lmi: minimize: variable " + std::to_string(t.index) +
                                  " is not one of this program's");
  }
  objective_ = objective;
}

sdp::Problem Program::compile() const {
  sdp::Problem p;
  p.num_variables = num_variables();
  p.c = Eigen::VectorXd::Zero(p.num_variables);
  for (const Term& t : objective_.terms()) p.c[t.index] = t.coefficient(0, 0);
  std::size_t count = 0;
  for (const Constraint& con : constraints_) {
    const Index n = con.expression.rows();
    count += (con.expression.terms().size() + 1) * static_cast<std::size_t>(n * (n + 1) / 2);
  }
  p.entries.reserve(count);  // an upper bound: zeros are skipped below
  p.blocks.reserve(constraints_.size());
  for (std::size_t b = 0; b < constraints_.size(); ++b) {
    const Constraint& con = constraints_[b];
    const Index n = con.expression.rows();
    p.blocks.push_back({sdp::BlockKind::psd, static_cast<int>(n)});
    const int block = static_cast<int>(b);
    // Upper triangle of the symmetrized matrix, so an entry never disagrees with its mirror.
    const auto emit = [&](int matrix, const MatrixXd& m, double sign) {
      for (Index c = 0; c < n; ++c) {
        for (Index r = 0; r <= c; ++r) {
          const double v = sign * 0.5 * (m(r, c) + m(c, r));
          if (v != 0.0) p.entries.push_back({matrix, block, static_cast<int>(r), static_cast<int>(c), v});
        }
      }
    };
    // G₀ + Σ xₖGₖ − margin·I ⪰ 0  ⇔  Σ xₖFₖ − F₀ ⪰ 0 with Fₖ = Gₖ, F₀ = margin·I − G₀.
    MatrixXd f0 = con.expression.constant_part();
    f0.diagonal().array() -= con.margin;
    emit(0, f0, -1.0);
    for (const Term& t : con.expression.terms()) emit(t.index + 1, t.coefficient, 1.0);
  }
  return p;
}

double Solution::scalar_value(const AffineMatrix& expression) const {
  if (expression.rows() != 1 || expression.cols() != 1)
    throw std::invalid_argument("lmi: scalar_value of a " + expression.shape() + " expression");
  return expression.evaluate(x)(0, 0);
}

Solution Program::solve(const sdp::Settings& settings) const {
  const sdp::Problem problem = compile();
  sdp::Result r = sdp::solve(problem, settings);
  Solution s;
  s.status = r.info.status;
  s.info = r.info;
  s.x = std::move(r.solution.x);
  s.objective = std::numeric_limits<double>::quiet_NaN();
  if (s.ok() && s.x.size() == num_variables()) s.objective = objective_.evaluate(s.x)(0, 0);
  if (s.x.size() == num_variables()) {
    s.constraint_min_eigenvalues.reserve(constraints_.size());
    for (const Constraint& con : constraints_) {
      const MatrixXd g = con.expression.evaluate(s.x);
      const MatrixXd sym = 0.5 * (g + g.transpose());
      s.constraint_min_eigenvalues.push_back(
          Eigen::SelfAdjointEigenSolver<MatrixXd>(sym, Eigen::EigenvaluesOnly).eigenvalues()(0) -
          con.margin);
    }
  }
  std::ostringstream msg;
  msg << sdp::to_string(s.status) << ": " << r.info.message;
  const auto& cert = r.solution.primal_infeasibility_certificate;
  if (s.status == sdp::Status::primal_infeasible && cert.size() == constraints_.size()) {
    // The certificate Y ⪰ 0 (⟨Fₖ,Y⟩ = 0, ⟨F₀,Y⟩ = 1) proves no x exists; the blocks carrying its
    // trace are the constraints that conflict, which is what a user needs to look at.
    std::vector<double> weight(cert.size());
    for (std::size_t b = 0; b < cert.size(); ++b) weight[b] = std::max(0.0, cert[b].trace());
    const double total = std::accumulate(weight.begin(), weight.end(), 0.0);
    std::vector<std::size_t> order(cert.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return weight[a] > weight[b]; });
    msg << " (the solver returned an infeasibility certificate, residual "
        << r.solution.certificate_residual << ")";
    if (total > 0.0) {
      msg << "; its weight is on";
      for (std::size_t i = 0; i < std::min<std::size_t>(3, order.size()) && weight[order[i]] >= 0.01 * total; ++i)
        msg << (i ? ", " : " ") << "'" << constraints_[order[i]].name << "' ("
            << std::lround(100.0 * weight[order[i]] / total) << "%)";
    }
  }
  s.message = msg.str();
  return s;
}

}  // namespace trailercert::lmi
