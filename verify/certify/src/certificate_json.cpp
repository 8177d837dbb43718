// The certificate document.  Every floating value is a C99 hex-float string so that it
// round-trips exactly (docs/certificate-format.md); plain numbers appear only in the
// informational "solver", "timings" and "simulation" sections.
#include <cstdio>
#include <limits>

#include "trailercert/certify.hpp"

namespace trailercert {
namespace {

using nlohmann::json;

json hex_matrix(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) row.push_back(hex_float(M(i, j)));
    rows.push_back(std::move(row));
  }
  return rows;
}

json hex_vector(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(hex_float(x));
  return a;
}

json vehicle_json(const VehicleGeometry& v) {
  json trailers = json::array();
  for (const TrailerGeometry& t : v.trailers) {
    trailers.push_back({{"name", t.name}, {"length", hex_float(t.length)}, {"hitch_offset", hex_float(t.hitch_offset)}});
  }
  return {{"name", v.name},
          {"truck",
           {{"wheelbase", hex_float(v.truck.wheelbase)},
            {"hitch_offset", hex_float(v.truck.hitch_offset)},
            {"max_steering_angle", hex_float(v.truck.max_steering_angle)},
            {"max_steering_rate", hex_float(v.truck.max_steering_rate)}}},
          {"trailers", trailers}};
}

}  // namespace

std::string hex_float(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%a", value);
  return buffer;
}

json certificate_json(const CertifyResult& r, const std::string& tool_version) {
  json c;
  c["format"] = "trailercert-certificate";
  c["format_version"] = 1;
  c["tool"] = {{"name", "trailercert"}, {"version", tool_version}};
  c["checked"] = false;  // until the independent checker has accepted it
  c["model"] = {{"id", "n-trailer-frenet-path-error"}, {"version", 1},
                {"state", error_state_names(r.vehicle)}, {"input", "kappa_error"},
                {"convention", "x~' = A x~ + B kappa~ per metre driven by the truck's rear axle; kappa = kappa_r + K x~"}};
  c["vehicle"] = vehicle_json(r.vehicle);
  c["direction"] = r.set.direction > 0 ? "forward" : "backward";
  c["parameter_set"] = {{"max_curvature", hex_float(r.set.max_curvature)},
                        {"joint_band", hex_vector(r.set.joint_band)},
                        {"slope_bound", hex_vector(r.set.slope_bound)},
                        {"parameters", r.set.names()},
                        {"lower", hex_vector(r.set.lower())},
                        {"upper", hex_vector(r.set.upper())}};
  json entries = json::array();
  for (const ldi::EntryBound& e : r.ldi.entries) {
    entries.push_back({{"name", e.name}, {"varying", e.varying}, {"lo", hex_float(e.lo)}, {"hi", hex_float(e.hi)}});
  }
  json vertices = json::array();
  for (const ldi::Vertex& v : r.ldi.vertices) vertices.push_back({{"A", hex_matrix(v.A)}, {"B", hex_matrix(v.B)}});
  json boxes = json::array();
  for (const ldi::Box& b : r.ldi.proof.leaves) boxes.push_back({{"lo", hex_vector(b.lo)}, {"hi", hex_vector(b.hi)}});
  c["ldi"] = {{"entries", entries},
              {"vertices", vertices},
              {"fixed_radius", {{"A", hex_matrix(r.ldi.fixed_radius_A)}, {"B", hex_matrix(r.ldi.fixed_radius_B)}}},
              {"proof", {{"method", "interval branch-and-bound, natural and mean-value forms, outward rounding"},
                         {"boxes", boxes},
                         {"boxes_examined", r.ldi.proof.boxes_examined},
                         {"max_depth", r.ldi.proof.max_depth}}}};
  c["controller"] = {{"K", hex_matrix(r.K)}, {"K_lq", hex_matrix(r.K_lq)}};
  c["lyapunov"] = {{"P", hex_matrix(r.P)}};
  c["decay_rate"] = hex_float(r.decay_rate);
  c["margins"] = {{"lyapunov", hex_float(r.margin_P)},
                  {"vertices", hex_float(r.margin_vertices)},
                  {"perturbation_bound", hex_float(r.perturbation_bound)},
                  {"lmi_synthesis", hex_float(r.options.lmi_margin)}};
  const sdp::Info& info = r.design.info;
  c["solver"] = {{"name", "trailercert::sdp"},
                 {"problem", "(4.49)-(4.50): minimize ||Y - K_lq S|| s.t. (4.48), S >= I"},
                 {"status", sdp::to_string(info.status)},
                 {"iterations", info.iterations},
                 {"primal_objective", info.primal_objective},
                 {"dual_objective", info.dual_objective},
                 {"dimacs", info.dimacs},
                 {"seconds", info.seconds},
                 {"distance_to_lq_gain", r.design.objective}};
  c["timings"] = {{"optimization", r.seconds.optimization}, {"interval_proof", r.seconds.interval_proof},
                  {"lq", r.seconds.lq}, {"sdp", r.seconds.sdp}, {"margins", r.seconds.margins},
                  {"simulation", r.seconds.simulation}, {"total", r.seconds.total}};
  if (!r.run.distance.empty()) {
    c["simulation"] = {{"reference", "figure eight, peak curvature 0.8 max_curvature, driven " + std::string(r.set.direction > 0 ? "forward" : "in reverse")},
                       {"closed_loop_end", sim::to_string(r.run.end)},
                       {"closed_loop_final_error_norm", r.run.final_error_norm},
                       {"open_loop_end", sim::to_string(r.open_loop_run.end)},
                       {"monte_carlo", {{"runs", r.monte_carlo.runs}, {"level", r.monte_carlo.level},
                                        {"V_grew", r.monte_carlo.V_grew}, {"left_domain", r.monte_carlo.left_domain},
                                        {"converged", r.monte_carlo.converged}}}};
  }
  return c;
}

}  // namespace trailercert
