# trailercert::certify — the pipeline behind `trailercert certify`: LDI, LQ, LMI, margins,
# simulation, certificate JSON and the HTML report.
trailercert_add_module(certify
  SOURCES src/certify.cpp src/certificate_json.cpp src/report.cpp
  PUBLIC_LIBS trailercert::ldi trailercert::lmi trailercert::simulate trailercert::models nlohmann_json::nlohmann_json
  PRIVATE_LIBS trailercert::lq trailercert::report)
