// trailercert::lattices — a state lattice for truck-and-trailer vehicles (thesis Section 3.5.1):
// motion primitives computed offline by optimal control (3.3) with Ipopt, a Pivtoraiko-Kelly
// reduction, and A* (Algorithm 1) over the lattice with a free-space heuristic look-up table and
// collision checks of every body.  This header is the module's manual; docs/lattice.md has the
// mathematics and the file formats.
//
//   LatticeSpec  load_spec("lattices/specs/default.yaml")        the discretization (YAML)
//   Lattice      build_lattice(vehicle, spec, options, &report)  solve, mirror/rotate, reverse,
//                                                                 re-validate, reduce
//   Scenario     load_scenario("parking.json")                    start, goal, obstacles
//   PlanResult   plan(lattice, scenario, constraints)             A*; found == false: no plan
//
// Vertex: trailer axle position on the grid (ix, iy) * resolution, heading index into the
// heading set (non-uniform: atan2 of small integer pairs, closed under rotation by 90 degrees
// and mirroring), and a vertex state: a circular equilibrium configuration (joint angles and
// steering angle for a curvature, with zero steering rate) at which consecutive primitives join
// with continuous curvature.
//
// State along a primitive (spatial form, per metre driven by the truck's rear axle):
//   z = (x_{n+1}, y_{n+1}, theta_{n+1}, beta_{n+1}, ..., beta_2, alpha, omega),  u = alpha''
// with alpha' = omega, omega' = u.  For the truck-dolly-trailer that is
// (x3, y3, theta3, beta3, beta2, alpha, omega), the keys of a lattice file's samples.
//
// Bad spec, scenario, lattice or constraint files throw trailercert::InputError naming the
// field, the value and the rule.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "trailercert/certificate_format.hpp"

#include "trailercert/models/input_error.hpp"
#include "trailercert/models/vehicle.hpp"

namespace trailercert::lattice {

// ---------------------------------------------------------------------------------------------
// Specification (YAML; lattices/specs/default.yaml is the documented example)

struct Maneuver {
  int start_heading = 0;  // index into headings
  int end_heading = 0;
  // End position in grid cells relative to the start; absent: solve once with a free end
  // position, round it to the grid and solve again (heading changes).
  std::optional<std::array<int, 2>> end;
  int start_state = 0;  // index into vertex_curvatures
  int end_state = 0;
};

struct CostWeights {  // running cost 1 + w_alpha alpha^2 + w_omega omega^2 + w_u u^2 per metre
  double alpha = 1.0;
  double omega = 10.0;
  double u = 1.0;
};

struct BodyShape {  // an oriented rectangle about a body's axle: length ahead, behind, width
  double front = 0.0;
  double rear = 0.0;
  double width = 0.0;
};

struct LatticeSpec {
  std::string name;
  double resolution = 1.0;                     // grid spacing [m]
  std::vector<std::array<int, 2>> headings;    // direction vectors (a, b): theta = atan2(b, a)
  std::vector<double> vertex_curvatures{0.0};  // truck curvature of each vertex state [1/m]
  std::vector<Maneuver> maneuvers;
  bool backward = true;  // also generate the backward primitives (time reversal)
  // Bounds of the OCP: |alpha| <= max_steering_angle (default: the vehicle's), |omega| <=
  // max_steering_rate [rad/m], |u| <= max_steering_acceleration [rad/m^2], |beta_i| <=
  // max_joint_angle (checked to lie inside the domain of definition (2.21)).
  double max_steering_angle = 0.0;  // 0: the vehicle's
  double max_steering_rate = 0.0;   // 0: the vehicle's rad/s at 1 m/s
  double max_steering_acceleration = 1.0;
  double max_joint_angle = 0.8;
  double max_length = 120.0;  // longest primitive [m]
  double bound_margin = 0.01;  // the OCP's nodes keep this far inside the angle and rate bounds
  CostWeights weights;
  int intervals = 40;               // collocation intervals per primitive (the samples are its nodes)
  double validation_tolerance = 0.02;  // endpoint error [m, rad] after re-integration
  double reduction_factor = 0.0;    // eta >= 1 reduces; 0: no reduction
  std::vector<BodyShape> bodies;    // truck first, then each trailer (empty: no collision shape)

  double heading_angle(int k) const;  // atan2 of headings[k]
};

LatticeSpec load_spec(const std::filesystem::path& file);
LatticeSpec parse_spec(const std::string& yaml_text, const std::string& source);
// Rules that need the vehicle: the joint box inside the domain of definition, vertex equilibria
// that exist and satisfy the bounds, bodies for every axle.
void validate_spec(const LatticeSpec& spec, const VehicleGeometry& vehicle, const std::string& source);

// ---------------------------------------------------------------------------------------------
// The optimal control problem (3.3) for one maneuver, by trapezoidal collocation

struct OcpResult {
  bool solved = false;
  std::string status;  // Ipopt's SolverReturn, e.g. "SUCCESS", "LOCAL_INFEASIBILITY"
  int iterations = 0;
  double cost = 0.0;
  double length = 0.0;             // S: distance driven by the truck's rear axle [m]
  std::vector<Eigen::VectorXd> z;  // intervals + 1 nodes, z as above
  std::vector<double> u;           // u[k] on interval k (piecewise constant); u[intervals] = 0
};

// Vertex-state vector z (omega = 0) at pose (x, y, theta) with vertex state `state`.
Eigen::VectorXd vertex_vector(const VehicleGeometry& vehicle, const LatticeSpec& spec, double x,
                              double y, double theta, int state);

// Forward OCP from z0 to z1 (free end position when free_end_position: only heading and the
// other states are fixed at the end; the length is then fixed at a guess from the heading
// change).  Exact Hessians by nested forward-mode duals.  `guess`: warm start (same intervals).
OcpResult solve_ocp(const VehicleGeometry& vehicle, const LatticeSpec& spec, const Eigen::VectorXd& z0,
                    const Eigen::VectorXd& z1, bool free_end_position, int print_level = 0,
                    const OcpResult* guess = nullptr);

// The spatial dynamics dz/ds for direction d (templated model of the models module).
Eigen::VectorXd primitive_rates(const VehicleGeometry& vehicle, int direction, const Eigen::VectorXd& z, double u);
// One classical RK4 step of primitive_rates over h (h < 0 steps backwards in s).
Eigen::VectorXd primitive_step(const VehicleGeometry& vehicle, int direction, const Eigen::VectorXd& z, double u, double h);

// ---------------------------------------------------------------------------------------------
// The lattice

struct Vertex {
  int ix = 0, iy = 0;  // grid cells
  int heading = 0;
  int state = 0;
  friend bool operator==(const Vertex&, const Vertex&) = default;
};

struct Primitive {
  int id = 0;
  int direction = 1;   // +1 forward, -1 backward
  Vertex start;        // always at ix = iy = 0
  Vertex end;
  double cost = 0.0;
  double length = 0.0;
  std::vector<double> s;           // samples: distance driven [m]
  std::vector<Eigen::VectorXd> z;  // state at each sample
  std::vector<double> u;           // steering acceleration on the interval after each sample (last: 0)
  int orbit = 0;                   // primitives related by symmetry or reversal share it
  std::string origin;              // "solved", "cache", "mirror/rotate of N", "reverse of N"
  int iterations = 0;              // Ipopt iterations of the solve it came from
};

struct Lattice {
  VehicleGeometry vehicle;
  LatticeSpec spec;
  std::vector<Primitive> primitives;
  // Primitives by start (heading, state): indices into primitives.
  std::vector<int> from(int heading, int state) const;
};

struct BuildOptions {
  std::filesystem::path cache_dir;  // empty: no cache
  std::function<void(const std::string&)> progress;  // lines for stderr; may be empty
  int print_level = 0;              // Ipopt's
};

struct Failure {
  Maneuver maneuver;
  std::string status;  // Ipopt's
};

struct BuildReport {
  int maneuvers = 0;          // after removing symmetric duplicates
  int solved = 0;             // Ipopt runs that succeeded
  int cache_hits = 0;
  int symmetric_duplicates = 0;
  std::vector<Failure> failures;
  std::vector<int> iterations;  // per Ipopt solve
  int before_reduction = 0;
  int removed_by_reduction = 0;
  double seconds_solving = 0.0;
  double seconds_total = 0.0;
  double max_endpoint_error = 0.0;  // re-validation
};

// Solve every maneuver (one per symmetry class), derive the rest, re-validate all (throws
// std::runtime_error if a primitive fails re-validation), reduce with spec.reduction_factor.
// Failed OCPs are listed in the report (and progress), never silently dropped.
Lattice build_lattice(const VehicleGeometry& vehicle, const LatticeSpec& spec, const BuildOptions& options,
                      BuildReport* report = nullptr);

// Re-validation of one primitive with a separate integrator (RK4, 20 steps per interval, its
// own controls): forward primitives from the start vertex, backward ones from the end vertex
// towards the start (the backward model is unstable in increasing s); the error at the other
// vertex, the deviation from the samples, and every bound and the domain along it.
struct Validation {
  bool ok = true;
  double endpoint_error = 0.0;         // max-norm, angles wrapped
  double max_sample_deviation = 0.0;   // integrated state vs the stored samples (dynamics residual)
  double max_bound_violation = 0.0;    // > 0: by how much a bound is exceeded
  std::string reason;
};
Validation validate_primitive(const Lattice& lattice, const Primitive& p);

// Pivtoraiko-Kelly: drop each primitive whose transition other primitives of the same direction
// achieve within eta times its cost (decided per symmetry orbit, cheapest first).  Returns the
// number removed; ids are renumbered 0..N-1.
int reduce_lattice(Lattice& lattice, double eta);

// Lattice JSON (the file other tools read): primitives with id, direction, start, end, cost,
// samples {s, x3, y3, theta3, beta3, beta2, alpha, omega}.
std::string lattice_to_json(const Lattice& lattice);
Lattice lattice_from_json(const std::string& text, const std::string& source);
Lattice load_lattice(const std::filesystem::path& file);

// ---------------------------------------------------------------------------------------------
// Planning

using Polygon = std::vector<std::array<double, 2>>;

struct Pose {
  double x = 0.0, y = 0.0, theta = 0.0;  // the last trailer's axle
};

struct Scenario {
  std::string name;
  Pose start, goal;
  std::vector<Polygon> obstacles;             // convex polygons
  std::optional<std::array<double, 4>> bounds;  // xmin, ymin, xmax, ymax: bodies stay inside
  double goal_position_tolerance = 0.0;       // [m]: goal vertices within this of the goal
  double goal_heading_tolerance = 0.0;        // [rad]
};
Scenario parse_scenario(const std::string& text, const std::string& source);
Scenario load_scenario(const std::filesystem::path& file);

struct Constraints {
  std::optional<std::vector<int>> allowed;     // allowed_primitives; absent: all
  std::vector<std::array<int, 2>> forbidden;   // forbidden_successions (i then j)
  int min_dwell = 0;                           // primitives between direction changes
};
// The constraints file (JSON, written by `trailercert prune`): {"format": "trailercert-constraints",
// "version": 1, "allowed_primitives": [...], "forbidden_successions": [[i, j], ...], "min_dwell": N};
// format and version may be omitted in hand-written files, every other key is optional.
Constraints parse_constraints(const std::string& text, const std::string& source, const Lattice& lattice);
Constraints load_constraints(const std::filesystem::path& file, const Lattice& lattice);

struct PlanOptions {
  bool use_heuristic = true;   // false: Dijkstra (h = 0), the exhaustive reference
  int heuristic_radius = 20;   // cells of the free-space look-up table
  long max_expansions = 5'000'000;
};

struct PlanResult {
  bool found = false;
  std::string reason;          // why not, when !found
  std::vector<int> primitives; // ordered ids
  std::vector<Vertex> vertices;  // start .. goal
  double cost = 0.0;
  long expansions = 0;
  double seconds = 0.0;        // search (after the look-up table), wall clock
  double cpu_seconds = 0.0;    // the same in process CPU time (robust to a loaded machine)
  double seconds_heuristic = 0.0;
};

struct PlannerData;

// The planner with its precomputed heuristic look-up table (reuse it for many queries).  It
// keeps a reference to the lattice, which must outlive it.
class Planner {
 public:
  explicit Planner(const Lattice& lattice, PlanOptions options = {});
  PlanResult plan(const Scenario& scenario, const Constraints& constraints = {}) const;
  // Admissible estimate of the free-space cost from `from` to `to`.
  double heuristic(const Vertex& from, const Vertex& to) const;
  const Lattice& lattice() const { return lattice_; }
  double seconds_table() const { return seconds_table_; }

 private:
  const Lattice& lattice_;
  PlanOptions options_;
  double rho_ = 0.0;  // min cost per metre of trailer-axle displacement over primitives
  // table_[heading][state] -> cost from (0,0,heading,state) to (dx,dy,h,v) within the radius
  std::vector<std::vector<std::vector<float>>> table_;
  std::shared_ptr<PlannerData> data_;  // heading classes, primitives by start, body rectangles
  double seconds_table_ = 0.0;
  std::size_t table_index(int dx, int dy, int heading, int state) const;
};

// Axle poses (x, y, theta) of every body, truck first, at state z (from the joint angles).
std::vector<std::array<double, 3>> body_poses(const Lattice& lattice, const Eigen::VectorXd& z);
// Oriented rectangles of every body (truck first) at state z, as four corners each, each grown by
// inflate[b] on every side (none when inflate is empty).
std::vector<std::array<std::array<double, 2>, 4>> body_rectangles(const Lattice& lattice, const Eigen::VectorXd& z,
                                                                   const std::vector<double>& inflate = {});
// Separating-axis test of two convex polygons.
bool convex_intersect(const Polygon& a, const Polygon& b);

// The sampled path of a plan (states in world coordinates) and its JSON and SVG.
std::string plan_to_json(const Lattice& lattice, const Scenario& scenario, const PlanResult& plan);
std::string plan_to_svg(const Lattice& lattice, const Scenario& scenario, const PlanResult& plan);
// All primitives from the representative headings, drawn at the origin.
std::string primitives_to_svg(const Lattice& lattice);

// Nav2's state-lattice primitive file (nav2_smac_planner's lattice JSON) for the forward
// primitives: the poses of the last trailer's axle, headings in increasing angle.  Nav2 knows
// nothing of the trailers, so only a lattice whose vertex states are all the straight one can be
// carried (InputError otherwise); Nav2 must not use its analytic (Reeds-Shepp) expansion, which
// ignores the trailers.  SBPL's .mprim is not offered: it assumes uniformly spaced headings.
std::string lattice_to_nav2_json(const Lattice& lattice);

// Writes a temporary file, then renames it over `path` (the certificate format's writer).
using certificate::write_file_atomically;

}  // namespace trailercert::lattice
