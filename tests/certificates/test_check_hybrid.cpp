// The checker on hybrid certificates ("trailercert-hybrid-certificate"): small switched systems
// made by hand, with a graph Lyapunov function the test builds itself (the sum over all admitted
// futures, verified in double with a factor-2 slack on both margins), are accepted; one mutation
// at a time is rejected with the claim it breaks, or is malformed with the JSON path.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "trailercert/certificate_format.hpp"
#include "trailercert/check.hpp"

namespace trailercert::check {
namespace {

using nlohmann::json;
using Matrix = std::vector<double>;  // n x n, row-major
using NodeKey = std::pair<int, int>;  // (class, run)

std::string hex(double x) { return certificate::hex_float(x); }

Matrix identity(std::size_t n) {
  Matrix I(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) I[i * n + i] = 1.0;
  return I;
}
Matrix multiply(const Matrix& A, const Matrix& B, std::size_t n) {
  Matrix C(n * n, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j = 0; j < n; ++j) C[i * n + j] += A[i * n + k] * B[k * n + j];
  return C;
}
Matrix transpose(const Matrix& A, std::size_t n) {
  Matrix T(n * n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j) T[j * n + i] = A[i * n + j];
  return T;
}
Matrix congruence(const Matrix& Phi, const Matrix& P, std::size_t n) {  // Phi' P Phi
  return multiply(transpose(Phi, n), multiply(P, Phi, n), n);
}
double abs_sum(const Matrix& A) {
  double s = 0.0;
  for (double x : A) s += std::abs(x);
  return s;
}
// Positive definite in double (LDL^T of the lower triangle, every pivot > 0).
bool positive_definite(Matrix M, std::size_t n) {
  for (std::size_t k = 0; k < n; ++k) {
    if (!(M[k * n + k] > 0.0)) return false;
    for (std::size_t i = k + 1; i < n; ++i) {
      const double l = M[i * n + k] / M[k * n + k];
      for (std::size_t j = k + 1; j <= i; ++j) M[i * n + j] -= l * M[j * n + k];
    }
  }
  return true;
}

struct ModeSpec {
  int id = 0, direction = 1, start = 0, end = 0, cls = 0;
  Matrix Phi;
  double radius = std::ldexp(1.0, -40);
};

struct System {
  std::size_t n = 2;
  std::vector<ModeSpec> modes;
  std::size_t classes = 1;
  std::vector<int> allowed;  // mode ids
  std::vector<std::array<int, 2>> forbidden;
  int min_dwell = 0;
  double rho = 0.9;
};

struct Edge {
  NodeKey a;
  std::size_t j;
  NodeKey b;
  bool operator<(const Edge& o) const { return std::tie(a, j, b) < std::tie(o.a, o.j, o.b); }
};

// The rules, read directly: every admitted succession (i, j, r) and its (node before, mode, node after).
std::set<Edge> successions(const System& s) {
  const int cap = std::max(s.min_dwell, 1);
  auto allowed = [&](int id) { return std::find(s.allowed.begin(), s.allowed.end(), id) != s.allowed.end(); };
  std::set<Edge> edges;
  for (const ModeSpec& mi : s.modes) {
    for (std::size_t j = 0; j < s.modes.size(); ++j) {
      const ModeSpec& mj = s.modes[j];
      if (!allowed(mi.id) || !allowed(mj.id) || mi.end != mj.start) continue;
      if (std::find(s.forbidden.begin(), s.forbidden.end(), std::array<int, 2>{mi.id, mj.id}) != s.forbidden.end()) continue;
      for (int r = 1; r <= cap; ++r) {
        int next = std::min(r + 1, cap);
        if (mj.direction != mi.direction) {
          if (s.min_dwell != 0 && r < s.min_dwell) continue;
          next = 1;
        }
        edges.insert({{mi.cls, r}, j, {mj.cls, next}});
      }
    }
  }
  return edges;
}

std::set<NodeKey> needed_nodes(const std::set<Edge>& edges) {
  std::set<NodeKey> nodes;
  for (const Edge& e : edges) nodes.insert({e.a, e.b});
  return nodes;
}

double perturbation(const Matrix& Pb, const ModeSpec& m, std::size_t n) {
  const double nr = static_cast<double>(n) * m.radius;
  return abs_sum(Pb) * nr * (2.0 * abs_sum(m.Phi) + nr);
}

// P_a = I + rho^-2 sum over the edges (a, j, b) of Phi_j' P_b Phi_j: the sum over all admitted
// futures from a, when it converges.  Then rho^2 P_a - Phi_j' P_b Phi_j >= rho^2 I on every edge.
std::map<NodeKey, Matrix> path_sum(const System& s, const std::set<Edge>& edges) {
  const std::size_t n = s.n;
  std::map<NodeKey, Matrix> P;
  for (const NodeKey& q : needed_nodes(edges)) P[q] = identity(n);
  for (int iteration = 0; iteration < 5000; ++iteration) {
    std::map<NodeKey, Matrix> next;
    for (const auto& [q, _] : P) next[q] = identity(n);
    for (const Edge& e : edges) {
      const Matrix T = congruence(s.modes[e.j].Phi, P.at(e.b), n);
      for (std::size_t k = 0; k < n * n; ++k) next[e.a][k] += T[k] / (s.rho * s.rho);
    }
    P = std::move(next);
  }
  for (auto& [q, M] : P) {  // exactly symmetric
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < i; ++j) M[j * n + i] = M[i * n + j];
  }
  return P;
}

// The largest 2^-k (k <= 80) whose double passes `holds`; 0 when none does.
double margin(const std::function<bool(double)>& holds) {
  for (int k = 0; k <= 80; ++k) {
    if (holds(2.0 * std::ldexp(1.0, -k))) return std::ldexp(1.0, -k);
  }
  return 0.0;
}

json hex_matrix(const Matrix& M, std::size_t n) {
  json rows = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    json row = json::array();
    for (std::size_t j = 0; j < n; ++j) row.push_back(hex(M[i * n + j]));
    rows.push_back(row);
  }
  return rows;
}

json document(const System& s, const std::map<NodeKey, Matrix>& P, double margin_P, double margin_edges);

// The certificate of `s` with the Lyapunov matrices `P`: margins half of what passes in double.
json certificate(const System& s, const std::map<NodeKey, Matrix>& P) {
  const std::size_t n = s.n;
  const std::set<Edge> edges = successions(s);
  const double margin_P = margin([&](double t) {
    return std::all_of(P.begin(), P.end(), [&](const auto& q) {
      Matrix M = q.second;
      for (std::size_t i = 0; i < n; ++i) M[i * n + i] -= t;
      return positive_definite(M, n);
    });
  });
  const double margin_edges = margin([&](double t) {
    return std::all_of(edges.begin(), edges.end(), [&](const Edge& e) {
      const Matrix& Pa = P.at(e.a);
      const Matrix& Pb = P.at(e.b);
      const Matrix T = congruence(s.modes[e.j].Phi, Pb, n);
      const double shift = t + perturbation(Pb, s.modes[e.j], n);
      Matrix M(n * n);
      for (std::size_t k = 0; k < n * n; ++k) M[k] = s.rho * s.rho * Pa[k] - T[k];
      for (std::size_t i = 0; i < n; ++i) M[i * n + i] -= shift;
      return positive_definite(M, n);
    });
  });
  EXPECT_GT(margin_P, 0.0) << "the test's P matrices are not positive definite";
  EXPECT_GT(margin_edges, 0.0) << "the test's P matrices do not satisfy the edge LMIs in double";
  return document(s, P, margin_P, margin_edges);
}

json document(const System& s, const std::map<NodeKey, Matrix>& P, double margin_P, double margin_edges) {
  const std::size_t n = s.n;
  json modes = json::array();
  for (const ModeSpec& m : s.modes) {
    modes.push_back({{"id", m.id}, {"direction", m.direction > 0 ? "forward" : "backward"}, {"start_vertex", m.start},
                     {"end_vertex", m.end}, {"class", m.cls}, {"length", "0x1p+0"}, {"Phi", hex_matrix(m.Phi, n)},
                     {"radius", hex(m.radius)}});
  }
  json classes = json::array();
  for (std::size_t c = 0; c < s.classes; ++c) classes.push_back("class " + std::to_string(c));
  json forbidden = json::array();
  for (const auto& f : s.forbidden) forbidden.push_back({f[0], f[1]});
  json nodes = json::array();
  for (const auto& [q, M] : P) nodes.push_back({{"class", q.first}, {"run", q.second}, {"P", hex_matrix(M, n)}});
  return {{"format", "trailercert-hybrid-certificate"},
          {"format_version", 1},
          {"tool", {{"name", "test_check_hybrid"}, {"version", "0"}}},
          {"vehicle", {{"name", "test truck"}}},
          {"lattice", {{"source", "<test>"}, {"fingerprint", "0"}, {"primitives", s.modes.size()}}},
          {"controllers", json::array()},
          {"states", n},
          {"modes", modes},
          {"classes", classes},
          {"constraints", {{"allowed_primitives", s.allowed}, {"forbidden_successions", forbidden}, {"min_dwell", s.min_dwell}}},
          {"lyapunov", {{"rho", hex(s.rho)}, {"margin_P", hex(margin_P)}, {"margin_edges", hex(margin_edges)}, {"nodes", nodes}}},
          {"analysis", {{"note", "informational"}}}};
}

json certificate(const System& s) { return certificate(s, path_sum(s, successions(s))); }

Result check_json(const json& doc) { return check_certificate(doc.dump(), "<hybrid>"); }
Result mutate(const json& doc, const std::function<void(json&)>& change) {
  json d = doc;
  change(d);
  return check_json(d);
}

// Phi1 = [[0.3, 2], [0, 0.3]] and Phi2 = Phi1': each is stable, Phi1 Phi2 is not.
const Matrix kPhi1 = {0.3, 2.0, 0.0, 0.3};
const Matrix kPhi2 = {0.3, 0.0, 2.0, 0.3};

double spectral_radius_2x2(const Matrix& M) {
  const double tr = M[0] + M[3], det = M[0] * M[3] - M[1] * M[2], disc = tr * tr / 4 - det;
  return disc >= 0 ? std::abs(tr / 2) + std::sqrt(disc) : std::sqrt(det);
}

// Modes 1 and 2 at vertex 0, one class each; 1 -> 2 forbidden, so the sequences are 2^a 1^b.
System forbidden_pair() {
  System s;
  s.modes = {{1, 1, 0, 0, 0, kPhi1}, {2, 1, 0, 0, 1, kPhi2}};
  s.classes = 2;
  s.allowed = {1, 2};
  s.forbidden = {{1, 2}};
  return s;
}

TEST(CheckHybrid, ForbiddenSuccessionCertificateIsValid) {
  ASSERT_GT(spectral_radius_2x2(multiply(kPhi1, kPhi2, 2)), 4.0);  // alternating is unstable
  const System s = forbidden_pair();
  EXPECT_EQ(successions(s).size(), 3U);  // 1 -> 1, 2 -> 1, 2 -> 2
  const Result r = check_json(certificate(s));
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();
  EXPECT_EQ(r.vehicle, "test truck");
  EXPECT_EQ(r.direction, "hybrid");
  EXPECT_EQ(r.states, 2U);
  EXPECT_EQ(r.modes, 2U);
  EXPECT_EQ(r.nodes, 2U);
  EXPECT_EQ(r.edges, 3U);
  EXPECT_EQ(r.vertices, 0U);
}

TEST(CheckHybrid, MutationsBreakTheClaimTheyTouch) {
  const json doc = certificate(forbidden_pair());
  auto expect = [&](const std::function<void(json&)>& change, const std::string& claim, const std::string& where = "") {
    const Result r = mutate(doc, change);
    EXPECT_EQ(r.verdict, Verdict::invalid) << r.Summary();
    EXPECT_EQ(r.claim, claim) << r.Summary();
    if (!where.empty()) {
      EXPECT_EQ(r.where, where) << r.Summary();
    }
    return r;
  };
  expect([](json& d) { d["lyapunov"]["rho"] = "1"; }, "rho", "lyapunov.rho");
  expect([](json& d) { d["lyapunov"]["rho"] = "0x1.0000000000001p+0"; }, "rho");
  expect([](json& d) { d["lyapunov"]["rho"] = "0"; }, "rho");
  expect([](json& d) { d["lyapunov"]["rho"] = "-9/10"; }, "rho");
  expect([](json& d) { d["lyapunov"]["margin_P"] = "1000"; }, "lyapunov", "lyapunov.nodes[0].P");
  expect([](json& d) { d["lyapunov"]["margin_P"] = "0"; }, "lyapunov", "lyapunov.margin_P");
  expect([](json& d) { d["lyapunov"]["nodes"][1]["P"][0][1] = "1/3"; }, "lyapunov", "lyapunov.nodes[1].P[1][0]");
  expect([](json& d) { d["lyapunov"]["nodes"][0]["P"][1][1] = "-1"; }, "lyapunov", "lyapunov.nodes[0].P");
  expect([](json& d) { d["lyapunov"]["nodes"].erase(1); }, "graph", "node (class 1, run 1)");
  // Without the forbidden succession 1 -> 2 the unstable alternation is admitted.
  const Result r = expect([](json& d) { d["constraints"]["forbidden_successions"] = json::array(); }, "edge-lmi",
                          "edge: mode 2 after node (class 0, run 1)");
  EXPECT_NE(r.detail.find("pivot"), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("node (class 1, run 1)"), std::string::npos) << r.detail;
  // min_dwell 2 counts runs up to 2: nodes with run 2 are needed.
  expect([](json& d) { d["constraints"]["min_dwell"] = 2; }, "graph", "node (class 0, run 2)");
  // A radius that makes delta exceed the margin.
  const Result big = expect([](json& d) { d["modes"][0]["radius"] = "1/10"; }, "edge-lmi");
  EXPECT_NE(big.detail.find("delta = "), std::string::npos) << big.detail;
  expect([](json& d) { d["modes"][0]["Phi"][0][1] = "6"; }, "edge-lmi");
  expect([](json& d) { d["modes"][1]["Phi"][1][1] = "0x1.8p-1"; }, "edge-lmi", "edge: mode 2 after node (class 1, run 1)");
  expect([](json& d) { d["lyapunov"]["margin_edges"] = "0"; }, "edge-lmi", "lyapunov.margin_edges");
  expect([](json& d) { d["lyapunov"]["margin_edges"] = "100"; }, "edge-lmi");
  // Changes the claims survive: within the margins, fewer successions, an unused node, extras.
  for (const auto& change : std::vector<std::function<void(json&)>>{
           [](json& d) { d["modes"][0]["Phi"][0][0] = hex(0.3 + 1e-9); },
           [](json& d) { d["modes"][1]["radius"] = "1/1000000000"; },
           [](json& d) { d["constraints"]["allowed_primitives"] = json::array({1}); },
           [](json& d) { d["constraints"]["forbidden_successions"].push_back({2, 2}); },
           [](json& d) { d["lyapunov"]["nodes"].push_back({{"class", 0}, {"run", 7}, {"P", json::parse(R"([["1", "0"], ["0", "1"]])")}}); },
           [](json& d) {
             for (const char* key : {"analysis", "tool", "lattice", "controllers"}) d.erase(key);
           },
           [](json& d) { d["unknown_member"] = {1, 2, 3}; },
           [](json& d) { d["modes"][0]["start_vertex"] = 5; }}) {  // 2 -> 1, 1 -> 1 no longer follow
    const Result ok = mutate(doc, change);
    EXPECT_EQ(ok.verdict, Verdict::valid) << ok.Summary();
  }
}

TEST(CheckHybrid, MalformedDocumentsNameTheField) {
  const json doc = certificate(forbidden_pair());
  auto expect = [&](const std::function<void(json&)>& change, const std::string& where) {
    const Result r = mutate(doc, change);
    EXPECT_EQ(r.verdict, Verdict::malformed) << where << ": " << r.Summary();
    EXPECT_EQ(r.claim, "format");
    EXPECT_EQ(r.where, where) << r.detail;
  };
  expect([](json& d) { d["constraints"]["allowed_primitives"].push_back(7); }, "constraints.allowed_primitives[2]");
  expect([](json& d) { d["constraints"]["allowed_primitives"].push_back(1); }, "constraints.allowed_primitives[2]");
  expect([](json& d) { d["constraints"]["forbidden_successions"][0][1] = 9; }, "constraints.forbidden_successions[0][1]");
  expect([](json& d) { d["constraints"]["forbidden_successions"].push_back({1, 2}); }, "constraints.forbidden_successions[1]");
  expect([](json& d) { d["constraints"]["forbidden_successions"][0] = json::array({1}); }, "constraints.forbidden_successions[0]");
  expect([](json& d) { d["constraints"]["min_dwell"] = 1001; }, "constraints.min_dwell");
  expect([](json& d) { d["constraints"]["min_dwell"] = -1; }, "constraints.min_dwell");
  expect([](json& d) { d["constraints"].erase("min_dwell"); }, "constraints.min_dwell");
  expect([](json& d) { d["modes"][1]["id"] = 1; }, "modes[1].id");
  expect([](json& d) { d["modes"][1]["id"] = -2; }, "modes[1].id");
  expect([](json& d) { d["modes"][0]["id"] = 1.0; }, "modes[0].id");
  expect([](json& d) { d["modes"][0]["Phi"].push_back({"0", "0"}); }, "modes[0].Phi");
  expect([](json& d) { d["modes"][0]["Phi"][1].push_back("0"); }, "modes[0].Phi[1]");
  expect([](json& d) { d["modes"][0]["Phi"][1][0] = 0.5; }, "modes[0].Phi[1][0]");
  expect([](json& d) { d["modes"][0]["Phi"][1][0] = "0.5"; }, "modes[0].Phi[1][0]");
  expect([](json& d) { d["lyapunov"]["nodes"][1]["P"] = json::parse(R"([["1"]])"); }, "lyapunov.nodes[1].P");
  expect([](json& d) { d["states"] = 3; }, "modes[0].Phi");
  expect([](json& d) { d["states"] = 0; }, "states");
  expect([](json& d) { d["states"] = 13; }, "states");
  expect([](json& d) { d["format_version"] = 2; }, "format_version");
  expect([](json& d) { d["format_version"] = -1; }, "format_version");
  expect([](json& d) { d["format"] = "trailercert-hybrid"; }, "format");
  expect([](json& d) { d["modes"][0]["class"] = 2; }, "modes[0].class");
  expect([](json& d) { d["modes"][0]["direction"] = "sideways"; }, "modes[0].direction");
  expect([](json& d) { d["modes"][0]["radius"] = "-1/10"; }, "modes[0].radius");
  expect([](json& d) { d["modes"][0]["length"] = "-1"; }, "modes[0].length");
  expect([](json& d) { d["modes"][0].erase("end_vertex"); }, "modes[0].end_vertex");
  expect([](json& d) { d["modes"] = json::array(); }, "modes");
  expect([](json& d) { d["modes"] = json::object(); }, "modes");
  expect([](json& d) { d["classes"][1] = 5; }, "classes[1]");
  expect([](json& d) { d["lyapunov"]["nodes"][0]["run"] = 0; }, "lyapunov.nodes[0].run");
  expect([](json& d) { d["lyapunov"]["nodes"][0]["class"] = 7; }, "lyapunov.nodes[0].class");
  expect([](json& d) { d["lyapunov"]["nodes"].push_back(d["lyapunov"]["nodes"][0]); }, "lyapunov.nodes[2]");
  expect([](json& d) { d["lyapunov"]["rho"] = "NaN"; }, "lyapunov.rho");
  expect([](json& d) { d["lyapunov"].erase("margin_edges"); }, "lyapunov.margin_edges");
  expect([](json& d) { d.erase("lyapunov"); }, "lyapunov");
  expect([](json& d) { d["vehicle"] = "a truck"; }, "vehicle");
  // Limits: the number of modes and nodes (checked before their elements are read), denominators.
  expect([](json& d) { d["modes"] = json(std::vector<json>(100001)); }, "modes");
  expect([](json& d) { d["lyapunov"]["nodes"] = json(std::vector<json>(100001)); }, "lyapunov.nodes");
  expect([](json& d) {
    d["modes"][0]["Phi"][0][0] = "1/" + std::string(400, '7');
    d["modes"][0]["Phi"][1][1] = "1/" + std::string(400, '3');
  }, "modes[0].Phi");
  const Result limit = mutate(doc, [](json& d) { d["modes"] = json(std::vector<json>(100001)); });
  EXPECT_NE(limit.detail.find("at most 100000"), std::string::npos) << limit.detail;
}

// Forward mode F (Phi1) and backward mode B (Phi2): alternating every step is unstable, but with
// min_dwell 3 every run between direction changes has at least 3 modes.
System dwell_system(int min_dwell) {
  System s;
  s.modes = {{10, 1, 0, 0, 0, kPhi1}, {20, -1, 0, 0, 1, kPhi2}};
  s.classes = 2;
  s.allowed = {10, 20};
  s.min_dwell = min_dwell;
  s.rho = 0.95;
  return s;
}

TEST(CheckHybrid, MinDwellCountsRuns) {
  const System s = dwell_system(3);
  const std::set<Edge> edges = successions(s);
  // F F: (0,1)->(0,2)->(0,3)->(0,3); F B only after 3 (from (0,3) to (1,1)); the same for B.
  const std::set<NodeKey> expected = {{0, 1}, {0, 2}, {0, 3}, {1, 1}, {1, 2}, {1, 3}};
  EXPECT_EQ(needed_nodes(edges), expected);
  EXPECT_EQ(edges.size(), 8U);
  const json doc = certificate(s);
  const Result r = check_json(doc);
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();
  EXPECT_EQ(r.nodes, 6U);
  EXPECT_EQ(r.edges, 8U);
  Result m = mutate(doc, [](json& d) { d["lyapunov"]["nodes"].erase(1); });  // (0, 2)
  EXPECT_EQ(m.claim, "graph");
  EXPECT_EQ(m.where, "node (class 0, run 2)");
  m = mutate(doc, [](json& d) { d["constraints"]["min_dwell"] = 4; });
  EXPECT_EQ(m.claim, "graph");
  EXPECT_EQ(m.where, "node (class 0, run 4)");
  for (int dwell : {0, 1, 2}) {  // F B F B ... (dwell <= 1) or F F B B ... (dwell 2) is admitted and unstable
    m = mutate(doc, [&](json& d) { d["constraints"]["min_dwell"] = dwell; });
    EXPECT_EQ(m.verdict, Verdict::invalid) << dwell;
    EXPECT_EQ(m.claim, "edge-lmi") << dwell << ": " << m.Summary();
  }
  ASSERT_GT(spectral_radius_2x2(multiply(multiply(kPhi2, kPhi2, 2), multiply(kPhi1, kPhi1, 2), 2)), 1.0);
  // With the dwell rule satisfied, a change of direction needs the run-3 nodes only.
  m = mutate(doc, [](json& d) { d["constraints"]["allowed_primitives"] = json::array({10}); });
  EXPECT_EQ(m.verdict, Verdict::valid) << m.Summary();
  EXPECT_EQ(m.edges, 3U);
}

// A class shared by both directions: the node after a mode then depends on the mode before,
// so (node a, mode j) can have two nodes after; both LMIs are checked.
TEST(CheckHybrid, ClassSharedByBothDirectionsHasTwoNodesAfter) {
  System s;
  s.modes = {{0, 1, 0, 0, 0, {0.5, 0.1, 0.0, 0.4}}, {1, -1, 0, 0, 0, {0.4, 0.0, -0.1, 0.5}}};
  s.allowed = {0, 1};
  s.min_dwell = 2;
  const std::set<Edge> edges = successions(s);
  EXPECT_EQ(edges.size(), 6U);  // a = (0, 2), mode 0 -> (0, 2) after mode 0 and -> (0, 1) after mode 1, ...
  EXPECT_TRUE(edges.count({{0, 2}, 0, {0, 2}}) && edges.count({{0, 2}, 0, {0, 1}}));
  const json doc = certificate(s);
  const Result r = check_json(doc);
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();
  EXPECT_EQ(r.edges, edges.size());
  // P = 64 I at node (0, 1): the edges out of it still hold, the first edge into it does not.
  const Result m = mutate(doc, [](json& d) { d["lyapunov"]["nodes"][0]["P"] = json::parse(R"([["64", "0"], ["0", "64"]])"); });
  EXPECT_EQ(m.claim, "edge-lmi") << m.Summary();
  EXPECT_EQ(m.where, "edge: mode 0 after node (class 0, run 2)") << m.Summary();
  EXPECT_NE(m.detail.find("P_b of node (class 0, run 1)"), std::string::npos) << m.detail;
}

// Random small systems (classes not tied to directions, random allowed sets, forbidden pairs
// and dwell): the checker's graph has exactly the successions the rules admit.
TEST(CheckHybrid, GraphAgreesWithTheRulesOnRandomSystems) {
  std::mt19937 random(11);
  const Matrix half = {0.5, 0.0, 0.0, 0.5};
  for (int trial = 0; trial < 300; ++trial) {
    System s;
    s.classes = 1 + random() % 3;
    const int vertices = 1 + static_cast<int>(random() % 3), count = 1 + static_cast<int>(random() % 6);
    for (int id = 0; id < count; ++id) {
      s.modes.push_back({3 * id + 1, random() % 2 ? 1 : -1, static_cast<int>(random() % vertices),
                         static_cast<int>(random() % vertices), static_cast<int>(random() % s.classes), half});
      if (random() % 4) s.allowed.push_back(3 * id + 1);
    }
    for (int f = static_cast<int>(random() % 5); f > 0; --f) {
      const std::array<int, 2> pair{s.modes[random() % count].id, s.modes[random() % count].id};
      if (std::find(s.forbidden.begin(), s.forbidden.end(), pair) == s.forbidden.end()) s.forbidden.push_back(pair);
    }
    s.min_dwell = static_cast<int>(random() % 4);
    const std::set<Edge> edges = successions(s);
    std::map<NodeKey, Matrix> P;  // every (class, run) the rules can reach, P = I (valid: |Phi|_2 = 0.5)
    for (int c = 0; c < static_cast<int>(s.classes); ++c)
      for (int run = 1; run <= std::max(s.min_dwell, 1); ++run) P[{c, run}] = identity(2);
    const json doc = document(s, P, 0.5, 1.0 / 16);
    const Result r = check_json(doc);
    EXPECT_EQ(r.verdict, Verdict::valid) << trial << ": " << r.Summary();
    EXPECT_EQ(r.edges, edges.size()) << trial << ": " << doc["constraints"].dump() << " " << doc["modes"].dump();
    // Without the nodes the rules need, the graph claim fails; with just them it holds.
    std::map<NodeKey, Matrix> needed;
    for (const NodeKey& q : needed_nodes(edges)) needed[q] = identity(2);
    EXPECT_EQ(check_json(document(s, needed, 0.5, 1.0 / 16)).verdict, Verdict::valid) << trial;
    if (!needed.empty()) {
      needed.erase(std::next(needed.begin(), static_cast<long>(random() % needed.size())));
      EXPECT_EQ(check_json(document(s, needed, 0.5, 1.0 / 16)).claim, "graph") << trial;
    }
  }
}

TEST(CheckHybrid, ReportsAndDispatch) {
  const Result valid = check_json(certificate(forbidden_pair()));
  const Result invalid = mutate(certificate(forbidden_pair()), [](json& d) { d["lyapunov"]["rho"] = "1"; });
  const Result malformed = mutate(certificate(forbidden_pair()), [](json& d) { d["states"] = 0; });
  EXPECT_NE(valid.Summary().find("(test truck, hybrid; 2 modes, 2 nodes, 3 edge LMIs, "), std::string::npos) << valid.Summary();
  EXPECT_NE(invalid.Summary().find("claim 'rho' is false at lyapunov.rho"), std::string::npos) << invalid.Summary();
  const json j = to_json({valid, invalid, malformed});
  EXPECT_EQ(j["exit_code"], 2);
  EXPECT_EQ(j["certificates"][0]["direction"], "hybrid");
  EXPECT_EQ(j["certificates"][0]["modes"], 2);
  EXPECT_EQ(j["certificates"][0]["nodes"], 2);
  EXPECT_EQ(j["certificates"][0]["edges"], 3);
  EXPECT_FALSE(j["certificates"][0].contains("vertices"));
  EXPECT_EQ(j["certificates"][1]["claim"], "rho");
  EXPECT_FALSE(j["certificates"][2].contains("modes"));
  const std::string xml = to_junit({valid, invalid, malformed});
  EXPECT_NE(xml.find("<system-out>hybrid: 2 modes, 2 nodes, 3 edge LMIs</system-out>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure type=\"rho\" message=\"lyapunov.rho\">"), std::string::npos) << xml;
  // Neither format name: malformed, naming both.
  const Result other = mutate(certificate(forbidden_pair()), [](json& d) { d["format"] = "trailercert-switched"; });
  EXPECT_EQ(other.verdict, Verdict::malformed);
  EXPECT_NE(other.detail.find("trailercert-hybrid-certificate"), std::string::npos) << other.detail;
}

// The size of the default lattice's certificate and more: 256 modes of 4 x 4 on 16 vertices,
// classes (direction, end vertex), min_dwell 10 (320 nodes).  Valid by norms: |Phi|_2 <= |Phi|_F
// <= 0.8, P = I + E with sum|E| <= 0.05, rho = 0.95.
TEST(CheckHybrid, LatticeSizedCertificate) {
  std::mt19937_64 random(7);
  std::uniform_real_distribution<double> entry(-0.2, 0.2), small(-0.003, 0.003);
  std::uniform_int_distribution<int> vertex(0, 15);
  constexpr std::size_t n = 4;
  constexpr int dwell = 10;
  json modes = json::array(), nodes = json::array(), allowed = json::array(), classes = json::array();
  for (int c = 0; c < 32; ++c) classes.push_back("class " + std::to_string(c));
  for (int id = 0; id < 256; ++id) {
    Matrix Phi(n * n);
    for (double& x : Phi) x = entry(random);
    const int direction = id % 3 == 0 ? -1 : 1, end = vertex(random);
    modes.push_back({{"id", id}, {"direction", direction > 0 ? "forward" : "backward"}, {"start_vertex", vertex(random)},
                     {"end_vertex", end}, {"class", 2 * end + (direction > 0)}, {"length", "0x1.8p+2"},
                     {"Phi", hex_matrix(Phi, n)}, {"radius", hex(1e-9)}});
    allowed.push_back(id);
  }
  for (int c = 0; c < 32; ++c) {
    for (int run = 1; run <= dwell; ++run) {
      Matrix P = identity(n);
      for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = 0; j <= i; ++j) P[i * n + j] = P[j * n + i] = P[i * n + j] + small(random);
      nodes.push_back({{"class", c}, {"run", run}, {"P", hex_matrix(P, n)}});
    }
  }
  const json doc = {{"format", "trailercert-hybrid-certificate"}, {"format_version", 1}, {"vehicle", {{"name", "synthetic"}}},
                    {"states", n}, {"modes", modes}, {"classes", classes},
                    {"constraints", {{"allowed_primitives", allowed}, {"forbidden_successions", {{0, 1}, {2, 3}}}, {"min_dwell", dwell}}},
                    {"lyapunov", {{"rho", "0x1.e666666666666p-1"}, {"margin_P", "1/2"}, {"margin_edges", "1/100"}, {"nodes", nodes}}}};
  const std::string text = doc.dump();
  const Result r = check_certificate(text, "<synthetic>");
  EXPECT_EQ(r.verdict, Verdict::valid) << r.Summary();
  EXPECT_EQ(r.modes, 256U);
  EXPECT_EQ(r.nodes, 320U);
  EXPECT_GT(r.edges, 2000U);  // its speed is measured in docs/benchmarks/hybrid.md, not here
}

// A small file whose rules admit too many successions (every mode on one vertex, each in its own
// class, a large min_dwell) is malformed, decided before any edge is made.
TEST(CheckHybrid, TooManySuccessionsIsMalformed) {
  constexpr std::size_t n = 2;
  json modes = json::array(), classes = json::array(), allowed = json::array();
  for (int id = 0; id < 200; ++id) {
    classes.push_back("c" + std::to_string(id));
    modes.push_back({{"id", id}, {"direction", id % 2 ? "forward" : "backward"}, {"start_vertex", 0}, {"end_vertex", 0},
                     {"class", id}, {"length", "1"}, {"Phi", hex_matrix(identity(n), n)}, {"radius", "0"}});
    allowed.push_back(id);
  }
  const json doc = {{"format", "trailercert-hybrid-certificate"}, {"format_version", 1}, {"vehicle", {{"name", "synthetic"}}},
                    {"states", n}, {"modes", modes}, {"classes", classes},
                    {"constraints", {{"allowed_primitives", allowed}, {"forbidden_successions", json::array()}, {"min_dwell", 1000}}},
                    {"lyapunov", {{"rho", "1/2"}, {"margin_P", "1/2"}, {"margin_edges", "1/100"}, {"nodes", json::array()}}}};
  const Result r = check_certificate(doc.dump(), "too-many-edges");
  EXPECT_EQ(r.verdict, Verdict::malformed) << r.Summary();
  EXPECT_EQ(r.where, "constraints") << r.Summary();
}

}  // namespace
}  // namespace trailercert::check
