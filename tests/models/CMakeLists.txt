trailercert_add_test(test_models
  SOURCES test_kinematics.cpp test_equilibrium.cpp test_jacobian.cpp test_interval.cpp
          test_simulate.cpp test_vehicle.cpp test_parameter_set.cpp
  LIBS trailercert::models
  LABELS fast)
target_compile_definitions(test_models PRIVATE
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles")
