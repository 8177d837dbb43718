trailercert_add_test(test_cli
  SOURCES test_cli.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS "cli;fast")
add_dependencies(test_cli trailercert trailercert-check)
target_compile_definitions(test_cli PRIVATE
  TRAILERCERT_CLI="$<TARGET_FILE:trailercert>"
  TRAILERCERT_CHECK_CLI="$<TARGET_FILE:trailercert-check>"
  TRAILERCERT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/certificates/examples"
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles")
