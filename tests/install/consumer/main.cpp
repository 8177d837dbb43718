// A user's program built against the installed trailercert package.
#include <cmath>
#include <cstdio>

#include <trailercert/models.hpp>
#include <trailercert/certify.hpp>
#include <trailercert/check.hpp>
#include <trailercert/sdp.hpp>

int main() {
  const trailercert::VehicleGeometry v = trailercert::load_vehicle(VEHICLES_DIR "/truck-dolly-trailer.yaml");
  const double limit = trailercert::equilibrium_curvature_limit(v);
  const double expected = 1.0 / std::sqrt(3.9 * 3.9 + 8.0 * 8.0 - 1.7 * 1.7);
  std::printf("%s: equilibrium curvature limit %.6f 1/m\n", v.name.c_str(), limit);
  // The SDP solver from the installed package: min x s.t. x - 2 >= 0 (an LP block).
  trailercert::sdp::Problem p;
  p.num_variables = 1;
  p.blocks = {{trailercert::sdp::BlockKind::lp, 1}};
  p.c = Eigen::VectorXd::Ones(1);
  p.add(1, 0, 0, 0, 1.0);
  p.add(0, 0, 0, 0, 2.0);
  const auto r = trailercert::sdp::solve(p);
  std::printf("sdp: %s, objective %.9f\n", trailercert::sdp::to_string(r.info.status).c_str(), r.info.primal_objective);
  const bool sdp_ok = r.info.status == trailercert::sdp::Status::solved && std::abs(r.info.primal_objective - 2.0) < 1e-7;
  // The certify pipeline (LDI, LQ, LMI) from the installed package, on the bicycle.
  trailercert::CertifyOptions options;
  options.simulate = false;
  const trailercert::CertifyResult c = trailercert::certify(trailercert::load_vehicle(VEHICLES_DIR "/bicycle.yaml"), options);
  std::printf("certify bicycle: %s\n", c.certified ? "certified" : c.reason.c_str());
  // The independent checker from the installed package, on that certificate.
  const trailercert::check::Result checked = trailercert::check::check_certificate(c.certificate, "bicycle");
  std::printf("check: %s\n", checked.Summary().c_str());
  const bool check_ok = checked.verdict == trailercert::check::Verdict::valid;
  return std::abs(limit - expected) < 1e-12 && sdp_ok && c.certified && check_ok ? 0 : 1;
}
