// The switched system on the succession graph: the graph, the cycle lower bound, the common and
// the graph Lyapunov LMIs, pruning.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "trailercert/hybrid.hpp"
#include "trailercert/lmi.hpp"

namespace trailercert::hybrid {

int SwitchedSystem::index_of(int id) const {
  for (std::size_t i = 0; i < modes.size(); ++i) {
    if (modes[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

bool allowed(const Constraints& c, int id) {
  return !c.allowed || std::find(c.allowed->begin(), c.allowed->end(), id) != c.allowed->end();
}

bool forbidden(const Constraints& c, int i, int j) {
  return std::find(c.forbidden.begin(), c.forbidden.end(), std::array<int, 2>{i, j}) != c.forbidden.end();
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run_cap(const Constraints& c) { return std::max(c.min_dwell, 1); }

// The run counter after mode j follows a run of `run` modes of direction `dir`; -1 when the
// dwell rule forbids the change (the planner's rule, lattice/plan.cpp).
int next_run(const Constraints& c, int dir, int run, int next_dir) {
  if (next_dir != dir) {
    if (c.min_dwell > 0 && run < c.min_dwell) return -1;
    return 1;
  }
  return std::min(run + 1, run_cap(c));
}

double spectral_radius(const Eigen::MatrixXd& M) {
  return Eigen::EigenSolver<Eigen::MatrixXd>(M, false).eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

Graph succession_graph(const SwitchedSystem& sys, const Constraints& constraints) {
  const int cap = run_cap(constraints);
  const int classes = static_cast<int>(sys.class_names.size());
  std::map<std::pair<int, int>, int> node_of;  // (class, run) -> node
  Graph g;
  auto node = [&](int cls, int dir, int run) {
    const auto [it, inserted] = node_of.try_emplace({cls, run}, static_cast<int>(g.nodes.size()));
    if (inserted) g.nodes.push_back({cls, dir, run});
    return it->second;
  };
  std::set<std::array<int, 3>> edges;  // (from node, mode, to node)
  for (std::size_t i = 0; i < sys.modes.size(); ++i) {
    const Mode& mi = sys.modes[i];
    if (!allowed(constraints, mi.id)) continue;
    if (mi.lyapunov_class < 0 || mi.lyapunov_class >= classes) throw std::invalid_argument("mode with a class out of range");
    for (std::size_t j = 0; j < sys.modes.size(); ++j) {
      const Mode& mj = sys.modes[j];
      if (!allowed(constraints, mj.id) || mi.end_vertex != mj.start_vertex || forbidden(constraints, mi.id, mj.id)) continue;
      for (int run = 1; run <= cap; ++run) {
        const int r = next_run(constraints, mi.direction, run, mj.direction);
        if (r < 0) continue;
        const int a = node(mi.lyapunov_class, mi.direction, run);
        const int b = node(mj.lyapunov_class, mj.direction, r);
        edges.insert({a, static_cast<int>(j), b});
      }
    }
  }
  for (const auto& e : edges) g.edges.push_back({e[0], e[1], e[2]});
  return g;
}

namespace {

// Exact successor structure on (mode, run) states under the constraints.
struct StateGraph {
  std::vector<std::array<int, 2>> states;      // (mode, run)
  std::vector<std::vector<int>> successors;    // state -> states
};

StateGraph state_graph(const SwitchedSystem& sys, const Constraints& c) {
  const int cap = run_cap(c);
  StateGraph sg;
  std::map<std::array<int, 2>, int> index;
  for (std::size_t i = 0; i < sys.modes.size(); ++i) {
    if (!allowed(c, sys.modes[i].id)) continue;
    for (int r = 1; r <= cap; ++r) {
      index[{static_cast<int>(i), r}] = static_cast<int>(sg.states.size());
      sg.states.push_back({static_cast<int>(i), r});
    }
  }
  sg.successors.resize(sg.states.size());
  for (std::size_t s = 0; s < sg.states.size(); ++s) {
    const Mode& mi = sys.modes[static_cast<std::size_t>(sg.states[s][0])];
    for (std::size_t j = 0; j < sys.modes.size(); ++j) {
      const Mode& mj = sys.modes[j];
      if (!allowed(c, mj.id) || mi.end_vertex != mj.start_vertex || forbidden(c, mi.id, mj.id)) continue;
      const int r = next_run(c, mi.direction, sg.states[s][1], mj.direction);
      if (r < 0) continue;
      sg.successors[s].push_back(index.at({static_cast<int>(j), r}));
    }
  }
  return sg;
}

// Depth-first search for cycles through `start` whose other states all have larger indices
// (each cycle is found once, from its smallest state), up to max_length modes.
void search_cycles(const SwitchedSystem& sys, const StateGraph& sg, int start, int max_length, CycleBound& best) {
  std::vector<int> path{start};
  std::vector<Eigen::MatrixXd> products{sys.modes[static_cast<std::size_t>(sg.states[static_cast<std::size_t>(start)][0])].Phi};
  std::function<void()> dfs = [&]() {
    const int here = path.back();
    const int length = static_cast<int>(path.size());
    for (int next : sg.successors[static_cast<std::size_t>(here)]) {
      if (next == start) {
        // A closed cycle: its product is repeatable forever, so rho(product)^(1/length) <= JSR.
        const Eigen::MatrixXd& M = products.back();
        const double norm_bound = std::pow(M.norm(), 1.0 / length);
        if (norm_bound <= best.rho) continue;  // rho(M) <= |M|_F cannot beat the best
        const double rho = std::pow(spectral_radius(M), 1.0 / length);
        if (rho > best.rho) {
          best.rho = rho;
          best.modes.clear();
          for (int s : path) best.modes.push_back(sg.states[static_cast<std::size_t>(s)][0]);
        }
      } else if (next > start && length < max_length &&
                 std::find(path.begin(), path.end(), next) == path.end()) {
        const Mode& m = sys.modes[static_cast<std::size_t>(sg.states[static_cast<std::size_t>(next)][0])];
        path.push_back(next);
        products.push_back(m.Phi * products.back());
        dfs();
        path.pop_back();
        products.pop_back();
      }
    }
  };
  dfs();
}

}  // namespace

CycleBound cycle_lower_bound(const SwitchedSystem& sys, const Constraints& c, int max_length) {
  const StateGraph sg = state_graph(sys, c);
  CycleBound best;
  for (std::size_t s = 0; s < sg.states.size(); ++s) search_cycles(sys, sg, static_cast<int>(s), max_length, best);
  return best;
}

namespace {

// The LMIs at a fixed rho.  Nodes get P_q >= I and P_q <= t I, t minimized; edges
// rho^2 P_a - Phi' P_b Phi >= margin I.  `node_of_edge` maps edges to nodes (common: all to 0).
struct LmiOutcome {
  bool feasible = false;
  std::vector<Eigen::MatrixXd> P;
  std::vector<double> edge_weight;  // infeasible: trace of the certificate's block per edge
  sdp::Info info;
};

LmiOutcome solve_lmis(const SwitchedSystem& sys, int nodes, const std::vector<Graph::Edge>& edges, double rho,
                      const AnalysisOptions& options) {
  lmi::Program prog;
  std::vector<lmi::MatrixVariable> P;
  const Eigen::Index n = sys.states;
  for (int q = 0; q < nodes; ++q) P.push_back(prog.symmetric(n, "P" + std::to_string(q)));
  const lmi::MatrixVariable t = prog.scalar("t");
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  for (int q = 0; q < nodes; ++q) {
    prog.add_psd(P[static_cast<std::size_t>(q)], 1.0, "P >= I");
    prog.add_psd(lmi::AffineMatrix(t) * I - P[static_cast<std::size_t>(q)], 0.0, "P <= t I");
  }
  const std::size_t first_edge = prog.constraints().size();  // the edge blocks follow the node blocks
  for (const Graph::Edge& e : edges) {
    const Eigen::MatrixXd& Phi = sys.modes[static_cast<std::size_t>(e.mode)].Phi;
    prog.add_psd(rho * rho * P[static_cast<std::size_t>(e.from)] - Phi.transpose() * P[static_cast<std::size_t>(e.to)] * Phi,
                 options.margin, "edge");
  }
  prog.minimize(t);
  sdp::Settings settings;
  settings.linear_solver = options.linear_solver;
  settings.max_iterations = 200;
  const sdp::Problem problem = prog.compile();
  const sdp::Result r = sdp::solve(problem, settings);
  LmiOutcome out;
  out.info = r.info;
  const bool ok = r.info.status == sdp::Status::solved || r.info.status == sdp::Status::solved_inaccurate;
  if (ok && r.solution.x.size() == prog.num_variables()) {
    lmi::Solution s;
    s.x = r.solution.x;
    for (const auto& p : P) out.P.push_back(s.value(p));
    // Confirm in double that every LMI holds (the solver's tolerance is not the claim).
    out.feasible = true;
    for (const auto& p : out.P) out.feasible = out.feasible && Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p).eigenvalues()(0) > 0.5;
    for (const Graph::Edge& e : edges) {
      const Eigen::MatrixXd& Phi = sys.modes[static_cast<std::size_t>(e.mode)].Phi;
      const Eigen::MatrixXd M = rho * rho * out.P[static_cast<std::size_t>(e.from)] -
                                Phi.transpose() * out.P[static_cast<std::size_t>(e.to)] * Phi;
      out.feasible = out.feasible && Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose())).eigenvalues()(0) > 0.0;
    }
  }
  const auto& cert = r.solution.primal_infeasibility_certificate;
  if (!out.feasible && cert.size() == prog.constraints().size()) {
    for (std::size_t k = 0; k < edges.size(); ++k) out.edge_weight.push_back(std::max(0.0, cert[first_edge + k].trace()));
  }
  return out;
}

double largest_singular_value(const SwitchedSystem& sys, const std::vector<Graph::Edge>& edges) {
  double s = 0.0;
  for (const Graph::Edge& e : edges) {
    s = std::max(s, Eigen::JacobiSVD<Eigen::MatrixXd>(sys.modes[static_cast<std::size_t>(e.mode)].Phi).singularValues()(0));
  }
  return s;
}

// Bisection for the smallest feasible rho in [lo, hi] (hi feasible by construction).
LyapunovResult bisect(const SwitchedSystem& sys, int nodes, const std::vector<Graph::Edge>& edges, double lo,
                      const AnalysisOptions& options, double rho_target, double known_feasible = -1.0) {
  const auto t0 = std::chrono::steady_clock::now();
  LyapunovResult res;
  res.blocks = 2 * nodes + static_cast<int>(edges.size());
  res.variables = nodes * sys.states * (sys.states + 1) / 2 + 1;
  if (edges.empty()) {
    res.feasible = true;
    res.rho = 0.0;
    res.P.assign(static_cast<std::size_t>(nodes), Eigen::MatrixXd::Identity(sys.states, sys.states));
    res.message = "no successions";
    return res;
  }
  auto attempt = [&](double rho) {
    LmiOutcome o = solve_lmis(sys, nodes, edges, rho, options);
    ++res.sdp_solves;
    res.sparse_schur = o.info.sparse_schur;
    return o;
  };
  if (rho_target > 0.0) {
    LmiOutcome o = attempt(rho_target);
    res.feasible = o.feasible;
    res.rho = rho_target;
    res.P = std::move(o.P);
    res.message = o.feasible ? "feasible at rho = " + std::to_string(rho_target)
                             : "infeasible at rho = " + std::to_string(rho_target) + " (" + sdp::to_string(o.info.status) + ")";
    res.seconds = seconds_since(t0);
    return res;
  }
  // With P = I every edge holds once rho exceeds the largest singular value (plus the margin).
  double hi = known_feasible > 0.0 ? known_feasible : 1.01 * largest_singular_value(sys, edges) + 1e-3;
  LmiOutcome best = attempt(hi);
  if (!best.feasible) {
    res.message = "not even feasible at rho = " + std::to_string(hi);
    res.seconds = seconds_since(t0);
    return res;
  }
  lo = std::max(0.0, lo);
  for (int step = 0; step < options.bisection_steps && hi - lo > options.rho_tolerance * std::max(1.0, hi); ++step) {
    const double mid = 0.5 * (lo + hi);
    LmiOutcome o = attempt(mid);
    if (o.feasible) {
      hi = mid;
      best = std::move(o);
    } else {
      lo = mid;
    }
  }
  res.feasible = true;
  res.rho = hi;
  res.P = std::move(best.P);
  res.message = "smallest feasible rho " + std::to_string(hi) + " (bisection to " + std::to_string(options.rho_tolerance) + ")";
  res.seconds = seconds_since(t0);
  return res;
}

}  // namespace

double edge_perturbation(const Eigen::MatrixXd& P_to, const Eigen::MatrixXd& Phi, double radius) {
  // |D' P Phi + Phi' P D + D' P D|_2 <= |P|_2 |D|_2 (2 |Phi|_2 + |D|_2) with |P|_2 <= sum|P|,
  // |Phi|_2 <= sum|Phi| and |D|_2 <= |D|_F <= n r (docs/certificate-format.md, "edge-lmi").
  const double n = static_cast<double>(Phi.rows());
  return P_to.cwiseAbs().sum() * n * radius * (2.0 * Phi.cwiseAbs().sum() + n * radius);
}

EdgeSlack edge_slack(const SwitchedSystem& sys, const Graph& graph, const std::vector<Eigen::MatrixXd>& P, double rho) {
  EdgeSlack room{std::numeric_limits<double>::infinity(), 0.0};
  for (const Graph::Edge& e : graph.edges) {
    const Mode& m = sys.modes[static_cast<std::size_t>(e.mode)];
    const Eigen::MatrixXd& Pb = P[static_cast<std::size_t>(e.to)];
    const Eigen::MatrixXd M = rho * rho * P[static_cast<std::size_t>(e.from)] - m.Phi.transpose() * Pb * m.Phi;
    const double delta = edge_perturbation(Pb, m.Phi, m.radius);
    room.largest_perturbation = std::max(room.largest_perturbation, delta);
    room.slack = std::min(room.slack, Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (M + M.transpose())).eigenvalues()(0) - delta);
  }
  return room;
}

LyapunovResult common_lyapunov(const SwitchedSystem& sys, const Graph& graph, const AnalysisOptions& options) {
  std::set<int> modes;
  for (const Graph::Edge& e : graph.edges) modes.insert(e.mode);
  std::vector<Graph::Edge> edges;
  for (int m : modes) edges.push_back({0, m, 0});
  return bisect(sys, 1, edges, 0.0, options, -1.0);
}

LyapunovResult graph_lyapunov(const SwitchedSystem& sys, const Graph& graph, const AnalysisOptions& options,
                              double rho_target) {
  return bisect(sys, static_cast<int>(graph.nodes.size()), graph.edges, 0.0, options, rho_target);
}

StabilityAnalysis analyze(const SwitchedSystem& sys, const Constraints& constraints, const AnalysisOptions& options,
                          bool run_common, double known_feasible) {
  StabilityAnalysis a;
  const Graph g = succession_graph(sys, constraints);
  auto t0 = std::chrono::steady_clock::now();
  a.lower = cycle_lower_bound(sys, constraints, options.cycle_length);
  a.seconds_cycles = seconds_since(t0);
  if (run_common) a.common = common_lyapunov(sys, g, options);
  a.graph = bisect(sys, static_cast<int>(g.nodes.size()), g.edges, a.lower.rho, options, -1.0, known_feasible);
  return a;
}

namespace {

std::string describe_cycle(const SwitchedSystem& sys, const CycleBound& c) {
  std::ostringstream os;
  for (std::size_t k = 0; k < c.modes.size(); ++k) os << (k ? " -> " : "") << sys.modes[static_cast<std::size_t>(c.modes[k])].id;
  os << " (rho^(1/k) = " << c.rho << ")";
  return os.str();
}

// Gives mode `id` a Lyapunov class of its own, so that forbidding one of its successions
// removes an edge from the graph instead of merging it away.
void isolate(SwitchedSystem& sys, int mode) {
  Mode& m = sys.modes[static_cast<std::size_t>(mode)];
  const std::string base = sys.class_names[static_cast<std::size_t>(m.lyapunov_class)];
  int same = 0;
  for (const Mode& o : sys.modes) same += o.lyapunov_class == m.lyapunov_class ? 1 : 0;
  if (same <= 1) return;
  m.lyapunov_class = static_cast<int>(sys.class_names.size());
  sys.class_names.push_back(base + " / after primitive " + std::to_string(m.id));
}

}  // namespace

Pruning prune(const SwitchedSystem& input, const PruneOptions& options,
              const std::function<void(const std::string&)>& progress) {
  SwitchedSystem sys = input;
  // A class shared by both directions would have to serve both sides of every direction change;
  // the dwell counter is per direction, so the classes are split by direction first.
  {
    std::map<std::pair<int, int>, int> split;
    std::vector<std::string> names;
    for (Mode& m : sys.modes) {
      const auto [it, inserted] = split.try_emplace({m.lyapunov_class, m.direction}, static_cast<int>(names.size()));
      if (inserted) names.push_back(sys.class_names.at(static_cast<std::size_t>(m.lyapunov_class)));
      m.lyapunov_class = it->second;
    }
    sys.class_names = names;
  }
  Pruning pr;
  auto say = [&](const std::string& line) {
    pr.log.push_back(line);
    if (progress) progress(line);
  };
  const double target = options.target_rho;
  auto feasible_at_target = [&](const Constraints& c) {
    const CycleBound lb = cycle_lower_bound(sys, c, options.analysis.cycle_length);
    if (lb.rho >= target) return std::make_pair(false, lb);
    const LyapunovResult r = graph_lyapunov(sys, succession_graph(sys, c), options.analysis, target);
    return std::make_pair(r.feasible, lb);
  };
  pr.before = analyze(sys, options.initial, options.analysis, true);
  say("unconstrained: lower bound " + std::to_string(pr.before.lower.rho) + " (cycle " + describe_cycle(sys, pr.before.lower) +
      "), graph MLF rho " + (pr.before.graph.feasible ? std::to_string(pr.before.graph.rho) : std::string("infeasible")) +
      ", CQLF rho " + (pr.before.common.feasible ? std::to_string(pr.before.common.rho) : std::string("infeasible")));
  Constraints c = options.initial;
  bool done = pr.before.graph.feasible && pr.before.graph.rho < target;
  if (!done) {
    // 1. A minimum dwell between direction changes, smallest first (1 is no constraint).
    bool two_directions = false;
    for (const Mode& m : sys.modes) two_directions = two_directions || m.direction != sys.modes.front().direction;
    for (int N = 2; two_directions && N <= options.max_min_dwell && !done; ++N) {
      Constraints t = c;
      t.min_dwell = N;
      const auto [ok, lb] = feasible_at_target(t);
      say("min_dwell " + std::to_string(N) + ": lower bound " + std::to_string(lb.rho) + (ok ? ", graph LMI feasible" : ", not enough"));
      if (ok) {
        c = t;
        done = true;
      }
    }
  }
  // 2. Forbid successions on the worst cycle, one at a time.
  for (int round = 0; !done && round < options.max_rounds; ++round) {
    const CycleBound lb = cycle_lower_bound(sys, c, options.analysis.cycle_length);
    if (lb.modes.empty()) break;
    int victim_from = -1, victim_to = -1;
    if (lb.rho >= target) {
      // The succession on the cycle with the largest two-step gain |Phi_j Phi_i|.
      double worst = -1.0;
      for (std::size_t k = 0; k < lb.modes.size(); ++k) {
        const int i = lb.modes[k], j = lb.modes[(k + 1) % lb.modes.size()];
        const double gain = (sys.modes[static_cast<std::size_t>(j)].Phi * sys.modes[static_cast<std::size_t>(i)].Phi).norm();
        if (gain > worst) {
          worst = gain;
          victim_from = i;
          victim_to = j;
        }
      }
      if (lb.modes.size() == 1) {
        // A mode whose own repetition is unstable: it may not follow itself.
        say("primitive " + std::to_string(sys.modes[static_cast<std::size_t>(victim_from)].id) + " is unstable repeated: " + describe_cycle(sys, lb));
      }
    } else {
      // The lower bound is fine but the LMI is not: the edge carrying the infeasibility
      // certificate's weight names the succession.
      const Graph g = succession_graph(sys, c);
      const LmiOutcome o = solve_lmis(sys, static_cast<int>(g.nodes.size()), g.edges, target, options.analysis);
      if (o.feasible) {
        done = true;
        break;
      }
      if (o.edge_weight.empty()) {
        pr.reason = "the graph LMI is neither feasible nor proved infeasible at rho = " + std::to_string(target);
        break;
      }
      const std::size_t k = static_cast<std::size_t>(std::max_element(o.edge_weight.begin(), o.edge_weight.end()) - o.edge_weight.begin());
      const Graph::Edge& e = g.edges[k];
      victim_to = e.mode;
      // A predecessor of that node's class that admits the mode.
      for (std::size_t i = 0; i < sys.modes.size() && victim_from < 0; ++i) {
        const Mode& mi = sys.modes[i];
        if (mi.lyapunov_class == g.nodes[static_cast<std::size_t>(e.from)].lyapunov_class && allowed(c, mi.id) &&
            mi.end_vertex == sys.modes[static_cast<std::size_t>(e.mode)].start_vertex && !forbidden(c, mi.id, sys.modes[static_cast<std::size_t>(e.mode)].id)) {
          victim_from = static_cast<int>(i);
        }
      }
      if (victim_from < 0) {
        pr.reason = "no succession to forbid found for an infeasible edge";
        break;
      }
    }
    const int from_id = sys.modes[static_cast<std::size_t>(victim_from)].id, to_id = sys.modes[static_cast<std::size_t>(victim_to)].id;
    c.forbidden.push_back({from_id, to_id});
    isolate(sys, victim_from);
    say("forbid " + std::to_string(from_id) + " -> " + std::to_string(to_id) + " (cycle " + describe_cycle(sys, lb) + ")");
    const auto [ok, lb2] = feasible_at_target(c);
    done = ok;
  }
  pr.constraints = c;
  pr.after = analyze(sys, c, options.analysis, false, done ? target : -1.0);
  pr.certified = pr.after.graph.feasible && pr.after.graph.rho < target;
  if (pr.certified) {
    // The certificate's rho sits halfway between the bisection's and the target, so that its
    // LMIs have slack for the maps' radii and the rounding of P to the recorded doubles.
    const double rho = pr.after.graph.rho + 0.5 * (target - pr.after.graph.rho);
    const Graph g = succession_graph(sys, c);
    AnalysisOptions strict = options.analysis;
    // The edge LMIs must also absorb what the maps' radii can change (edge_perturbation): the
    // margin is raised until the solution clears it, at most a few times.
    for (int attempt = 0; attempt < 4; ++attempt) {
      pr.certificate = graph_lyapunov(sys, g, strict, rho);
      if (!pr.certificate.feasible) break;
      const EdgeSlack room = edge_slack(sys, g, pr.certificate.P, rho);
      if (room.slack > 0.0) break;
      strict.margin = std::max(2.0 * strict.margin, 4.0 * room.largest_perturbation);
      say("the maps' radii need an edge margin of " + std::to_string(room.largest_perturbation) + ": solving again with " +
          std::to_string(strict.margin));
      pr.certificate.feasible = false;
    }
    pr.certified = pr.certificate.feasible;
    if (!pr.certified) pr.reason = "the graph LMI is infeasible at the certificate's rho " + std::to_string(rho);
  }
  if (!pr.certified && pr.reason.empty()) {
    pr.reason = "no constraints found within " + std::to_string(options.max_rounds) + " rounds that make the graph LMI feasible below rho = " + std::to_string(target);
  }
  say(pr.certified ? "certified: graph MLF rho " + std::to_string(pr.after.graph.rho) + " with " + std::to_string(c.forbidden.size()) +
                         " forbidden successions, min_dwell " + std::to_string(c.min_dwell)
                   : "not certified: " + pr.reason);
  pr.system = sys;
  return pr;
}

}  // namespace trailercert::hybrid
