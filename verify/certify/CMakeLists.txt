# trailercert::certify — the pipeline behind `trailercert certify`: LDI, LQ, LMI, margins,
# simulation, certificate JSON (checked by trailercert::check before it is kept) and the HTML report.
trailercert_add_module(certify
  SOURCES src/certify.cpp src/certificate_json.cpp src/report.cpp
  PUBLIC_LIBS trailercert::ldi trailercert::lmi trailercert::simulate trailercert::check trailercert::models
              nlohmann_json::nlohmann_json
  PRIVATE_LIBS trailercert::lq trailercert::report trailercert::certificate_format)
target_compile_definitions(trailercert_certify PRIVATE TRAILERCERT_VERSION="${PROJECT_VERSION}")
