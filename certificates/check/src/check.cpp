// The checker: decode (every failure here is `malformed`), then prove each claim in turn (the
// first false one makes the certificate `invalid`).  Nothing here searches or trusts a double
// that a claim depends on: matrices are exact rationals, comparisons with interval enclosures
// are exact (bounds are rounded to doubles in the safe direction, which decides the same).
#include "trailercert/check.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <unordered_set>

#include "check_internal.hpp"
#include "exact.hpp"
#include "trailercert/certificate_format.hpp"
#include "trailercert/models/input_error.hpp"
#include "trailercert/models/parameter_set.hpp"

namespace trailercert::check {
namespace detail {

using certificate::FormatError;
using nlohmann::json;

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
std::string number_text(const mpq_class& q) { return number_text(approximate(q)); }

// ---- Decoding -------------------------------------------------------------------------------

std::string child(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string item(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

const json& member(const json& object, const std::string& key, const std::string& path) {
  if (!object.is_object()) throw FormatError(path.empty() ? "<document>" : path, std::string("must be an object, not ") + object.type_name());
  const auto it = object.find(key);
  if (it == object.end()) throw FormatError(child(path, key), "missing");
  return *it;
}

const std::string& text_at(const json& v, const std::string& path) {
  if (!v.is_string()) throw FormatError(path, std::string("must be a string, not ") + v.type_name());
  return v.get_ref<const std::string&>();
}

mpq_class exact_at(const json& v, const std::string& path) {
  if (!v.is_string()) {
    throw FormatError(path, std::string("must be an exact number string (hex float or rational), not ") + v.type_name());
  }
  return parse_exact(v.get_ref<const std::string&>(), path);
}

const json& array_at(const json& v, const std::string& path, std::size_t size) {
  if (!v.is_array()) throw FormatError(path, std::string("must be an array, not ") + v.type_name());
  if (size != 0 && v.size() != size) {
    throw FormatError(path, "has " + std::to_string(v.size()) + " elements; needs " + std::to_string(size));
  }
  return v;
}

void matrix_at(const json& v, const std::string& path, std::size_t rows, std::size_t cols, Rationals& out) {
  array_at(v, path, rows);
  for (std::size_t i = 0; i < rows; ++i) {
    const std::string row = item(path, i);
    array_at(v[i], row, cols);
    for (std::size_t j = 0; j < cols; ++j) out.push_back(exact_at(v[i][j], item(row, j)));
  }
}

// A small non-negative integer (a version): anything else, including values that would wrap
// around in a narrower type, is malformed.
int integer_at(const json& v, const std::string& path) {
  if (!v.is_number_integer()) throw FormatError(path, std::string("must be an integer, not ") + v.type_name());
  if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 1000000) {
    throw FormatError(path, v.dump() + " is not a version number (an integer from 0 to 1000000, written without a sign)");
  }
  return static_cast<int>(v.get<std::uint64_t>());
}

mpz_class limited_denominator(const Rationals& values, const std::string& path) {
  mpz_class d = common_denominator(values);
  const std::size_t bits = mpz_sizeinbase(d.get_mpz_t(), 2);
  if (bits > certificate::kMaxDenominatorBits) {
    throw FormatError(path, "the common denominator of these numbers has " + std::to_string(bits) + " bits; at most " +
                                std::to_string(certificate::kMaxDenominatorBits) + " are accepted");
  }
  return d;
}

}  // namespace detail

namespace {

using namespace detail;

double double_at(const json& v, const std::string& path) {
  if (!v.is_string()) throw FormatError(path, std::string("must be a hex-float string, not ") + v.type_name());
  return parse_exact_double(v.get_ref<const std::string&>(), path);
}

std::vector<double> doubles_at(const json& v, const std::string& path, std::size_t size) {
  std::vector<double> out;
  for (std::size_t i = 0; i < array_at(v, path, size).size(); ++i) out.push_back(double_at(v[i], item(path, i)));
  return out;
}

struct Box {
  std::vector<double> lo, hi;
};

// The certificate's claims, decoded.  Entry order everywhere: A row-major, then B (the order of
// models' error_jacobian_entries).
struct Claims {
  VehicleGeometry vehicle;
  ParameterSet set;
  std::size_t nx = 0;
  std::vector<Rationals> vertices;
  Rationals radius;
  std::vector<Box> boxes;
  Rationals K, P;
  mpq_class decay_rate, margin_P, margin_v, perturbation_bound;
  // Least common denominators of P, K and of all vertices' A and B (the exact LMI check's scaling).
  mpz_class dP, dK, dA, dB;
};

VehicleGeometry decode_vehicle(const json& v, const std::string& source) {
  VehicleGeometry vehicle;
  vehicle.name = text_at(member(v, "name", "vehicle"), "vehicle.name");
  const json& truck = member(v, "truck", "vehicle");
  vehicle.truck.wheelbase = double_at(member(truck, "wheelbase", "vehicle.truck"), "vehicle.truck.wheelbase");
  vehicle.truck.hitch_offset = double_at(member(truck, "hitch_offset", "vehicle.truck"), "vehicle.truck.hitch_offset");
  vehicle.truck.max_steering_angle =
      double_at(member(truck, "max_steering_angle", "vehicle.truck"), "vehicle.truck.max_steering_angle");
  vehicle.truck.max_steering_rate =
      double_at(member(truck, "max_steering_rate", "vehicle.truck"), "vehicle.truck.max_steering_rate");
  const json& trailers = array_at(member(v, "trailers", "vehicle"), "vehicle.trailers", 0);
  for (std::size_t i = 0; i < trailers.size(); ++i) {
    const std::string path = item("vehicle.trailers", i);
    TrailerGeometry t;
    t.name = text_at(member(trailers[i], "name", path), child(path, "name"));
    t.length = double_at(member(trailers[i], "length", path), child(path, "length"));
    t.hitch_offset = double_at(member(trailers[i], "hitch_offset", path), child(path, "hitch_offset"));
    vehicle.trailers.push_back(std::move(t));
  }
  try {
    validate_vehicle(vehicle, source);
  } catch (const InputError& e) {
    throw FormatError("vehicle", e.what());
  }
  return vehicle;
}

Claims decode(const json& doc, const std::string& source) {
  if (!doc.is_object()) throw FormatError("<document>", std::string("must be a JSON object, not ") + doc.type_name());
  if (text_at(member(doc, "format", ""), "format") != certificate::kFormatName) {
    throw FormatError("format", "\"" + doc["format"].get<std::string>() + "\" is neither \"" +
                                    std::string(certificate::kFormatName) + "\" nor \"" + kHybridFormatName + "\"");
  }
  const int version = integer_at(member(doc, "format_version", ""), "format_version");
  if (version != certificate::kFormatVersion) {
    throw FormatError("format_version", "unknown version " + std::to_string(version) + " (this checker reads version " +
                                            std::to_string(certificate::kFormatVersion) + ")");
  }
  const json& model = member(doc, "model", "");
  const std::string& model_id = text_at(member(model, "id", "model"), "model.id");
  const int model_version = integer_at(member(model, "version", "model"), "model.version");
  if (model_id != certificate::kModelId || model_version != certificate::kModelVersion) {
    throw FormatError("model", "unknown model \"" + model_id + "\" version " + std::to_string(model_version) +
                                   " (this checker knows \"" + std::string(certificate::kModelId) + "\" version " +
                                   std::to_string(certificate::kModelVersion) + ")");
  }

  Claims c;
  c.vehicle = decode_vehicle(member(doc, "vehicle", ""), source);
  const std::size_t n = c.vehicle.num_trailers();
  if (n > certificate::kMaxTrailers) {
    throw FormatError("vehicle.trailers", std::to_string(n) + " trailers; this format version allows at most " +
                                              std::to_string(certificate::kMaxTrailers));
  }
  c.nx = n + 2;
  const std::string& direction = text_at(member(doc, "direction", ""), "direction");
  if (direction != "forward" && direction != "backward") {
    throw FormatError("direction", "\"" + direction + "\" is neither \"forward\" nor \"backward\"");
  }
  c.set.direction = direction == "forward" ? 1 : -1;

  const json& set = member(doc, "parameter_set", "");
  c.set.max_curvature = double_at(member(set, "max_curvature", "parameter_set"), "parameter_set.max_curvature");
  c.set.joint_band = doubles_at(member(set, "joint_band", "parameter_set"), "parameter_set.joint_band", n);
  c.set.slope_bound = doubles_at(member(set, "slope_bound", "parameter_set"), "parameter_set.slope_bound", n);
  try {
    validate_parameter_set(c.vehicle, c.set, source);
  } catch (const InputError& e) {
    throw FormatError("parameter_set", e.what());
  }
  // The redundant box bounds, when given, must be the declared box.
  for (const char* key : {"lower", "upper"}) {
    if (!set.contains(key)) continue;
    const std::string path = child("parameter_set", key);
    if (doubles_at(set[key], path, c.set.dimension()) != (std::string(key) == "lower" ? c.set.lower() : c.set.upper())) {
      throw FormatError(path, "differs from the box that max_curvature, joint_band and slope_bound declare");
    }
  }

  const json& ldi = member(doc, "ldi", "");
  const json& vertices = array_at(member(ldi, "vertices", "ldi"), "ldi.vertices", 0);
  if (vertices.empty()) throw FormatError("ldi.vertices", "needs at least one vertex");
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const std::string path = item("ldi.vertices", i);
    Rationals entries;
    entries.reserve(c.nx * (c.nx + 1));
    matrix_at(member(vertices[i], "A", path), child(path, "A"), c.nx, c.nx, entries);
    matrix_at(member(vertices[i], "B", path), child(path, "B"), c.nx, 1, entries);
    c.vertices.push_back(std::move(entries));
  }
  const json& radius = member(ldi, "fixed_radius", "ldi");
  matrix_at(member(radius, "A", "ldi.fixed_radius"), "ldi.fixed_radius.A", c.nx, c.nx, c.radius);
  matrix_at(member(radius, "B", "ldi.fixed_radius"), "ldi.fixed_radius.B", c.nx, 1, c.radius);
  for (std::size_t e = 0; e < c.radius.size(); ++e) {
    if (sgn(c.radius[e]) < 0) throw FormatError("ldi.fixed_radius", jacobian_entry_name(c.nx, e) + " is negative");
  }
  const json& boxes = array_at(member(member(ldi, "proof", "ldi"), "boxes", "ldi.proof"), "ldi.proof.boxes", 0);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const std::string path = item("ldi.proof.boxes", i);
    Box b{doubles_at(member(boxes[i], "lo", path), child(path, "lo"), c.set.dimension()),
          doubles_at(member(boxes[i], "hi", path), child(path, "hi"), c.set.dimension())};
    c.boxes.push_back(std::move(b));
  }

  matrix_at(member(member(doc, "controller", ""), "K", "controller"), "controller.K", 1, c.nx, c.K);
  matrix_at(member(member(doc, "lyapunov", ""), "P", "lyapunov"), "lyapunov.P", c.nx, c.nx, c.P);
  c.decay_rate = exact_at(member(doc, "decay_rate", ""), "decay_rate");
  const json& margins = member(doc, "margins", "");
  c.margin_P = exact_at(member(margins, "lyapunov", "margins"), "margins.lyapunov");
  c.margin_v = exact_at(member(margins, "vertices", "margins"), "margins.vertices");
  c.perturbation_bound = exact_at(member(margins, "perturbation_bound", "margins"), "margins.perturbation_bound");
  c.dP = limited_denominator(c.P, "lyapunov.P");
  c.dK = limited_denominator(c.K, "controller.K");
  Rationals all_A, all_B;
  for (const Rationals& v : c.vertices) {
    all_A.insert(all_A.end(), v.begin(), v.begin() + static_cast<std::ptrdiff_t>(c.nx * c.nx));
    all_B.insert(all_B.end(), v.begin() + static_cast<std::ptrdiff_t>(c.nx * c.nx), v.end());
  }
  c.dA = limited_denominator(all_A, "ldi.vertices[*].A");
  c.dB = limited_denominator(all_B, "ldi.vertices[*].B");
  return c;
}

// ---- The claims -----------------------------------------------------------------------------

// The vertices are the 2^k corners of the box they span: every entry takes one value at all
// vertices (fixed) or exactly two (varying), and every combination of the two appears once.
struct Span {
  Rationals lo, hi;
  std::vector<std::size_t> varying;
};

std::optional<ClaimFailure> check_vertices(const Claims& c, Span& span) {
  const std::size_t entries = c.nx * (c.nx + 1);
  span.lo = span.hi = c.vertices[0];
  for (const Rationals& v : c.vertices) {
    for (std::size_t e = 0; e < entries; ++e) {
      if (v[e] < span.lo[e]) span.lo[e] = v[e];
      if (v[e] > span.hi[e]) span.hi[e] = v[e];
    }
  }
  for (std::size_t e = 0; e < entries; ++e) {
    if (span.lo[e] != span.hi[e]) span.varying.push_back(e);
  }
  const std::size_t k = span.varying.size();
  if (k > 30 || c.vertices.size() != (std::size_t{1} << k)) {
    return ClaimFailure{"vertices", "ldi.vertices",
                        std::to_string(c.vertices.size()) + " vertices, but the " + std::to_string(k) +
                            " entries that differ between them span a box with 2^" + std::to_string(k) + " corners"};
  }
  std::unordered_set<std::size_t> seen;
  for (std::size_t i = 0; i < c.vertices.size(); ++i) {
    std::size_t mask = 0;
    for (std::size_t b = 0; b < k; ++b) {
      const std::size_t e = span.varying[b];
      if (c.vertices[i][e] == span.hi[e]) {
        mask |= std::size_t{1} << b;
      } else if (c.vertices[i][e] != span.lo[e]) {
        return ClaimFailure{"vertices", "vertex " + std::to_string(i),
                            jacobian_entry_name(c.nx, e) + " = " + number_text(c.vertices[i][e]) +
                                " is neither the least nor the greatest value of that entry among the vertices"};
      }
    }
    if (!seen.insert(mask).second) {
      return ClaimFailure{"vertices", "vertex " + std::to_string(i),
                          "repeats a corner, so another corner of the box the vertices span is missing"};
    }
  }
  return std::nullopt;
}

Rationals identity_shifted(Rationals M, std::size_t n, const mpq_class& shift) {
  for (std::size_t i = 0; i < n; ++i) M[i * n + i] -= shift;
  return M;
}

std::optional<ClaimFailure> check_lyapunov(const Claims& c) {
  const std::size_t n = c.nx;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (c.P[i * n + j] != c.P[j * n + i]) {
        return ClaimFailure{"lyapunov", "P[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                            "P is not symmetric: " + number_text(c.P[i * n + j]) + " != P[" + std::to_string(j) + "][" +
                                std::to_string(i) + "] = " + number_text(c.P[j * n + i])};
      }
    }
  }
  if (sgn(c.margin_P) <= 0) return ClaimFailure{"lyapunov", "margins.lyapunov", "the margin must be > 0"};
  if (const auto pivot = first_nonpositive_pivot(identity_shifted(c.P, n, c.margin_P), n)) {
    return ClaimFailure{"lyapunov", "P",
                        "P - m_P I is not positive definite: pivot " + std::to_string(pivot->index) +
                            " of its exact LDL^T is " + number_text(pivot->value)};
  }
  return std::nullopt;
}

mpq_class abs_sum(const Rationals& v, std::size_t from, std::size_t to) {
  mpq_class s = 0;
  for (std::size_t i = from; i < to; ++i) s += abs(v[i]);
  return s;
}

// The fixed entries' radii change the vertex LMI by at most, in the spectral norm,
//   ||dM|| <= 2 ||P|| (||dA|| + ||dB|| ||K||) <= 2 sum|P| (sum r_A + sum r_B sum|K|)
// (each spectral norm is at most the sum of the absolute entries).
std::optional<ClaimFailure> check_perturbation(const Claims& c) {
  const std::size_t n = c.nx;
  const mpq_class bound = 2 * abs_sum(c.P, 0, n * n) *
                          (abs_sum(c.radius, 0, n * n) + abs_sum(c.radius, n * n, n * n + n) * abs_sum(c.K, 0, n));
  if (bound > c.perturbation_bound) {
    return ClaimFailure{"perturbation", "margins.perturbation_bound",
                        "the fixed entries' radii give " + number_text(bound) + ", more than the recorded " +
                            number_text(c.perturbation_bound)};
  }
  if (!(c.perturbation_bound < c.margin_v)) {
    return ClaimFailure{"perturbation", "margins.vertices",
                        "the perturbation bound " + number_text(c.perturbation_bound) +
                            " is not below the vertex margin " + number_text(c.margin_v)};
  }
  return std::nullopt;
}

// -(Acl' P + P Acl + 2 eps P) - m_v I > 0 with Acl = A + B K at every vertex (4.13).
// In integers: with common denominators dP, dA, dB, dK (over all vertices), d_eps, d_m and
// S = dP dA dB dK d_eps d_m, the matrix N = S M is
//   N = G - T - T',  T = (dB dK d_eps d_m) Pn An + (dA d_eps d_m) (Pn Bn) Kn,
//   G = -2 (dA dB dK d_m) eps_n Pn - (dP dA dB dK d_eps) m_n I,
// where Xn = dX X are integer; M > 0 iff N > 0.
std::optional<ClaimFailure> check_vertex_lmis(const Claims& c) {
  if (sgn(c.decay_rate) <= 0) return ClaimFailure{"vertex-lmi", "decay_rate", "the decay rate must be > 0"};
  if (sgn(c.margin_v) <= 0) return ClaimFailure{"vertex-lmi", "margins.vertices", "the margin must be > 0"};
  const std::size_t n = c.nx;
  const mpz_class &dP = c.dP, &dK = c.dK, &dA = c.dA, &dB = c.dB;
  const mpz_class& d_eps = c.decay_rate.get_den();
  const mpz_class& d_m = c.margin_v.get_den();
  const std::vector<mpz_class> Pn = scaled_to_integers(c.P, dP), Kn = scaled_to_integers(c.K, dK);
  const mpz_class scale = dP * dA * dB * dK * d_eps * d_m;
  const mpz_class f_AP = dB * dK * d_eps * d_m, f_BKP = dA * d_eps * d_m, f_eP = dA * dB * dK * d_m,
                  f_m = dP * dA * dB * dK * d_eps;
  std::vector<mpz_class> G(n * n), PnA(n * n), Kf(n);
  for (std::size_t i = 0; i < n * n; ++i) {
    G[i] = -2 * f_eP * c.decay_rate.get_num() * Pn[i];
    PnA[i] = f_AP * Pn[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    G[i * n + i] -= f_m * c.margin_v.get_num();
    Kf[i] = f_BKP * Kn[i];
  }
  std::vector<mpz_class> T(n * n), N(n * n), PB(n);
  for (std::size_t v = 0; v < c.vertices.size(); ++v) {
    const Rationals& x = c.vertices[v];
    const std::vector<mpz_class> An = scaled_to_integers(Rationals(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n * n)), dA);
    const std::vector<mpz_class> Bn = scaled_to_integers(Rationals(x.begin() + static_cast<std::ptrdiff_t>(n * n), x.end()), dB);
    for (std::size_t i = 0; i < n; ++i) {
      PB[i] = 0;
      for (std::size_t k = 0; k < n; ++k) PB[i] += Pn[i * n + k] * Bn[k];
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        mpz_class s = PB[i] * Kf[j];
        for (std::size_t k = 0; k < n; ++k) s += PnA[i * n + k] * An[k * n + j];
        T[i * n + j] = std::move(s);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j <= i; ++j) N[i * n + j] = N[j * n + i] = G[i * n + j] - T[i * n + j] - T[j * n + i];
    }
    if (const auto pivot = first_nonpositive_pivot_scaled(N, n, scale)) {
      return ClaimFailure{"vertex-lmi", "vertex " + std::to_string(v),
                          "-(Acl' P + P Acl + 2 eps P) - m_v I is not positive definite: pivot " +
                              std::to_string(pivot->index) + " of its exact LDL^T is " + number_text(pivot->value)};
    }
  }
  return std::nullopt;
}

std::string box_text(const std::vector<double>& lo, const std::vector<double>& hi) {
  std::string s;
  for (std::size_t i = 0; i < lo.size(); ++i) s += (i ? " x [" : "[") + number_text(lo[i]) + ", " + number_text(hi[i]) + "]";
  return s;
}

// The boxes are the leaves of a bisection of the parameter box in which every split halves one
// dimension at its midpoint lo + 0.5 (hi - lo) (computed in double).  Rebuilding the tree proves
// that their union is the whole box: a node is covered when a box equals it, or when all its
// boxes lie on either side of a midpoint and both halves are covered.
std::optional<ClaimFailure> check_coverage(const Claims& c) {
  const std::vector<double> lower = c.set.lower(), upper = c.set.upper();
  const std::size_t dim = lower.size();
  for (std::size_t b = 0; b < c.boxes.size(); ++b) {
    for (std::size_t i = 0; i < dim; ++i) {
      if (!(lower[i] <= c.boxes[b].lo[i] && c.boxes[b].lo[i] <= c.boxes[b].hi[i] && c.boxes[b].hi[i] <= upper[i])) {
        return ClaimFailure{"coverage", "box " + std::to_string(b),
                            "is not a box inside the parameter set in dimension " + std::to_string(i) + " (" +
                                c.set.names()[i] + ")"};
      }
    }
  }
  struct Node {
    std::vector<double> lo, hi;
    std::vector<std::size_t> members;
  };
  std::vector<Node> stack;
  stack.push_back({lower, upper, {}});
  for (std::size_t b = 0; b < c.boxes.size(); ++b) stack.back().members.push_back(b);
  while (!stack.empty()) {
    Node node = std::move(stack.back());
    stack.pop_back();
    if (node.members.empty()) {
      return ClaimFailure{"coverage", box_text(node.lo, node.hi), "this part of the parameter set is in no box"};
    }
    const bool leaf = std::any_of(node.members.begin(), node.members.end(), [&](std::size_t b) {
      return c.boxes[b].lo == node.lo && c.boxes[b].hi == node.hi;
    });
    if (leaf) continue;
    bool split = false;
    for (std::size_t i = 0; i < dim && !split; ++i) {
      const double mid = node.lo[i] + 0.5 * (node.hi[i] - node.lo[i]);
      if (!(node.lo[i] < mid && mid < node.hi[i])) continue;
      const bool separates = std::all_of(node.members.begin(), node.members.end(), [&](std::size_t b) {
        return c.boxes[b].hi[i] <= mid || c.boxes[b].lo[i] >= mid;
      });
      if (!separates) continue;
      Node below{node.lo, node.hi, {}}, above{node.lo, node.hi, {}};
      below.hi[i] = mid;
      above.lo[i] = mid;
      for (std::size_t b : node.members) (c.boxes[b].hi[i] <= mid ? below : above).members.push_back(b);
      stack.push_back(std::move(above));
      stack.push_back(std::move(below));
      split = true;
    }
    if (!split) {
      return ClaimFailure{"coverage", box_text(node.lo, node.hi),
                          "the boxes inside this part of the parameter set (box " + std::to_string(node.members[0]) +
                              ", ...) are not the leaves of a midpoint bisection of it"};
    }
  }
  return std::nullopt;
}

// On every box, every entry of (A, B), enclosed in interval arithmetic, lies in the range the
// LDI gives it: [least, greatest value over the vertices] widened by the entry's fixed radius.
std::optional<ClaimFailure> check_enclosure(const Claims& c, const Span& span) {
  const std::size_t entries = c.nx * (c.nx + 1);
  // Rounding the exact bounds inwards to doubles decides every comparison with a double exactly:
  // x >= q  iff  x >= round_up(q)  for every double x.
  std::vector<double> lo(entries), hi(entries);
  for (std::size_t e = 0; e < entries; ++e) {
    lo[e] = round_up(span.lo[e] - c.radius[e]);
    hi[e] = round_down(span.hi[e] + c.radius[e]);
  }
  for (std::size_t b = 0; b < c.boxes.size(); ++b) {
    const Box& box = c.boxes[b];
    std::vector<Interval> x;
    try {
      x = natural_jacobian_enclosure(c.vehicle, c.set.direction, box.lo, box.hi);
      auto fits = [&](std::size_t e) { return x[e].lo() >= lo[e] && x[e].hi() <= hi[e]; };
      bool all = true;
      for (std::size_t e = 0; e < entries && all; ++e) all = fits(e);
      if (all) continue;
      refine_by_mean_value(c.vehicle, c.set.direction, box.lo, box.hi, x);  // natural and mean-value forms
      for (std::size_t e = 0; e < entries; ++e) {
        if (fits(e)) continue;
        const double excess = std::max(lo[e] - x[e].lo(), x[e].hi() - hi[e]);
        return ClaimFailure{"enclosure", "box " + std::to_string(b) + ", entry " + jacobian_entry_name(c.nx, e),
                            "the enclosure [" + number_text(x[e].lo()) + ", " + number_text(x[e].hi()) +
                                "] is not inside the LDI's range [" + number_text(lo[e]) + ", " + number_text(hi[e]) +
                                "]: it sticks out by " + number_text(excess)};
      }
    } catch (const std::exception& e) {  // sqrt of a negative enclosure, an unsound operation
      return ClaimFailure{"enclosure", "box " + std::to_string(b), std::string("the model cannot be enclosed: ") + e.what()};
    }
  }
  return std::nullopt;
}

}  // namespace

namespace {

// Text that came from the certificate (names, parser messages quoting its bytes) as valid UTF-8
// without control characters, so that every report (text, JSON, JUnit XML) can carry it.
std::string printable(const std::string& s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
    const unsigned c = byte(0);
    // The length of a well-formed sequence and the range of its second byte (RFC 3629, table 3-7
    // of Unicode: no overlong forms, no surrogates, nothing above U+10FFFF).
    std::size_t length = 0;
    unsigned low = 0x80, high = 0xBF;
    if (c >= 0x20 && c < 0x7F) length = 1;
    else if (c >= 0xC2 && c <= 0xDF) length = 2;
    else if (c >= 0xE0 && c <= 0xEF) length = 3, low = c == 0xE0 ? 0xA0 : 0x80, high = c == 0xED ? 0x9F : 0xBF;
    else if (c >= 0xF0 && c <= 0xF4) length = 4, low = c == 0xF0 ? 0x90 : 0x80, high = c == 0xF4 ? 0x8F : 0xBF;
    bool ok = length > 0 && i + length <= s.size();
    if (ok && length > 1) ok = byte(1) >= low && byte(1) <= high;
    for (std::size_t k = 2; ok && k < length; ++k) ok = byte(k) >= 0x80 && byte(k) <= 0xBF;
    if (ok) {
      out.append(s, i, length);
      i += length;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

}  // namespace

Result check_certificate(std::string_view text, const std::string& source) {
  const auto t0 = std::chrono::steady_clock::now();
  Result r;
  r.source = printable(source);
  auto finish = [&](Result& out) -> Result {
    out.where = printable(out.where);
    out.detail = printable(out.detail);
    out.vehicle = printable(out.vehicle);
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  auto malformed = [&](const std::string& where, const std::string& detail) {
    r.verdict = Verdict::malformed;
    r.claim = "format";
    r.where = where;
    r.detail = detail;
    return finish(r);
  };
  // Dispatch on "format": a hybrid certificate, or else the ordinary one (whose decoder
  // rejects every other format name).
  Claims c;
  std::shared_ptr<const Hybrid> hybrid;
  try {
    const json doc = certificate::parse_strict(text);
    if (is_hybrid(doc)) {
      hybrid = decode_hybrid(doc);
    } else {
      c = decode(doc, source);
    }
  } catch (const FormatError& e) {
    return malformed(e.field().empty() ? "<document>" : e.field(), e.what());
  } catch (const std::exception& e) {  // e.g. std::bad_alloc or a GMP limit
    return malformed("<document>", std::string("cannot be read: ") + e.what());
  }
  std::optional<ClaimFailure> failure;
  try {
    if (hybrid) {
      failure = check_hybrid(*hybrid, r);  // FormatError when the rules admit too many edges
    } else {
      r.vehicle = c.vehicle.name;
      r.direction = c.set.direction > 0 ? "forward" : "backward";
      r.states = c.nx;
      r.vertices = c.vertices.size();
      r.boxes = c.boxes.size();
      Span span;
      failure = check_vertices(c, span);
      r.varying_entries = span.varying.size();
      if (!failure) failure = check_lyapunov(c);
      if (!failure) failure = check_perturbation(c);
      if (!failure) failure = check_vertex_lmis(c);
      if (!failure) failure = check_coverage(c);
      if (!failure) failure = check_enclosure(c, span);
    }
  } catch (const FormatError& e) {
    return malformed(e.field(), e.what());
  } catch (const std::exception& e) {  // out of memory: no verdict on the claims
    return malformed("<document>", std::string("cannot be checked: ") + e.what());
  }
  if (failure) {
    r.verdict = Verdict::invalid;
    r.claim = failure->claim;
    r.where = failure->where;
    r.detail = failure->detail;
  } else {
    r.verdict = Verdict::valid;
  }
  return finish(r);
}

Result check_certificate_file(const std::filesystem::path& file) {
  auto unreadable = [&file](const char* reason) {
    Result r;
    r.source = printable(file.string());
    r.claim = "format";
    r.where = "<file>";
    r.detail = reason;
    return r;
  };
  std::ifstream in(file, std::ios::binary);
  if (!in) return unreadable("cannot open the file for reading");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return unreadable("read error");
  return check_certificate(text.str(), file.string());
}

}  // namespace trailercert::check
