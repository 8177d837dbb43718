// Hybrid certificates ("trailercert-hybrid-certificate" v1, docs/certificate-format.md, "Hybrid
// certificates"): the switched linear system x_{k+1} = Phi_j x_k on a lattice's primitives
// (modes), the planner's rules, and a graph Lyapunov function with one P per node (class, run).
// Decoding is strict (every failure is malformed); the claims "rho", "lyapunov", "graph" and
// "edge-lmi" are decided exactly (GMP), in that order.
#include <algorithm>
#include <climits>
#include <cstdint>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "check_internal.hpp"
#include "exact.hpp"
#include "trailercert/certificate_format.hpp"

namespace trailercert::check::detail {

using certificate::FormatError;
using nlohmann::json;

constexpr long long kMaxStates = 12, kMaxDwell = 1000;
constexpr std::size_t kMaxModes = 100000, kMaxNodes = 100000;
constexpr std::size_t kMaxEdges = 10'000'000;  // candidate successions (docs/certificate-format.md §11)

// An exact square matrix (row-major), its entries' least common denominator d, the integers
// d * entries, and the sum of the entries' absolute values.
struct ExactMatrix {
  Rationals q;
  mpz_class d;
  std::vector<mpz_class> z;
  mpq_class abs_sum;
};

struct HybridMode {
  int id = 0, direction = 1, start = 0, end = 0, cls = 0;
  ExactMatrix Phi;
  mpq_class radius;
};

struct HybridNode {
  int cls = 0, run = 1;
  ExactMatrix P;
};

struct Hybrid {
  std::string vehicle;
  std::size_t n = 0;
  std::vector<HybridMode> modes;
  std::size_t classes = 0;
  std::vector<bool> allowed;                                 // by mode index
  std::set<std::pair<std::size_t, std::size_t>> forbidden;  // (mode index i, mode index j)
  int min_dwell = 0;
  mpq_class rho, margin_P, margin_edges;
  std::vector<HybridNode> nodes;
  std::map<std::pair<int, int>, std::size_t> node_of;  // (class, run) -> index in nodes
};

namespace {

// A JSON integer from lo to hi (a fraction, an exponent or a value out of range is malformed).
int int_at(const json& v, const std::string& path, long long lo, long long hi) {
  if (!v.is_number_integer()) throw FormatError(path, std::string("must be an integer, not ") + v.type_name());
  bool ok = false;
  if (v.is_number_unsigned()) {
    const std::uint64_t u = v.get<std::uint64_t>();
    ok = u <= static_cast<std::uint64_t>(hi) && static_cast<long long>(u) >= lo;
  } else {
    const std::int64_t s = v.get<std::int64_t>();
    ok = s >= lo && s <= hi;
  }
  if (!ok) throw FormatError(path, v.dump() + " is not an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
  return static_cast<int>(v.get<std::int64_t>());
}

int class_at(const json& v, const std::string& path, std::size_t classes) {
  const int c = int_at(v, path, 0, INT_MAX);
  if (static_cast<std::size_t>(c) >= classes) {
    throw FormatError(path, "class " + std::to_string(c) + " does not exist (\"classes\" has " + std::to_string(classes) + ")");
  }
  return c;
}

const json& list_at(const json& v, const std::string& path, std::size_t max) {
  if (array_at(v, path, 0).size() > max) {
    throw FormatError(path, std::to_string(v.size()) + " elements; at most " + std::to_string(max) + " are accepted");
  }
  return v;
}

mpq_class nonnegative_at(const json& v, const std::string& path) {
  mpq_class q = exact_at(v, path);
  if (sgn(q) < 0) throw FormatError(path, "must be >= 0, not " + number_text(q));
  return q;
}

ExactMatrix exact_matrix(const json& v, const std::string& path, std::size_t n) {
  ExactMatrix m;
  matrix_at(v, path, n, n, m.q);
  m.d = limited_denominator(m.q, path);
  m.z = scaled_to_integers(m.q, m.d);
  for (const mpq_class& x : m.q) m.abs_sum += abs(x);
  return m;
}

std::string node_text(int cls, int run) {
  return "node (class " + std::to_string(cls) + ", run " + std::to_string(run) + ")";
}

}  // namespace

bool is_hybrid(const json& doc) {
  if (!doc.is_object()) return false;
  const auto it = doc.find("format");
  return it != doc.end() && it->is_string() && it->get_ref<const std::string&>() == kHybridFormatName;
}

std::shared_ptr<const Hybrid> decode_hybrid(const json& doc) {
  auto h = std::make_shared<Hybrid>();
  const int version = integer_at(member(doc, "format_version", ""), "format_version");
  if (version != kHybridFormatVersion) {
    throw FormatError("format_version", "unknown version " + std::to_string(version) + " (this checker reads version " +
                                            std::to_string(kHybridFormatVersion) + " of \"" + kHybridFormatName + "\")");
  }
  h->vehicle = text_at(member(member(doc, "vehicle", ""), "name", "vehicle"), "vehicle.name");
  h->n = static_cast<std::size_t>(int_at(member(doc, "states", ""), "states", 1, kMaxStates));
  const json& classes = array_at(member(doc, "classes", ""), "classes", 0);
  for (std::size_t i = 0; i < classes.size(); ++i) text_at(classes[i], item("classes", i));
  h->classes = classes.size();

  const json& modes = list_at(member(doc, "modes", ""), "modes", kMaxModes);
  if (modes.empty()) throw FormatError("modes", "needs at least one mode");
  std::map<int, std::size_t> index;  // mode id -> index in modes
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const std::string path = item("modes", i);
    const json& m = modes[i];
    HybridMode mode;
    mode.id = int_at(member(m, "id", path), child(path, "id"), 0, INT_MAX);
    if (const auto [it, fresh] = index.emplace(mode.id, i); !fresh) {
      throw FormatError(child(path, "id"), "repeats the id " + std::to_string(mode.id) + " of modes[" + std::to_string(it->second) + "]");
    }
    const std::string& direction = text_at(member(m, "direction", path), child(path, "direction"));
    if (direction != "forward" && direction != "backward") {
      throw FormatError(child(path, "direction"), "\"" + direction + "\" is neither \"forward\" nor \"backward\"");
    }
    mode.direction = direction == "forward" ? 1 : -1;
    mode.start = int_at(member(m, "start_vertex", path), child(path, "start_vertex"), 0, INT_MAX);
    mode.end = int_at(member(m, "end_vertex", path), child(path, "end_vertex"), 0, INT_MAX);
    mode.cls = class_at(member(m, "class", path), child(path, "class"), h->classes);
    nonnegative_at(member(m, "length", path), child(path, "length"));  // informational, but well formed
    mode.Phi = exact_matrix(member(m, "Phi", path), child(path, "Phi"), h->n);
    mode.radius = nonnegative_at(member(m, "radius", path), child(path, "radius"));
    h->modes.push_back(std::move(mode));
  }
  auto mode_at = [&](const json& v, const std::string& path) {
    const int id = int_at(v, path, 0, INT_MAX);
    const auto it = index.find(id);
    if (it == index.end()) throw FormatError(path, std::to_string(id) + " is not the id of a mode");
    return it->second;
  };

  const json& constraints = member(doc, "constraints", "");
  const std::string allowed_path = "constraints.allowed_primitives", forbidden_path = "constraints.forbidden_successions";
  const json& allowed = array_at(member(constraints, "allowed_primitives", "constraints"), allowed_path, 0);
  h->allowed.assign(h->modes.size(), false);
  for (std::size_t i = 0; i < allowed.size(); ++i) {
    const std::size_t k = mode_at(allowed[i], item(allowed_path, i));
    if (h->allowed[k]) throw FormatError(item(allowed_path, i), "repeats mode id " + std::to_string(h->modes[k].id));
    h->allowed[k] = true;
  }
  const json& forbidden = array_at(member(constraints, "forbidden_successions", "constraints"), forbidden_path, 0);
  for (std::size_t i = 0; i < forbidden.size(); ++i) {
    const std::string path = item(forbidden_path, i);
    array_at(forbidden[i], path, 2);
    if (!h->forbidden.emplace(mode_at(forbidden[i][0], item(path, 0)), mode_at(forbidden[i][1], item(path, 1))).second) {
      throw FormatError(path, "repeats a forbidden succession");
    }
  }
  h->min_dwell = int_at(member(constraints, "min_dwell", "constraints"), "constraints.min_dwell", 0, kMaxDwell);

  const json& lyapunov = member(doc, "lyapunov", "");
  h->rho = exact_at(member(lyapunov, "rho", "lyapunov"), "lyapunov.rho");
  h->margin_P = exact_at(member(lyapunov, "margin_P", "lyapunov"), "lyapunov.margin_P");
  h->margin_edges = exact_at(member(lyapunov, "margin_edges", "lyapunov"), "lyapunov.margin_edges");
  const json& nodes = list_at(member(lyapunov, "nodes", "lyapunov"), "lyapunov.nodes", kMaxNodes);
  for (std::size_t q = 0; q < nodes.size(); ++q) {
    const std::string path = item("lyapunov.nodes", q);
    HybridNode node;
    node.cls = class_at(member(nodes[q], "class", path), child(path, "class"), h->classes);
    node.run = int_at(member(nodes[q], "run", path), child(path, "run"), 1, INT_MAX);
    if (const auto [it, fresh] = h->node_of.emplace(std::make_pair(node.cls, node.run), q); !fresh) {
      throw FormatError(path, "repeats " + node_text(node.cls, node.run) + " of lyapunov.nodes[" + std::to_string(it->second) + "]");
    }
    node.P = exact_matrix(member(nodes[q], "P", path), child(path, "P"), h->n);
    h->nodes.push_back(std::move(node));
  }
  return h;
}

namespace {

// An admitted succession reduced to what its LMI depends on: node a = (class, run) before,
// mode j (an index), node b after.
struct Edge {
  int cls_a = 0, run_a = 0;
  std::size_t j = 0;
  int cls_b = 0, run_b = 0;
  auto key() const { return std::tie(cls_a, run_a, j, cls_b, run_b); }
  bool operator<(const Edge& o) const { return key() < o.key(); }
  bool operator==(const Edge& o) const { return key() == o.key(); }
};

// Every (a, j, b) of an admitted succession (i, j, r), sorted.  The allowed modes i that end at
// a vertex are grouped by (class, direction), which is all the rules look at besides the
// forbidden pairs, so the work is the groups times the modes leaving the vertex (times the run
// counters), plus one test per forbidden pair.
std::vector<Edge> admitted_edges(const Hybrid& h) {
  const int cap = std::max(h.min_dwell, 1);
  std::map<std::tuple<int, int, int>, std::vector<std::size_t>> into;  // (end vertex, class, direction) -> modes
  std::map<int, std::vector<std::size_t>> from;                         // start vertex -> modes
  for (std::size_t i = 0; i < h.modes.size(); ++i) {
    if (!h.allowed[i]) continue;
    const HybridMode& m = h.modes[i];
    into[{m.end, m.cls, m.direction}].push_back(i);
    from[m.start].push_back(i);
  }
  // The work is bounded before any edge is made: a small file (many modes on one vertex, a large
  // min_dwell) could otherwise ask for billions of edges.
  std::size_t count = 0;
  for (const auto& [key, group] : into) {
    const auto out = from.find(std::get<0>(key));
    if (out != from.end()) count += out->second.size() * static_cast<std::size_t>(cap);
    if (count > kMaxEdges) {
      throw FormatError("constraints", "the rules admit more than " + std::to_string(kMaxEdges) +
                                           " successions (classes x modes x run counters); the limit keeps checking bounded");
    }
  }
  std::vector<Edge> edges;
  for (const auto& [key, group] : into) {
    const auto& [vertex, cls, direction] = key;
    const auto out = from.find(vertex);
    if (out == from.end()) continue;
    for (const std::size_t j : out->second) {
      const auto blocked = [&h, j](std::size_t i) { return h.forbidden.count({i, j}) > 0; };
      if (std::all_of(group.begin(), group.end(), blocked)) continue;
      const HybridMode& mj = h.modes[j];
      if (mj.direction != direction) {
        // Needs r >= min_dwell when min_dwell > 0, so r = cap; with min_dwell = 0, r = 1 = cap.
        edges.push_back({cls, cap, j, mj.cls, 1});
      } else {
        for (int r = 1; r <= cap; ++r) edges.push_back({cls, r, j, mj.cls, std::min(r + 1, cap)});
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  return edges;
}

std::optional<ClaimFailure> check_rho(const Hybrid& h) {
  if (sgn(h.rho) > 0 && h.rho < 1) return std::nullopt;
  return ClaimFailure{"rho", "lyapunov.rho", "the contraction factor must satisfy 0 < rho < 1; it is " + number_text(h.rho)};
}

std::optional<ClaimFailure> check_nodes(const Hybrid& h) {
  if (sgn(h.margin_P) <= 0) {
    return ClaimFailure{"lyapunov", "lyapunov.margin_P", "the margin must be > 0; it is " + number_text(h.margin_P)};
  }
  const std::size_t n = h.n;
  for (std::size_t q = 0; q < h.nodes.size(); ++q) {
    const HybridNode& node = h.nodes[q];
    const Rationals& P = node.P.q;
    const std::string path = item("lyapunov.nodes", q) + ".P";
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (P[i * n + j] == P[j * n + i]) continue;
        return ClaimFailure{"lyapunov", path + "[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                            "P of " + node_text(node.cls, node.run) + " is not symmetric: " + number_text(P[i * n + j]) +
                                " != P[" + std::to_string(j) + "][" + std::to_string(i) + "] = " + number_text(P[j * n + i])};
      }
    }
    Rationals shifted = P;
    for (std::size_t i = 0; i < n; ++i) shifted[i * n + i] -= h.margin_P;
    if (const auto pivot = first_nonpositive_pivot(shifted, n)) {
      return ClaimFailure{"lyapunov", path,
                          "P - margin_P I of " + node_text(node.cls, node.run) + " is not positive definite: pivot " +
                              std::to_string(pivot->index) + " of its exact LDL^T is " + number_text(pivot->value)};
    }
  }
  return std::nullopt;
}

std::optional<ClaimFailure> check_graph(const Hybrid& h, const std::vector<Edge>& edges) {
  for (const Edge& e : edges) {
    for (const auto& [cls, run] : {std::make_pair(e.cls_a, e.run_a), std::make_pair(e.cls_b, e.run_b)}) {
      if (h.node_of.count({cls, run})) continue;
      return ClaimFailure{"graph", node_text(cls, run),
                          "mode " + std::to_string(h.modes[e.j].id) + " after " + node_text(e.cls_a, e.run_a) + " into " +
                              node_text(e.cls_b, e.run_b) + " is admitted, but lyapunov.nodes has no " + node_text(cls, run)};
    }
  }
  return std::nullopt;
}

// rho^2 P_a - Phi' P_b Phi - s I > 0 with s = margin_edges + delta for every edge.  In integers:
// with Pa_z = dPa P_a, Pb_z = dPb P_b, Phi_z = dPhi Phi, T = Phi_z' Pb_z Phi_z, rho^2 = rn / rd
// and s = sn / sd, the matrix times S = rd dPa dPhi^2 dPb sd is
//   N = (rn dPhi^2 dPb sd) Pa_z - (rd dPa sd) T - (rd dPa dPhi^2 dPb sn) I.
std::optional<ClaimFailure> check_edges(const Hybrid& h, const std::vector<Edge>& edges) {
  if (sgn(h.margin_edges) <= 0) {
    return ClaimFailure{"edge-lmi", "lyapunov.margin_edges", "the margin must be > 0; it is " + number_text(h.margin_edges)};
  }
  const std::size_t n = h.n;
  const mpq_class rho2 = h.rho * h.rho;
  struct After {  // what depends on (mode j, node b) only
    std::vector<mpz_class> T;
    mpq_class delta, s;
  };
  std::map<std::pair<std::size_t, std::size_t>, After> cache;
  std::vector<mpz_class> PbPhi(n * n), N(n * n);
  for (const Edge& e : edges) {
    const HybridNode& a = h.nodes[h.node_of.at({e.cls_a, e.run_a})];
    const std::size_t b_index = h.node_of.at({e.cls_b, e.run_b});
    const HybridNode& b = h.nodes[b_index];
    const HybridMode& m = h.modes[e.j];
    const auto [it, fresh] = cache.try_emplace({e.j, b_index});
    After& t = it->second;
    if (fresh) {
      // ||D' P Phi + Phi' P D + D' P D||_2 <= sum|P| n r (2 sum|Phi| + n r) for |D_kl| <= r.
      const mpq_class nr = mpq_class(static_cast<unsigned long>(n)) * m.radius;
      t.delta = b.P.abs_sum * nr * (2 * m.Phi.abs_sum + nr);
      t.s = h.margin_edges + t.delta;
      const std::vector<mpz_class>&Pz = b.P.z, &F = m.Phi.z;
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t k = 0; k < n; ++k) {
          mpz_class s = 0;
          for (std::size_t l = 0; l < n; ++l) s += Pz[i * n + l] * F[l * n + k];
          PbPhi[i * n + k] = std::move(s);
        }
      }
      t.T.assign(n * n, mpz_class(0));
      for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = 0; j <= i; ++j) {
          mpz_class s = 0;
          for (std::size_t k = 0; k < n; ++k) s += F[k * n + i] * PbPhi[k * n + j];
          t.T[i * n + j] = t.T[j * n + i] = std::move(s);
        }
      }
    }
    const mpz_class after = m.Phi.d * m.Phi.d * b.P.d;  // dPhi^2 dPb
    const mpz_class f_a = rho2.get_num() * after * t.s.get_den();
    const mpz_class f_T = rho2.get_den() * a.P.d * t.s.get_den();
    const mpz_class f_I = rho2.get_den() * a.P.d * after * t.s.get_num();
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j <= i; ++j) N[i * n + j] = N[j * n + i] = f_a * a.P.z[i * n + j] - f_T * t.T[i * n + j];
      N[i * n + i] -= f_I;
    }
    if (const auto pivot = first_nonpositive_pivot_scaled(N, n, rho2.get_den() * a.P.d * after * t.s.get_den())) {
      return ClaimFailure{"edge-lmi", "edge: mode " + std::to_string(m.id) + " after " + node_text(e.cls_a, e.run_a),
                          "rho^2 P_a - Phi' P_b Phi - (margin_edges + delta) I, with P_b of " + node_text(e.cls_b, e.run_b) +
                              " and delta = " + number_text(t.delta) + ", is not positive definite: pivot " +
                              std::to_string(pivot->index) + " of its exact LDL^T is " + number_text(pivot->value)};
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<ClaimFailure> check_hybrid(const Hybrid& h, Result& r) {
  r.vehicle = h.vehicle;
  r.direction = "hybrid";
  r.states = h.n;
  r.modes = h.modes.size();
  r.nodes = h.nodes.size();
  const std::vector<Edge> edges = admitted_edges(h);  // FormatError above kMaxEdges
  r.edges = edges.size();
  if (auto failure = check_rho(h)) return failure;
  if (auto failure = check_nodes(h)) return failure;
  if (auto failure = check_graph(h, edges)) return failure;
  return check_edges(h, edges);
}

}  // namespace trailercert::check::detail
