trailercert_add_test(test_hybrid
  SOURCES test_hybrid.cpp
  LIBS trailercert::hybrid trailercert::lattices trailercert::models trailercert::check
  LABELS "fast")
target_compile_definitions(test_hybrid PRIVATE
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles"
  TRAILERCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
