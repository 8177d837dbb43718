trailercert_add_test(test_hybrid
  SOURCES test_hybrid.cpp
  LIBS trailercert::hybrid trailercert::check
  LABELS "fast")
target_compile_definitions(test_hybrid PRIVATE
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles"
  TRAILERCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The default lattice and its 256 transition maps: seconds in Release, minutes under ASan.
trailercert_add_test(test_hybrid_lattice
  SOURCES test_hybrid_lattice.cpp
  LIBS trailercert::hybrid trailercert::lattices trailercert::models trailercert::check
  LABELS "slow")
target_compile_definitions(test_hybrid_lattice PRIVATE
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles"
  TRAILERCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

trailercert_add_test(test_hybrid_cli
  SOURCES test_hybrid_cli.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS "cli;slow")
add_dependencies(test_hybrid_cli trailercert trailercert-check)
target_compile_definitions(test_hybrid_cli PRIVATE
  TRAILERCERT_CLI="$<TARGET_FILE:trailercert>"
  TRAILERCERT_CHECK="$<TARGET_FILE:trailercert-check>"
  TRAILERCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
