// trailercert::certify — the whole job for one vehicle and one direction: a proved LDI over the
// parameter set, an LQ gain on the straight path, LMI synthesis of K and P close to it with a
// decay rate, the double-precision margins that the exact checker will confirm, closed-loop
// simulation and Monte Carlo falsification, the certificate (JSON) and the report (HTML).
//
//   CertifyOptions options;                     // options.IsValid(&why) before use
//   options.direction = -1;
//   CertifyResult r = certify(vehicle, options);
//   if (r.certified) write_certificate(r, "out/certificate.json");
//   write_report(r, "out/report.html");
//
// The certificate's claims (docs/certificate-format.md): for every (A, B) in the proved LDI
// (every vertex, every fixed entry within its radius), with A_cl = A + B K,
//   P - margin_P I  > 0    and    -(A_cl' P + P A_cl + 2 eps P) - margin_v I > 0,
// where margin_v exceeds the worst change the fixed entries' radii can make.  certify() hands
// the certificate text to the independent checker (trailercert::check) and keeps it only when
// the checker accepts it: `certified` means certified and checked.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "trailercert/check.hpp"
#include "trailercert/ldi.hpp"
#include "trailercert/lmi.hpp"
#include "trailercert/simulate.hpp"

namespace trailercert {

struct CertifyOptions {
  int direction = -1;                  // -1 backward, +1 forward
  double max_curvature = -1.0;         // kappa-bar; < 0: 0.8 min(kappa_max, equilibrium limit)
  double joint_band = 0.01;            // |beta_r - beta_e(kappa_r)| <= this, every joint [rad]
  double slope_bound = 0.0;            // |d beta_r / ds| <= this, every joint [rad/m]
  double decay_rate = 0.01;            // eps of (4.13) [1/m driven]
  double lmi_margin = 1e-6;            // strict inequalities of the synthesis, relative to S >= I
  std::vector<double> lq_state_weights;  // diag Q; empty: all 1
  double lq_input_weight = 1.0;        // R
  int monte_carlo_runs = 20;
  std::uint64_t seed = 1;
  bool simulate = true;
  ldi::Options ldi;
  // When given, the parameter set itself (e.g. one that covers a lattice's primitives,
  // hybrid::lattice_parameter_set); max_curvature, joint_band and slope_bound are then unused.
  std::optional<ParameterSet> set;

  bool IsValid(std::string* reason = nullptr) const;
  ParameterSet parameter_set(const VehicleGeometry& vehicle) const;
};

struct CertifyTimings {
  double optimization = 0.0, interval_proof = 0.0, lq = 0.0, sdp = 0.0, margins = 0.0, simulation = 0.0, check = 0.0,
         total = 0.0;
};

struct CertifyResult {
  VehicleGeometry vehicle;
  CertifyOptions options;
  ParameterSet set;
  ldi::ProvedLdi ldi;
  Eigen::MatrixXd K_lq, P_lq, K, P;   // P normalized to lambda_min(P) = 1
  lmi::Design design;
  bool certified = false;
  std::string reason;                 // why not, in words
  double decay_rate = 0.0;
  double margin_P = 0.0;              // P - margin_P I > 0 claimed
  double margin_vertices = 0.0;       // every vertex LMI - margin I > 0 claimed
  double perturbation_bound = 0.0;    // what the fixed entries' radii can change, < margin
  double smallest_vertex_eigenvalue = 0.0;
  // Simulation (falsification, not proof)
  sim::ReferencePath reference;
  ParameterSet reference_extent;
  sim::ClosedLoopRun run, open_loop_run;
  sim::MonteCarlo monte_carlo;
  // The certificate text (empty unless certified) and the independent checker's verdict on it.
  std::string certificate;
  check::Result check;
  CertifyTimings seconds;
};

// Throws InputError for options or a parameter set that break a rule; returns with
// certified = false (and reason) when no certificate exists for them.
CertifyResult certify(const VehicleGeometry& vehicle, const CertifyOptions& options);

// The certificate document (format trailercert-certificate v1, docs/certificate-format.md).
nlohmann::json certificate_json(const CertifyResult& result, const std::string& tool_version);
// The version certify() writes into its certificates' "tool" section.
const char* tool_version();

void write_report(const CertifyResult& result, const std::string& path);

}  // namespace trailercert
