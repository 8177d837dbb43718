trailercert_add_test(test_ldi
  SOURCES test_ldi.cpp
  LIBS trailercert::ldi
  LABELS fast)
target_compile_definitions(test_ldi PRIVATE
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles")
