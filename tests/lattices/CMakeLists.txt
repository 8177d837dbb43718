trailercert_add_test(test_lattices
  SOURCES test_lattices.cpp
  LIBS trailercert::lattices trailercert::models
  LABELS "fast")
# ctest runs every test in its own process; the tiny lattice's OCPs are cached here so that only
# the first process runs Ipopt.  Emptied whenever the test binary is rebuilt, so that a cache
# never outlives the code that filled it.
set(lattice_test_cache "${CMAKE_CURRENT_BINARY_DIR}/lattice-test-cache")
add_custom_command(TARGET test_lattices POST_BUILD COMMAND ${CMAKE_COMMAND} -E rm -rf "${lattice_test_cache}")
target_compile_definitions(test_lattices PRIVATE
  TRAILERCERT_LATTICE_TEST_CACHE="${lattice_test_cache}"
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
