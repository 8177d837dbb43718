trailercert_add_test(test_exact
  SOURCES test_exact.cpp
  LIBS trailercert::check trailercert_deps::gmpxx
  LABELS "fast;sanitize")
# The private arithmetic of the checker is tested directly.
target_include_directories(test_exact PRIVATE ${PROJECT_SOURCE_DIR}/certificates/check/src)

trailercert_add_test(test_check
  SOURCES test_check.cpp
  LIBS trailercert::check nlohmann_json::nlohmann_json
  LABELS "fast;sanitize")

# Mutations of the default certificate (1,024 vertices): each checks the whole certificate, 2-3 s
# under ASan at -O0 (130-160 CPU-seconds for all), so they are not labelled sanitize; the
# sanitizer build runs test_check's CheckRejections.* on the smallest certificate instead.
trailercert_add_test(test_check_mutations
  SOURCES test_check_mutations.cpp
  LIBS trailercert::check nlohmann_json::nlohmann_json
  LABELS "fast")
foreach(test IN ITEMS test_check test_check_mutations)  # check_test_support.hpp reads the examples
  target_compile_definitions(${test} PRIVATE TRAILERCERT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/certificates/examples")
endforeach()

# The checker is independent: its standalone binary links nothing of synthesis or verify, no
# NLopt, no Ipopt, no CHOLMOD (shared libraries by ldd, our static ones by their symbols).
add_test(NAME CheckerIndependence.LinksOnlyFormatModelsAndGmp
  COMMAND sh -c "[ -x \"$1\" ] || exit 1; ldd \"$1\" | grep -E 'nlopt|ipopt|cholmod|suitesparse' && exit 1; nm -C \"$1\" | grep -E 'trailercert::(sdp|lmi|lq|ldi|sim|report)::|trailercert::certify\\(|trailercert::certificate_json' && exit 1; exit 0" sh $<TARGET_FILE:trailercert-check>)
set_tests_properties(CheckerIndependence.LinksOnlyFormatModelsAndGmp PROPERTIES LABELS "fast;cli")

# Every shipped example certificate passes `trailercert check` (the CI step users copy).
file(GLOB TRAILERCERT_EXAMPLE_CERTIFICATES ${PROJECT_SOURCE_DIR}/certificates/examples/*.json)
add_test(NAME ShippedCertificates.CheckedByTheCli
  COMMAND $<TARGET_FILE:trailercert> check ${TRAILERCERT_EXAMPLE_CERTIFICATES})
set_tests_properties(ShippedCertificates.CheckedByTheCli PROPERTIES LABELS "cli")

# The JSON Schema agrees with the shipped certificates (Debian's python3-jsonschema).
add_test(NAME CertificateSchema.ValidatesTheShippedCertificates
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validate_schema.py
          ${PROJECT_SOURCE_DIR}/docs/certificate.schema.json ${PROJECT_SOURCE_DIR}/certificates/examples)
set_tests_properties(CertificateSchema.ValidatesTheShippedCertificates PROPERTIES LABELS "fast")

# Hybrid certificates (trailercert-hybrid-certificate): hand-made switched systems and mutations.
trailercert_add_test(test_check_hybrid
  SOURCES test_check_hybrid.cpp
  LIBS trailercert::check nlohmann_json::nlohmann_json
  LABELS "fast;sanitize")
add_test(NAME CertificateSchema.ValidatesHybridCertificates
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validate_hybrid_schema.py
          ${PROJECT_SOURCE_DIR}/docs/certificate.schema.json ${PROJECT_SOURCE_DIR}/certificates/examples)
set_tests_properties(CertificateSchema.ValidatesHybridCertificates PROPERTIES LABELS "fast")
