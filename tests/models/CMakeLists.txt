trailercert_add_test(test_models
  SOURCES test_kinematics.cpp test_equilibrium.cpp test_jacobian.cpp test_interval.cpp
          test_simulate.cpp test_vehicle.cpp test_parameter_set.cpp
  LIBS trailercert::models
  LABELS "fast;sanitize"
  # GCC 12 at -O1 warns falsely here (-Wnull-dereference on a std::vector of size n + 1,
  # -Wuse-after-free inside Eigen's aligned_free).
  KEEP_O3)
target_compile_definitions(test_models PRIVATE
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles")
