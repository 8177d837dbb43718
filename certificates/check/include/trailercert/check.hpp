// trailercert::check — the independent certificate checker.  It re-verifies every claim of a
// certificate (docs/certificate-format.md) without search and without trusting a floating-point
// claim: positive definiteness by exact rational LDL^T (GMP), the perturbation bound in exact
// rationals, the vertex structure exactly, and the LDI enclosure by re-evaluating the model's
// Jacobian in outward-rounded interval arithmetic on every recorded box, whose union must be
// the declared parameter set.  It links the certificate format, models and GMP only.
//
//   check::Result r = check::check_certificate_file("out/certificate.json");
//   if (r.verdict != check::Verdict::valid) std::cerr << r.Summary() << '\n';
//
// Claims, in the order they are checked (the names appear in Result::claim):
//   "vertices"      the LDI's vertices are exactly the 2^k corners of the box they span;
//   "lyapunov"      P is symmetric and P - m_P I > 0 with m_P > 0;
//   "perturbation"  2 sum|P| (sum r_A + sum r_B sum|K|) <= the recorded bound < m_v;
//   "vertex-lmi"    eps > 0, m_v > 0 and, at every vertex, -(Acl' P + P Acl + 2 eps P) - m_v I > 0;
//   "coverage"      the boxes are the leaves of a midpoint bisection of the parameter box;
//   "enclosure"     on every box, every entry of (A, B) lies in [min, max over the vertices] +- r.
//
// A hybrid certificate ("format": "trailercert-hybrid-certificate": a switched linear system on a
// lattice's primitives under the planner's rules, with a graph Lyapunov function) has the claims
//   "rho"           0 < rho < 1;
//   "lyapunov"      margin_P > 0, and every node's P is symmetric with P - margin_P I > 0;
//   "graph"         every node an admitted succession needs is in lyapunov.nodes;
//   "edge-lmi"      margin_edges > 0 and rho^2 P_a - Phi_j' P_b Phi_j - (margin_edges + delta) I > 0
//                   for every admitted succession (node a, mode j, node b).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace trailercert::check {

enum class Verdict {
  valid,      // every claim proved (exit 0)
  invalid,    // a claim is false (exit 1)
  malformed,  // unreadable, not the format, or an unknown version (exit 2)
};
const char* to_string(Verdict verdict);

struct Result {
  std::string source;          // the file name, or what the caller called the text
  Verdict verdict = Verdict::malformed;
  std::string claim;           // the failing claim (above), or "format" when malformed
  std::string where;           // "vertex 17", "box 3, entry A[1][2]", or the JSON path
  std::string detail;          // the reason, with by how much it fails
  // What was checked.
  std::string vehicle;
  std::string direction;       // "forward", "backward", or "hybrid" for a hybrid certificate
  std::size_t states = 0, vertices = 0, varying_entries = 0, boxes = 0;
  // Hybrid certificates only: modes (primitives), Lyapunov nodes, distinct edge LMIs proved.
  std::size_t modes = 0, nodes = 0, edges = 0;
  double seconds = 0.0;

  std::string Summary() const;  // one line: "<source>: valid (...)" or "<source>: invalid: ..."
};

// Checks the certificate in `text`; never throws for bad input (it becomes `malformed`).
Result check_certificate(std::string_view text, const std::string& source);
// Reads and checks a file (unreadable: malformed).
Result check_certificate_file(const std::filesystem::path& file);

// 0 when all are valid, else 2 when any is malformed, else 1.
int exit_code(const std::vector<Result>& results);
// Machine-readable forms of the results: JSON (the CLI's --json) and JUnit XML (--junit).
nlohmann::json to_json(const std::vector<Result>& results);
std::string to_junit(const std::vector<Result>& results);

}  // namespace trailercert::check
