trailercert_add_test(test_lattices
  SOURCES test_lattices.cpp
  LIBS trailercert::lattices trailercert::models
  LABELS "fast")
target_compile_definitions(test_lattices PRIVATE
  TRAILERCERT_LATTICE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles"
  TRAILERCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

trailercert_add_test(test_lattice_cli
  SOURCES test_lattice_cli.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS "cli;fast")
add_dependencies(test_lattice_cli trailercert)
target_compile_definitions(test_lattice_cli PRIVATE
  TRAILERCERT_CLI="$<TARGET_FILE:trailercert>"
  TRAILERCERT_LATTICE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles"
  TRAILERCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
