// report.html: one self-contained file (inline SVG) that shows what was certified and how the
// nonlinear closed loop behaves.
#include <sstream>

#include "trailercert/certify.hpp"
#include "trailercert/report.hpp"

namespace trailercert {
namespace {

namespace rp = report;

std::string matrix_text(const Eigen::MatrixXd& M) {
  std::ostringstream os;
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) os << (j ? "  " : "") << rp::format_number(M(i, j), 8);
    os << '\n';
  }
  return os.str();
}

}  // namespace

void write_report(const CertifyResult& r, const std::string& path) {
  const std::string direction = r.set.direction > 0 ? "forward" : "backward";
  rp::HtmlDocument doc("trailercert: " + r.vehicle.name + " (" + direction + ")");
  doc.status_banner(r.certified ? "certified and checked: V = x'Px decreases at rate >= " +
                                      rp::format_number(r.decay_rate) + " per metre on the whole proved LDI"
                                : "not certified: " + r.reason,
                    r.certified);

  doc.heading("Parameter set");
  std::vector<std::vector<std::string>> rows{{"direction", direction},
                                             {"max |kappa_r| [1/m]", rp::format_number(r.set.max_curvature)}};
  const std::vector<std::string> names = r.set.names();
  const std::vector<double> lo = r.set.lower(), hi = r.set.upper();
  for (std::size_t i = 1; i < names.size(); ++i) rows.push_back({names[i], "[" + rp::format_number(lo[i]) + ", " + rp::format_number(hi[i]) + "]"});
  doc.table({"parameter", "range"}, rows);

  doc.heading("LDI: proved entry ranges");
  doc.paragraph(std::to_string(r.ldi.varying().size()) + " entries vary, " + std::to_string(r.ldi.vertices.size()) +
                " vertices; interval proof on " + std::to_string(r.ldi.proof.leaves.size()) + " boxes (" +
                std::to_string(r.ldi.proof.boxes_examined) + " examined).");
  rp::RangePlot ranges{.title = "Entries of (A, B) that vary", .x_label = "value"};
  ranges.mark_label = "straight path";
  std::vector<std::vector<std::string>> entry_rows;
  for (const ldi::EntryBound& e : r.ldi.entries) {
    if (!e.varying) continue;
    ranges.bars.push_back({.label = e.name, .lo = e.lo, .hi = e.hi, .mark = e.straight});
    entry_rows.push_back({e.name, rp::format_number(e.lo, 8), rp::format_number(e.hi, 8), rp::format_number(e.found_lo, 8),
                          rp::format_number(e.found_hi, 8)});
  }
  doc.raw_svg(rp::svg(ranges));
  doc.table({"entry", "proved lo", "proved hi", "attained lo", "attained hi"}, entry_rows);

  if (r.certified) {
    doc.heading("Controller and Lyapunov matrix");
    doc.paragraph("kappa = kappa_r + K x~ with x~ = (z~, theta~, beta~...) in the order of `trailercert model linearize`.");
    doc.preformatted("K    = " + matrix_text(r.K) + "K_LQ = " + matrix_text(r.K_lq) + "P =\n" + matrix_text(r.P));
    doc.table({"margin", "value"},
              {{"P - m I > 0, m", rp::format_number(r.margin_P)},
               {"vertex LMIs - m I > 0, m", rp::format_number(r.margin_vertices)},
               {"fixed-entry perturbation bound", rp::format_number(r.perturbation_bound)},
               {"distance ||Y - K_LQ S||", rp::format_number(r.design.objective)}});
  }

  if (!r.run.distance.empty()) {
    doc.heading("Closed loop on a figure eight (" + direction + ")");
    doc.paragraph("Nonlinear simulation, falsification only.  Closed loop: " + sim::to_string(r.run.end) +
                  ", final |x~| = " + rp::format_number(r.run.final_error_norm) + ".  With K = 0: " +
                  sim::to_string(r.open_loop_run.end) + ".");
    rp::LinePlot plane{.title = "Reference path and closed-loop trajectory (last axle)", .x_label = "x [m]", .y_label = "y [m]"};
    plane.equal_aspect = true;
    plane.series.push_back({.label = "reference", .x = r.reference.x, .y = r.reference.y, .dashed = true});
    plane.series.push_back({.label = "closed loop", .x = r.run.x, .y = r.run.y});
    if (!r.run.x.empty()) plane.markers.push_back({r.run.x.front(), r.run.y.front(), "start"});
    doc.raw_svg(rp::svg(plane));

    rp::LinePlot errors{.title = "Error states", .x_label = "distance driven [m]", .y_label = "error"};
    const std::size_t nx = r.run.error.front().size();
    const std::vector<std::string> state_names = error_state_names(r.vehicle);
    for (std::size_t k = 0; k < nx; ++k) {
      rp::Series s{.label = state_names[k] + "~" + (k == 0 ? " [m]" : " [rad]"), .x = r.run.distance};
      for (const Eigen::VectorXd& e : r.run.error) s.y.push_back(e(static_cast<Eigen::Index>(k)));
      errors.series.push_back(std::move(s));
    }
    doc.raw_svg(rp::svg(errors));

    rp::LinePlot lyapunov{.title = "V(x~) = x~' P x~", .x_label = "distance driven [m]", .y_label = "V", .log_y = true};
    lyapunov.series.push_back({.label = "V", .x = r.run.distance, .y = r.run.V});
    doc.raw_svg(rp::svg(lyapunov));

    const sim::MonteCarlo& mc = r.monte_carlo;
    doc.heading("Monte Carlo falsification");
    doc.table({"runs", "level V = c", "V grew", "left domain", "converged"},
              {{std::to_string(mc.runs), rp::format_number(mc.level), std::to_string(mc.V_grew),
                std::to_string(mc.left_domain), std::to_string(mc.converged)}});
    std::vector<std::vector<std::string>> ext{{"max |kappa_r|", rp::format_number(r.reference_extent.max_curvature)}};
    for (std::size_t k = 0; k < r.reference_extent.joint_band.size(); ++k) {
      ext.push_back({"joint band " + std::to_string(k), rp::format_number(r.reference_extent.joint_band[k])});
      ext.push_back({"slope " + std::to_string(k), rp::format_number(r.reference_extent.slope_bound[k])});
    }
    doc.paragraph("The reference's own extent (it need not lie inside the certified parameter set; where it does not, "
                  "the certificate says nothing about it and the simulation is a stress test):");
    doc.table({"quantity", "value"}, ext);
  }

  doc.heading("Timings [s]");
  doc.table({"global optimization", "interval proof", "LQ", "SDP", "simulation", "total"},
            {{rp::format_number(r.seconds.optimization), rp::format_number(r.seconds.interval_proof),
              rp::format_number(r.seconds.lq), rp::format_number(r.seconds.sdp), rp::format_number(r.seconds.simulation),
              rp::format_number(r.seconds.total)}});
  rp::write_file_atomically(path, doc.str());
}

}  // namespace trailercert
