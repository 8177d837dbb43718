trailercert_add_test(test_simulate
  SOURCES test_simulate.cpp
  LIBS trailercert::simulate trailercert::lq
  LABELS fast)
target_compile_definitions(test_simulate PRIVATE
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles")
