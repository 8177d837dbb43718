trailercert_add_test(test_certify
  SOURCES test_certify.cpp
  LIBS trailercert::certify
  LABELS fast)
target_compile_definitions(test_certify PRIVATE
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles")
