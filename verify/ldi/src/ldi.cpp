#include "trailercert/ldi.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlopt.hpp>

namespace trailercert::ldi {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::vector<double> entries_at(const VehicleGeometry& vehicle, const ParameterSet& set,
                               const std::vector<double>& p) {
  return error_jacobian_entries(vehicle, set.direction, nominal_at(vehicle, p));
}

// The enclosure rule shared with the certificate checker (models/parameter_set.hpp).
std::vector<Interval> enclose(const VehicleGeometry& vehicle, const ParameterSet& set, const Box& box) {
  return jacobian_enclosure(vehicle, set.direction, box.lo, box.hi);
}

// Minimizes sign * entry e over the box: DIRECT-L over the dimensions of positive width, then a
// BOBYQA polish.  Returns the best point seen (tracked by the objective itself, so an NLopt
// exception such as roundoff_limited loses nothing).
struct Extremum {
  double value = 0.0;
  std::vector<double> where;
  long evaluations = 0;
};

Extremum extremize(const VehicleGeometry& vehicle, const ParameterSet& set, std::size_t e, double sign,
                   const Options& options, const std::vector<double>* seed = nullptr) {
  const std::vector<double> lo = set.lower(), hi = set.upper();
  std::vector<std::size_t> free;
  for (std::size_t i = 0; i < lo.size(); ++i) {
    if (hi[i] > lo[i]) free.push_back(i);
  }
  Extremum best;
  best.where.assign(lo.size(), 0.0);
  best.value = sign * entries_at(vehicle, set, best.where)[e];
  best.evaluations = 1;
  if (free.empty()) return best;

  std::vector<double> full = best.where;
  std::function<double(const std::vector<double>&)> objective = [&](const std::vector<double>& x) {
    for (std::size_t k = 0; k < free.size(); ++k) full[free[k]] = x[k];
    const double v = sign * entries_at(vehicle, set, full)[e];
    ++best.evaluations;
    if (v < best.value) {
      best.value = v;
      best.where = full;
    }
    return v;
  };
  struct Data {
    std::function<double(const std::vector<double>&)>* f;
    std::size_t n;
  } data{&objective, free.size()};
  auto callback = [](unsigned n, const double* x, double*, void* raw) {
    auto* d = static_cast<Data*>(raw);
    return (*d->f)(std::vector<double>(x, x + n));
  };

  std::vector<double> flo, fhi, x0;
  for (std::size_t i : free) {
    flo.push_back(lo[i]);
    fhi.push_back(hi[i]);
    x0.push_back(0.5 * (lo[i] + hi[i]));
  }
  auto run = [&](nlopt::algorithm algorithm, int evaluations, std::vector<double> start) {
    if (evaluations <= 0) return;  // NLopt reads maxeval 0 as "no limit"
    nlopt::opt opt(algorithm, static_cast<unsigned>(free.size()));
    opt.set_lower_bounds(flo);
    opt.set_upper_bounds(fhi);
    opt.set_min_objective(callback, &data);
    opt.set_maxeval(evaluations);
    opt.set_xtol_rel(1e-12);
    double value = 0.0;
    try {
      opt.optimize(start, value);
    } catch (const std::exception&) {
      // roundoff_limited and friends: the best point is tracked by the objective.
    }
  };
  // Extrema of these entries are often at corners of the box (monotone in a parameter): try
  // every corner of up to 10 free dimensions, then DIRECT-L, then polish the best point.
  if (free.size() <= 10) {
    std::vector<double> corner(free.size());
    for (std::size_t mask = 0; mask < (std::size_t{1} << free.size()); ++mask) {
      for (std::size_t k = 0; k < free.size(); ++k) corner[k] = (mask >> k) & 1U ? fhi[k] : flo[k];
      objective(corner);
    }
  }
  if (seed != nullptr) {
    std::vector<double> x;
    for (std::size_t i : free) x.push_back((*seed)[i]);
    objective(x);
  } else {
    run(nlopt::GN_DIRECT_L, options.global_evaluations, x0);
  }
  std::vector<double> start;
  for (std::size_t i : free) start.push_back(best.where[i]);
  if (free.size() >= 2) {
    run(nlopt::LN_BOBYQA, options.local_evaluations, start);
  } else {
    run(nlopt::LN_COBYLA, options.local_evaluations, start);  // BOBYQA needs two dimensions
  }
  return best;
}

double widen_down(double x, double amount) { return std::nextafter(x - amount, -std::numeric_limits<double>::infinity()); }
double widen_up(double x, double amount) { return std::nextafter(x + amount, std::numeric_limits<double>::infinity()); }

// The bound to prove for a varying entry: what the optimizer attained, widened by the slack
// (a fraction of the range plus a few ulps of the magnitude) and by any extra widening that
// earlier failed proofs asked for.
void set_bound(EntryBound& b, double extra_lo, double extra_hi, const Options& options) {
  const double slack = options.relative_slack * (b.found_hi - b.found_lo) +
                       1e-14 * std::max(std::abs(b.found_lo), std::abs(b.found_hi));
  b.lo = widen_down(b.found_lo, slack + extra_lo);
  b.hi = widen_up(b.found_hi, slack + extra_hi);
}

}  // namespace

bool Options::IsValid(std::string* reason) const {
  auto fail = [&](const std::string& why) {
    if (reason != nullptr) *reason = why;
    return false;
  };
  if (global_evaluations < 1) return fail("global_evaluations = " + std::to_string(global_evaluations) + ": must be >= 1");
  if (local_evaluations < 0) return fail("local_evaluations = " + std::to_string(local_evaluations) + ": must be >= 0");
  if (!(relative_slack >= 0.0 && relative_slack < 0.01)) return fail("relative_slack must lie in [0, 0.01)");
  if (!(varying_tolerance > 0.0 && varying_tolerance < 1e-3)) return fail("varying_tolerance must lie in (0, 1e-3)");
  if (max_boxes < 1) return fail("max_boxes must be >= 1");
  if (max_varying_entries < 0 || max_varying_entries > 20) return fail("max_varying_entries must lie in [0, 20]");
  return true;
}

std::string to_string(ProofStatus status) {
  switch (status) {
    case ProofStatus::proved: return "proved";
    case ProofStatus::counterexample: return "counterexample";
    case ProofStatus::box_limit: return "box-limit";
  }
  return "unknown";
}

Proof prove_entry_bounds(const VehicleGeometry& vehicle, const ParameterSet& set,
                         const std::vector<double>& lower, const std::vector<double>& upper,
                         const Options& options, const std::vector<std::vector<double>>& probes) {
  const Box root{set.lower(), set.upper()};
  const std::size_t dim = root.lo.size();
  const std::size_t num_entries = lower.size();
  Proof proof;
  auto outside = [&](const std::vector<double>& p) -> std::ptrdiff_t {
    const std::vector<double> v = entries_at(vehicle, set, p);
    for (std::size_t e = 0; e < num_entries; ++e) {
      const bool obligation = std::isfinite(lower[e]) || std::isfinite(upper[e]);  // not a fixed entry
      if (obligation && !(v[e] >= lower[e] && v[e] <= upper[e])) return static_cast<std::ptrdiff_t>(e);
    }
    return -1;
  };
  for (const std::vector<double>& p : probes) {
    const std::ptrdiff_t bad = outside(p);
    if (bad >= 0) {
      proof.status = ProofStatus::counterexample;
      proof.failing_entry = static_cast<std::size_t>(bad);
      proof.failing_upper = entries_at(vehicle, set, p)[proof.failing_entry] > upper[proof.failing_entry];
      proof.counterexample = p;
      proof.message = jacobian_entry_name(vehicle.num_trailers() + 2, proof.failing_entry) +
                      " leaves its bound at a probe point of the parameter set";
      return proof;
    }
  }
  // Depth-first: a stack of (box, depth); leaves are recorded in the order they are proved.
  std::vector<std::pair<Box, int>> stack{{root, 0}};
  while (!stack.empty()) {
    auto [box, depth] = std::move(stack.back());
    stack.pop_back();
    ++proof.boxes_examined;
    proof.max_depth = std::max(proof.max_depth, depth);
    // Natural interval extension first; for entries it cannot prove, the mean-value form
    // J(c) + sum_i dJ/dp_i(X) (X_i - c_i), whose overestimation shrinks quadratically.
    std::vector<Interval> enclosure = natural_jacobian_enclosure(vehicle, set.direction, box.lo, box.hi);
    std::vector<double> centre(dim);
    for (std::size_t i = 0; i < dim; ++i) centre[i] = box.lo[i] + 0.5 * (box.hi[i] - box.lo[i]);
    auto fits = [&](std::size_t e) { return enclosure[e].lo() >= lower[e] && enclosure[e].hi() <= upper[e]; };
    std::ptrdiff_t pending = -1;
    std::vector<Dual<Interval>> graded;
    for (std::size_t e = 0; e < num_entries; ++e) {
      if (fits(e)) continue;
      if (graded.empty()) refine_by_mean_value(vehicle, set.direction, box.lo, box.hi, enclosure, &graded);
      if (!fits(e)) {
        pending = static_cast<std::ptrdiff_t>(e);
        break;
      }
    }
    if (pending < 0) {
      proof.leaves.push_back(std::move(box));
      continue;
    }
    // Falsify before refining: the centre of a box that cannot be proved yet.
    const std::ptrdiff_t bad = outside(centre);
    proof.counterexample = centre;  // on failure below: where the failing entry is suspected
    if (bad >= 0) {
      proof.status = ProofStatus::counterexample;
      proof.failing_entry = static_cast<std::size_t>(bad);
      proof.failing_upper = entries_at(vehicle, set, centre)[proof.failing_entry] > upper[proof.failing_entry];
      proof.message = jacobian_entry_name(vehicle.num_trailers() + 2, proof.failing_entry) +
                      " leaves its bound at a point of the parameter set";
      proof.leaves.clear();
      return proof;
    }
    if (proof.boxes_examined >= options.max_boxes) {
      proof.status = ProofStatus::box_limit;
      proof.failing_entry = static_cast<std::size_t>(pending);
      proof.failing_upper = enclosure[proof.failing_entry].hi() > upper[proof.failing_entry];
      proof.message = "not proved within " + std::to_string(options.max_boxes) + " boxes (" +
                      jacobian_entry_name(vehicle.num_trailers() + 2, proof.failing_entry) + ")";
      proof.leaves.clear();
      return proof;
    }
    // Bisect the dimension that contributes most to the failing entry's mean-value width,
    // |dJ/dp_i| w_i; dimensions the entry does not depend on are never split for it.
    std::size_t split = 0;
    double widest = -1.0;
    const Dual<Interval>& failing = graded[static_cast<std::size_t>(pending)];
    for (std::size_t i = 0; i < dim; ++i) {
      const double w = box.hi[i] - box.lo[i];
      if (w <= 0.0) continue;
      const Interval g = failing.derivative(i);
      const double contribution = std::max(std::abs(g.lo()), std::abs(g.hi())) * w +
                                  1e-300 * w / (root.hi[i] - root.lo[i]);  // ties: relative width
      if (contribution > widest) {
        widest = contribution;
        split = i;
      }
    }
    const double mid = centre[split];
    if (widest <= 0.0 || !(mid > box.lo[split] && mid < box.hi[split])) {
      proof.status = ProofStatus::box_limit;
      proof.failing_entry = static_cast<std::size_t>(pending);
      proof.failing_upper = enclosure[proof.failing_entry].hi() > upper[proof.failing_entry];
      std::ostringstream os;
      os.precision(17);
      os << "boxes cannot be split further: " << jacobian_entry_name(vehicle.num_trailers() + 2, proof.failing_entry)
         << " encloses [" << enclosure[proof.failing_entry].lo() << ", " << enclosure[proof.failing_entry].hi()
         << "] on a point-sized box, bound [" << lower[proof.failing_entry] << ", " << upper[proof.failing_entry] << "]";
      proof.message = os.str();
      proof.leaves.clear();
      return proof;
    }
    Box left = box, right = std::move(box);
    left.hi[split] = mid;
    right.lo[split] = mid;
    stack.emplace_back(std::move(right), depth + 1);
    stack.emplace_back(std::move(left), depth + 1);
  }
  proof.status = ProofStatus::proved;
  proof.message = "proved on " + std::to_string(proof.leaves.size()) + " boxes";
  return proof;
}

std::vector<std::size_t> ProvedLdi::varying() const {
  std::vector<std::size_t> v;
  for (const EntryBound& e : entries) {
    if (e.varying) v.push_back(e.index);
  }
  return v;
}

ProvedLdi build_ldi(const VehicleGeometry& vehicle, const ParameterSet& set, const Options& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("ldi::Options: " + why);
  validate_parameter_set(vehicle, set, "parameter set");
  const std::size_t nx = vehicle.num_trailers() + 2;
  ProvedLdi ldi;
  ldi.set = set;
  ldi.num_states = nx;

  const auto t0 = Clock::now();
  const Box root{set.lower(), set.upper()};
  const std::vector<Interval> whole = natural_jacobian_enclosure(vehicle, set.direction, root.lo, root.hi);
  const std::vector<double> straight = entries_at(vehicle, set, std::vector<double>(root.lo.size(), 0.0));
  std::vector<double> lower(whole.size()), upper(whole.size());
  for (std::size_t e = 0; e < whole.size(); ++e) {
    EntryBound b;
    b.index = e;
    b.name = jacobian_entry_name(nx, e);
    b.straight = straight[e];
    // An entry whose whole-box enclosure is not finite stays "fixed" here, gets the (infinite)
    // hull of its leaf enclosures below, and certify() rejects the set as unbounded: sound, and
    // fast, where optimizing it would chase a pole.
    const double centre = whole[e].is_finite() ? whole[e].mid() : 0.0;
    b.varying = whole[e].is_finite() && whole[e].width() > options.varying_tolerance * (1.0 + std::abs(centre));
    if (b.varying) {
      const Extremum mn = extremize(vehicle, set, e, 1.0, options);
      const Extremum mx = extremize(vehicle, set, e, -1.0, options);
      ldi.evaluations += mn.evaluations + mx.evaluations;
      b.found_lo = mn.value;
      b.found_hi = -mx.value;
      b.argmin = mn.where;
      b.argmax = mx.where;
      set_bound(b, 0.0, 0.0, options);
      // An entry that the optimizer finds constant although its enclosure is wide is a
      // cancellation (e.g. theta~' = theta' - kappa_r s' differentiated by a joint angle): it is
      // fixed, with the radius the proof's boxes give it (below).
      b.varying = b.found_hi - b.found_lo > options.varying_tolerance * (1.0 + std::abs(b.found_lo));
      if (!b.varying) b.found_lo = b.found_hi = b.straight;
    }
    if (!b.varying) {
      // A fixed entry is not a proof obligation of the branch-and-bound; its radius is the
      // largest deviation of its enclosure from the vertex value over the proof's leaves.
      b.lo = -std::numeric_limits<double>::infinity();
      b.hi = std::numeric_limits<double>::infinity();
    }
    lower[e] = b.lo;
    upper[e] = b.hi;
    ldi.entries.push_back(std::move(b));
  }
  ldi.optimization_seconds = seconds_since(t0);

  const auto t1 = Clock::now();
  // A failed proof means the optimizer missed an extremum (a counterexample), or came within
  // rounding of it (a box that cannot be split): polish from where the proof failed, widen that
  // bound, and prove again.
  std::vector<double> extra_lo(lower.size(), 0.0), extra_hi(upper.size(), 0.0);
  for (int round = 0;; ++round) {
    ldi.proof = prove_entry_bounds(vehicle, set, lower, upper, options);
    if (ldi.proof.status == ProofStatus::proved || ldi.proof.counterexample.empty() || round == 12) break;
    EntryBound& f = ldi.entries[ldi.proof.failing_entry];
    const bool below = !ldi.proof.failing_upper;
    const Extremum better = extremize(vehicle, set, f.index, below ? 1.0 : -1.0, options, &ldi.proof.counterexample);
    ldi.evaluations += better.evaluations;
    // found_lo/found_hi stay attained values; when nothing beyond them is found, the bound was
    // within rounding of the extremum and only the extra widening grows.
    const double step = options.relative_slack * (f.found_hi - f.found_lo);
    if (below) {
      if (better.value < f.found_lo) {
        f.found_lo = better.value;
        f.argmin = better.where;
      } else {
        extra_lo[f.index] += step;
      }
    } else {
      if (-better.value > f.found_hi) {
        f.found_hi = -better.value;
        f.argmax = better.where;
      } else {
        extra_hi[f.index] += step;
      }
    }
    set_bound(f, extra_lo[f.index], extra_hi[f.index], options);
    lower[f.index] = f.lo;
    upper[f.index] = f.hi;
  }
  if (ldi.proof.status != ProofStatus::proved) {
    throw std::runtime_error("LDI bounds not proved: " + ldi.proof.message);
  }
  // The entries the optimizer found constant get the hull of their enclosures (natural and
  // mean-value forms) over the proof's leaves.  A hull wider than the tolerance (an interval
  // cancellation that the boxes do not resolve) makes the entry a vertex coordinate: sound, at
  // the price of more vertices.
  std::vector<double> hull_lo(lower.size()), hull_hi(upper.size());
  for (const EntryBound& entry : ldi.entries) hull_lo[entry.index] = hull_hi[entry.index] = entry.straight;
  for (const Box& leaf : ldi.proof.leaves) {
    const std::vector<Interval> x = enclose(vehicle, set, leaf);
    for (const EntryBound& entry : ldi.entries) {
      if (entry.varying) continue;
      hull_lo[entry.index] = std::min(hull_lo[entry.index], x[entry.index].lo());
      hull_hi[entry.index] = std::max(hull_hi[entry.index], x[entry.index].hi());
    }
  }
  for (EntryBound& entry : ldi.entries) {
    if (entry.varying) continue;
    entry.lo = hull_lo[entry.index];
    entry.hi = hull_hi[entry.index];
    entry.varying = entry.hi - entry.lo > options.varying_tolerance * (1.0 + std::abs(entry.straight));
  }
  ldi.proof_seconds = seconds_since(t1);
  const std::vector<std::size_t> varying = ldi.varying();
  if (static_cast<int>(varying.size()) > options.max_varying_entries) {
    throw std::runtime_error(std::to_string(varying.size()) + " entries of (A, B) vary over the parameter set; at most " +
                             std::to_string(options.max_varying_entries) + " (2^k vertices) are supported");
  }


  // Vertices: fixed entries at their value on the straight path (radius: the distance to their
  // proved hull, rounded up); varying ones at lo or hi.
  Eigen::MatrixXd A0(nx, nx), B0(nx, 1);
  ldi.fixed_radius_A = Eigen::MatrixXd::Zero(nx, nx);
  ldi.fixed_radius_B = Eigen::MatrixXd::Zero(nx, 1);
  auto at = [&](Eigen::MatrixXd& A, Eigen::MatrixXd& B, std::size_t k) -> double& {
    return k < nx * nx ? A(static_cast<Eigen::Index>(k / nx), static_cast<Eigen::Index>(k % nx))
                       : B(static_cast<Eigen::Index>(k - nx * nx), 0);
  };
  for (const EntryBound& entry : ldi.entries) {
    const double c = entry.straight;
    at(A0, B0, entry.index) = c;
    if (!entry.varying) {
      at(ldi.fixed_radius_A, ldi.fixed_radius_B, entry.index) = widen_up(std::max(entry.hi - c, c - entry.lo), 0.0);
    }
  }
  const std::size_t count = std::size_t{1} << varying.size();
  ldi.vertices.reserve(count);
  for (std::size_t mask = 0; mask < count; ++mask) {
    Vertex v{A0, B0};
    for (std::size_t k = 0; k < varying.size(); ++k) {
      const EntryBound& entry = ldi.entries[varying[k]];
      at(v.A, v.B, entry.index) = (mask >> k) & 1U ? entry.hi : entry.lo;
    }
    ldi.vertices.push_back(std::move(v));
  }
  return ldi;
}

std::string ProvedLdi::Report() const {
  std::ostringstream os;
  os.precision(6);
  os << "LDI over " << set.names().size() << " parameters, " << entries.size() << " entries of (A, B): "
     << varying().size() << " vary, " << vertices.size() << " vertices\n";
  os << "  optimizer " << evaluations << " evaluations in " << optimization_seconds << " s; proof "
     << to_string(proof.status) << " on " << proof.leaves.size() << " boxes (" << proof.boxes_examined
     << " examined, depth " << proof.max_depth << ") in " << proof_seconds << " s\n";
  for (const EntryBound& b : entries) {
    if (!b.varying) continue;
    const double range = b.found_hi - b.found_lo;
    os << "  " << b.name << "  proved [" << b.lo << ", " << b.hi << "]  found [" << b.found_lo << ", "
       << b.found_hi << "]  slack " << (range > 0 ? ((b.hi - b.lo) - range) / range : 0.0)
       << " of the range  straight " << b.straight << '\n';
  }
  return os.str();
}

}  // namespace trailercert::ldi
