// trailercert::hybrid — the lattice planner + path-following controller as a hybrid system
// (thesis Section 3.5.1, Paper D; docs/hybrid.md has the mathematics).
//
// Each motion primitive m is a mode.  Along it the controller kappa = kappa_r + K_d x~ (the
// certified gain of the primitive's direction d) tracks the nominal path; linearized, the error
// obeys x~' = (A(p(s)) + B(p(s)) K_d) x~ per metre driven, and its transition map over the
// primitive, Phi_m, takes the error at the start vertex to the error at the end vertex.  A plan
// is a sequence of primitives, so the error at the vertices obeys the switched linear system
//   x~_{k+1} = Phi_{sigma_{k+1}} x~_k,    sigma_{k+1} may follow sigma_k (end vertex = start vertex)
// under the planner's rules (Constraints: allowed primitives, forbidden successions, min dwell).
//
//   Lattice lattice = lattice::load_lattice("lattice.json");
//   std::vector<ControllerCertificate> c = {read_controller_certificate("backward.json"), ...};
//   SwitchedSystem sys = lattice_switched_system(lattice, c);      // the maps Phi_m
//   StabilityAnalysis a = analyze(sys, {}, AnalysisOptions{});      // CQLF, graph MLF, JSR bounds
//   Pruning pr = prune(sys, PruneOptions{});                        // constraints that make it stable
//   if (pr.certified) {
//     nlohmann::json rules = constraints_json(pr.constraints, pr.system);   // lattice plan --constraints
//     nlohmann::json cert = hybrid_certificate_json(pr, lattice.vehicle, c, "lattice.json",
//                                                   fingerprint(lattice_text), version);  // check it
//   }
//
// Three tests of stability (docs/hybrid.md):
//   1. common quadratic Lyapunov function:  Phi_m' P Phi_m <= rho^2 P for every allowed m;
//   2. multiple Lyapunov functions on the succession graph: one P per node (the class of the
//      last primitive: direction, end vertex state and end heading, and a dwell counter), one
//      LMI per edge  Phi_j' P_{node after j} Phi_j <= rho^2 P_{node before j};
//   3. joint spectral radius bounds on the graph: lower from the spectral radii of products along
//      its cycles (a cycle with rho(product)^(1/length) >= 1 proves instability), upper from the
//      smallest rho for which test 1 or 2 is feasible.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "trailercert/lattices.hpp"
#include "trailercert/models.hpp"
#include "trailercert/sdp.hpp"

namespace trailercert::hybrid {

// ------------------------------------------------------------------------ controllers

// The parts of a continuous-time certificate (trailercert-certificate v1) that the hybrid
// analysis uses.  Read only after the checker has accepted the file.
struct ControllerCertificate {
  std::string source;
  VehicleGeometry vehicle;
  int direction = -1;
  Eigen::RowVectorXd K;
  Eigen::MatrixXd P;
  double decay_rate = 0.0;
  ParameterSet set;
  std::string fingerprint;  // FNV-1a 64 of the file's bytes, recorded in the hybrid certificate
};
// Throws InputError (file, field, value, rule) for a file that is not a valid certificate; the
// checker is run on it first, so a certificate whose claims are false is refused too.
ControllerCertificate read_controller_certificate(const std::string& path);

// ------------------------------------------------------------------ nominal paths, maps

// The nominal path point at lattice state z = (x, y, theta, beta..., alpha, omega): kappa_r =
// tan(alpha) / L1 (2.12), the joints, and d beta_r / ds per metre of the last axle's path (the
// convention of the error model (4.35)).
NominalPathPoint<double> nominal_point(const VehicleGeometry& vehicle, int direction, const Eigen::VectorXd& z);

// The nominal path of a primitive, sample by sample: on [s_k, s_{k+1}] it is the model's solution
// from sample z_k under the sample's steering acceleration u_k (the primitive's own controls).
// Parameter vector p = (kappa_r, beta_r - beta_e(kappa_r), d beta_r / ds) of
// models/parameter_set.hpp at lattice state z.  Beyond the equilibrium curvature limit
// (curvature_limit; < 0: computed) beta_e does not exist and delta is infinite.
std::vector<double> primitive_parameters(const VehicleGeometry& vehicle, int direction, const Eigen::VectorXd& z,
                                         double curvature_limit = -1.0);

// A rigorous enclosure of the parameters on the whole primitive, between samples included: on
// every interval a Picard (a priori) enclosure Z of the joint and steering states is found in
// interval arithmetic (z_k + [0, h] f(Z, u_k) inside Z proves the solution stays in Z), and p is
// enclosed on Z.  Returns per parameter the largest |.| (the ParameterSet's symmetric bounds).
struct PrimitiveExtent {
  int primitive = 0;
  int direction = 1;
  std::vector<double> sample_max;  // max |p_i| over the samples alone
  std::vector<double> proved_max;  // max |p_i| over the enclosures (>= sample_max)
  // The parametrization needs |kappa_r| below the equilibrium curvature limit (beta_e exists);
  // beyond it delta is infinite and no parameter set of this kind contains the primitive.
  bool representable = true;
};
PrimitiveExtent primitive_extent(const VehicleGeometry& vehicle, const lattice::Primitive& primitive);

// The parameter set of one direction that covers every representable primitive of that
// direction: the union of their proved extents, widened by `relative_margin`.  `extents`
// receives every primitive's extent (representable or not).
ParameterSet lattice_parameter_set(const lattice::Lattice& lattice, int direction, double relative_margin = 0.02,
                                   std::vector<PrimitiveExtent>* extents = nullptr);
// Primitives whose proved extent is not inside `set` (same direction), with the parameters that
// stick out.
struct Outside {
  int primitive = 0;
  std::vector<std::string> parameters;
};
std::vector<Outside> primitives_outside(const lattice::Lattice& lattice, const ParameterSet& set);

struct TransitionOptions {
  int substeps = 8;  // RK4 steps per sample interval; the error estimate uses twice as many
};

// Phi_m of the variational equation x~' = (A + B K) x~ along the primitive, RK4 jointly with the
// nominal state.  `error_estimate` receives max |Phi_sub - Phi_2sub| (Richardson: the error of
// the finer one is about a fifteenth of it).
Eigen::MatrixXd transition_map(const VehicleGeometry& vehicle, const lattice::Primitive& primitive,
                               const Eigen::RowVectorXd& K, const TransitionOptions& options = {},
                               double* error_estimate = nullptr);

// ----------------------------------------------------------------------- switched system

struct Mode {
  int id = 0;             // the primitive id (or any label)
  int direction = 1;
  int start_vertex = 0;   // vertex state classes: j may follow i when end_vertex(i) == start_vertex(j)
  int end_vertex = 0;
  int lyapunov_class = 0; // P of the node after this mode (modes of one class share it)
  double length = 0.0;    // metres driven
  Eigen::MatrixXd Phi;
  double radius = 0.0;    // the map is known to within this in every entry (numerical estimate)
};

struct SwitchedSystem {
  std::vector<Mode> modes;
  std::vector<std::string> class_names;  // per lyapunov_class
  int states = 0;
  int index_of(int id) const;  // -1 when absent
};

// Mode m's start and end vertex classes are (heading, vertex state); its Lyapunov class is
// (direction, end heading, end vertex state).  One controller certificate per direction that the
// lattice uses (InputError otherwise, or when a certificate's vehicle is not the lattice's).
SwitchedSystem lattice_switched_system(const lattice::Lattice& lattice,
                                       const std::vector<ControllerCertificate>& controllers,
                                       const TransitionOptions& options = {},
                                       const std::function<void(const std::string&)>& progress = {});

// The planner's rules (lattice::Constraints with mode ids).  A succession i -> j is admitted when
// both are allowed, end_vertex(i) == start_vertex(j), (i, j) is not forbidden, and, when the
// direction changes, at least min_dwell modes of i's direction ran in a row before j.
using lattice::Constraints;
bool allowed(const Constraints& c, int id);
bool forbidden(const Constraints& c, int i, int j);

// The succession graph with dwell counters: node (class of the last mode, run length capped at
// max(min_dwell, 1)).  Edge (node a, mode j, node b) per admitted succession.
struct Graph {
  struct Node {
    int lyapunov_class = 0;
    int direction = 1;
    int run = 1;  // consecutive modes in this direction, capped
  };
  struct Edge {
    int from = 0;  // node
    int mode = 0;  // index into modes
    int to = 0;    // node
  };
  std::vector<Node> nodes;
  std::vector<Edge> edges;
};
Graph succession_graph(const SwitchedSystem& sys, const Constraints& constraints);

struct AnalysisOptions {
  int cycle_length = 3;            // products of up to this many modes for the lower bound
  double rho_tolerance = 1e-4;     // bisection on rho ...
  int bisection_steps = 8;         // ... for at most this many solves after the first
  double margin = 1e-6;            // P >= I, edge LMIs strict by this (relative to P >= I)
  sdp::LinearSolver linear_solver = sdp::LinearSolver::automatic;
};

struct CycleBound {
  double rho = 0.0;               // rho(product)^(1/length)
  std::vector<int> modes;         // mode indices along the cycle
};

struct LyapunovResult {
  bool feasible = false;
  double rho = 0.0;               // the smallest rho found feasible (bisection)
  std::vector<Eigen::MatrixXd> P; // one per node (graph) or one (common)
  int sdp_solves = 0;
  int blocks = 0, variables = 0;  // of the last SDP
  double seconds = 0.0;
  bool sparse_schur = false;
  std::string message;
};

struct StabilityAnalysis {
  CycleBound lower;               // the largest found
  LyapunovResult common;          // test 1
  LyapunovResult graph;           // test 2 (the one the certificate records)
  double seconds_cycles = 0.0;
  bool stable() const { return graph.feasible && graph.rho < 1.0; }
};

// Lower bound by cycles of the graph up to cycle_length modes; upper bounds by bisection on rho
// in [lower, rho_max] for the CQLF over the modes in the graph and the graph MLF.
// Exact: cycles of the (mode, run counter) state graph the constraints admit, each repeatable.
CycleBound cycle_lower_bound(const SwitchedSystem& sys, const Constraints& constraints, int max_length);
LyapunovResult common_lyapunov(const SwitchedSystem& sys, const Graph& graph, const AnalysisOptions& options);
LyapunovResult graph_lyapunov(const SwitchedSystem& sys, const Graph& graph, const AnalysisOptions& options,
                              double rho_target = -1.0);  // > 0: one feasibility solve at that rho
// known_feasible > 0: the graph LMI is known feasible at that rho (the bisection's upper end).
StabilityAnalysis analyze(const SwitchedSystem& sys, const Constraints& constraints,
                          const AnalysisOptions& options = {}, bool run_common = true, double known_feasible = -1.0);

// ------------------------------------------------------------------------------ pruning

struct PruneOptions {
  AnalysisOptions analysis;
  Constraints initial;        // where pruning starts (e.g. only the primitives a certificate covers)
  double target_rho = 0.999;  // the certificate states rho below this
  int max_min_dwell = 6;      // try min_dwell 0..this before forbidding successions
  int max_rounds = 200;       // successions forbidden one by one at most this many times
};

struct Pruning {
  bool certified = false;
  SwitchedSystem system;       // the input with the Lyapunov classes pruning split off      // the constrained graph has an MLF with rho < target_rho
  Constraints constraints;
  StabilityAnalysis before, after;
  LyapunovResult certificate;    // the graph LMI at the certificate's rho (between after's and the target)
  std::vector<std::string> log;  // what was tried, in words
  std::string reason;            // when not certified
};

// Finds constraints that make the switched system stable, as few as needed: first the smallest
// min_dwell (direction changes only after that many primitives) that makes the graph LMI
// feasible below target_rho; if none up to max_min_dwell does, successions on the worst cycle
// (the lower bound's) are forbidden one at a time, then modes whose own map is unstable.
Pruning prune(const SwitchedSystem& sys, const PruneOptions& options = {},
              const std::function<void(const std::string&)>& progress = {});

// What entrywise errors of at most `radius` in Phi can change Phi' P_to Phi, in the 2-norm:
// sum|P_to| n r (2 sum|Phi| + n r) (docs/certificate-format.md, hybrid "edge-lmi").
double edge_perturbation(const Eigen::MatrixXd& P_to, const Eigen::MatrixXd& Phi, double radius);
// Over the graph's edges with one P per node, in double: the smallest
// lambda_min(rho^2 P_a - Phi' P_b Phi) - edge_perturbation (> 0: every edge LMI has room for the
// maps' radii), and the largest edge_perturbation.
struct EdgeSlack {
  double slack = 0.0;
  double largest_perturbation = 0.0;
};
EdgeSlack edge_slack(const SwitchedSystem& sys, const Graph& graph, const std::vector<Eigen::MatrixXd>& P, double rho);

// The primitive constraints file (format "trailercert-constraints", version 1) that
// lattice::load_constraints reads.
nlohmann::json constraints_json(const Constraints& constraints, const SwitchedSystem& sys);

// The hybrid certificate (format "trailercert-hybrid-certificate", version 1,
// docs/certificate-format.md "Hybrid certificates"): the modes with their maps and radii, the
// constraints, the node Lyapunov matrices, rho and the margins; the checker rebuilds the graph
// and proves every edge LMI exactly.  `controllers` and the lattice are recorded by fingerprint.
// Throws std::runtime_error when pruning.certified is false.
nlohmann::json hybrid_certificate_json(const Pruning& pruning, const VehicleGeometry& vehicle,
                                       const std::vector<ControllerCertificate>& controllers,
                                       const std::string& lattice_source, const std::string& lattice_fingerprint,
                                       const std::string& tool_version);
// 64-bit FNV-1a of bytes as 16 hex digits: a fingerprint for the record, not a security hash.
std::string fingerprint(const std::string& bytes);

// ------------------------------------------------------------------- closed-loop simulation

struct PlanSimulationOptions {
  int runs = 20;
  std::uint64_t seed = 1;
  double initial_error = 0.05;   // |initial x~| scale: each component ~ N(0, this^2)
  double disturbance = 0.01;     // a kick ~ N(0, this^2) per component at every vertex
  double divergence = 5.0;       // |x~| above this counts as diverged
};
struct PlanSimulation {
  std::vector<double> distance;               // driven, at each vertex
  std::vector<std::vector<double>> error_norm;  // per run, |x~| at each vertex
  // per run, |x~| along the path: (distance driven, |x~|) every 0.5 m and at the vertices
  std::vector<std::vector<std::array<double, 2>>> trace;
  double max_error = 0.0, final_error_median = 0.0;
  int diverged = 0;                            // runs that left the domain or grew past divergence
};
// The nonlinear closed loop (sim::simulate_closed_loop on each primitive's nominal path, the error
// carried across vertices) along a plan (ordered primitive ids) with the certified gains; seeded.
PlanSimulation simulate_plan(const lattice::Lattice& lattice, const std::vector<ControllerCertificate>& controllers,
                             const std::vector<int>& primitive_ids, const PlanSimulationOptions& options = {});
// The error norms along two simulations (e.g. without and with constraints) as an SVG plot
// (the first eight runs of each).
std::string plan_simulation_svg(const std::vector<std::pair<std::string, PlanSimulation>>& runs);

}  // namespace trailercert::hybrid
