// trailercert::ldi — a polytopic LDI (4.11) that provably encloses the linearized path-following
// error model (A, B) over a set of nominal paths (models/parameter_set.hpp).
//
//   ParameterSet set{-1, 0.09, {0.02, 0.02}, {0.005, 0.005}};   // backward, |kappa_r| <= 0.09, ...
//   trailercert::ldi::ProvedLdi ldi = trailercert::ldi::build_ldi(vehicle, set);
//   for (const auto& v : ldi.vertices) use(v.A, v.B);
//   std::cout << ldi.Report();
//
// How (docs/certify.md):
//  1. Every entry of (A, B) is evaluated in interval arithmetic on the whole parameter box.  An
//     entry whose enclosure is narrower than Options::varying_tolerance (or that the optimizer
//     finds constant) is not optimized; after the proof, its bound is the hull of its enclosures
//     over the proof's leaves.  If that hull is still narrower than the tolerance the entry is
//     "fixed": every vertex holds its straight-path value and the hull's radius about it goes
//     into the certificate as a perturbation that the Lyapunov margins must absorb.  A wider hull
//     (an interval cancellation) makes it a vertex coordinate.
//  2. For each varying entry, NLopt finds its minimum and maximum over the box (DIRECT-L, then a
//     BOBYQA polish from the best point).  These are candidates, not proofs.
//  3. The candidates, widened by Options::relative_slack of the range, are PROVED by interval
//     branch-and-bound on the same templated model code (outward rounding): the box is bisected
//     until on every leaf every entry's enclosure lies inside its bound.  A point evaluation
//     outside a bound ends the proof with a counterexample.  The leaves are the proof's boxes.
//  4. The vertices are the corners of the proved box of the varying entries (2^k of them).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trailercert/models/interval.hpp"
#include "trailercert/models/parameter_set.hpp"

namespace trailercert::ldi {

struct Options {
  int global_evaluations = 1000;    // DIRECT-L evaluations per entry and side
  int local_evaluations = 150;     // BOBYQA polish evaluations
  double relative_slack = 1e-4;    // proved bound = found bound widened by this fraction of the range
  double varying_tolerance = 1e-9; // an enclosure narrower than tol * (1 + |centre|) is a fixed entry
  long max_boxes = 400000;         // branch-and-bound budget
  int max_varying_entries = 14;    // 2^k vertices

  bool IsValid(std::string* reason = nullptr) const;
};

// One entry of (A, B) (index e of error_jacobian_entries: A row-major, then B).
struct EntryBound {
  std::size_t index = 0;
  std::string name;                // "A[1][2]"
  bool varying = false;
  double lo = 0.0, hi = 0.0;       // proved: the entry lies in [lo, hi] on the whole parameter set
  double found_lo = 0.0, found_hi = 0.0;  // attained by the optimizer at argmin / argmax
  std::vector<double> argmin, argmax;     // parameters where found_lo / found_hi are attained
  double straight = 0.0;           // value on the straight path (p = 0)
  // found_hi > found_lo: the bounds are attained up to the slack.  An entry the optimizer finds
  // constant but interval arithmetic cannot resolve (a cancellation) varies with its hull.
  bool attained() const { return found_hi > found_lo; }
};

struct Box {
  std::vector<double> lo, hi;
};

enum class ProofStatus { proved, counterexample, box_limit };
std::string to_string(ProofStatus status);

struct Proof {
  ProofStatus status = ProofStatus::box_limit;
  std::vector<Box> leaves;         // cover the parameter box; on each, every entry is in bounds
  long boxes_examined = 0;
  int max_depth = 0;
  std::size_t failing_entry = 0;   // with counterexample / box_limit
  bool failing_upper = false;      // the upper (else the lower) bound failed
  // counterexample: a parameter vector where the entry lies outside its bound; box_limit: the
  // centre of the box that could not be proved.
  std::vector<double> counterexample;
  std::string message;
};

// The branch-and-bound proof that error_jacobian_entries lies in [lower[e], upper[e]] for every e
// over the parameter box of `set`.  `probes` (e.g. the optimizer's argmin/argmax) are evaluated
// first: one outside a bound ends the proof with that counterexample at once.
Proof prove_entry_bounds(const VehicleGeometry& vehicle, const ParameterSet& set,
                         const std::vector<double>& lower, const std::vector<double>& upper,
                         const Options& options = {}, const std::vector<std::vector<double>>& probes = {});

struct Vertex {
  Eigen::MatrixXd A, B;
};

struct ProvedLdi {
  ParameterSet set;
  std::size_t num_states = 0;
  std::vector<EntryBound> entries;      // every entry of A then B
  std::vector<Vertex> vertices;         // fixed entries at their centre value
  // The fixed entries' proved ranges extend at most this far from the vertex values.
  Eigen::MatrixXd fixed_radius_A, fixed_radius_B;
  Proof proof;
  long evaluations = 0;                 // point evaluations by the optimizer
  double optimization_seconds = 0.0, proof_seconds = 0.0;

  std::vector<std::size_t> varying() const;
  std::string Report() const;           // which entries vary and how tight each bound is
};

// Throws std::runtime_error when the proof fails (it should not: the bounds come from the
// optimizer plus slack) or the set has more varying entries than Options::max_varying_entries.
ProvedLdi build_ldi(const VehicleGeometry& vehicle, const ParameterSet& set, const Options& options = {});

}  // namespace trailercert::ldi
