// The entry points of the two builds of the solver's internals (real.hpp), which solve()
// (solver.cpp) calls, and the iterate the double solve hands to the extended-precision retry
// (Settings::precision; docs/sdp.md, "Extended precision"): the retry starts where the double
// run's iterates were still accurate, not from scratch.  One declaration for both builds: each
// defines its own namespace's functions and calls the other's.
#pragma once

#include <Eigen/Core>
#include <array>
#include <ostream>
#include <vector>

#include "real.hpp"  // first: it opens this build's namespace as inline
#include "trailercert/sdp.hpp"

namespace trailercert::sdp::detail {

// An interior iterate of the embedding, in double in both builds.
struct Iterate {
  Eigen::VectorXd x;                  // the free variables
  std::vector<Eigen::MatrixXd> Y, Z;  // the PSD blocks, in the problem's order (the LP block skipped)
  Eigen::VectorXd lp_y, lp_z;         // the LP block (empty without one)
  double tau = 1, kappa = 1;
  int iteration = -1;  // the iteration it was taken at; -1: none was taken
  double err = 0;      // its largest normalized error there
};

// solve() in one precision.  start: the iterate to begin at (its iteration count included)
// instead of the usual starting point, which is used when start is null or does not fit (a size
// that differs, a block that is not positive definite in this precision).  checkpoint: an
// Iterate with iteration -1, where to record the first iterate outside the end game whose
// largest error is at most 1e-5 (left as it is if none is, or if it holds one already).  Both may be null.
// dimacs_in_precision: the DIMACS errors of a (double) solution evaluated in this precision.
#define TRAILERCERT_SDP_ENTRY_POINTS                                                                              \
  Result solve_in_precision(const Problem& problem, const Settings& settings, std::ostream* log, const Iterate* start, \
                            Iterate* checkpoint);                                                                 \
  std::array<double, 6> dimacs_in_precision(const Problem& problem, const Solution& solution);
// This build's namespace is inline (real.hpp), and is reopened as such.
#ifdef TRAILERCERT_SDP_EXTENDED
namespace standard {
TRAILERCERT_SDP_ENTRY_POINTS
}
inline namespace extended {
TRAILERCERT_SDP_ENTRY_POINTS
}
#else
inline namespace standard {
TRAILERCERT_SDP_ENTRY_POINTS
}
namespace extended {
TRAILERCERT_SDP_ENTRY_POINTS
}
#endif
#undef TRAILERCERT_SDP_ENTRY_POINTS

}  // namespace trailercert::sdp::detail
