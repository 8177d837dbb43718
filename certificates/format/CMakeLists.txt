# trailercert::certificate_format — names, versions, the exact number encoding and the strict JSON
# reader of docs/certificate-format.md.  Depends on nlohmann-json only.
trailercert_add_module(certificate_format
  SOURCES src/format.cpp
  PUBLIC_LIBS nlohmann_json::nlohmann_json)
