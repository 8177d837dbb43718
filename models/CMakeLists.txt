# trailercert::models — the bottom of the dependency graph: geometry, kinematics, equilibria,
# error models, Jacobians, intervals, simulation.  Depends on Eigen and (privately) yaml-cpp only.
trailercert_add_module(models
  SOURCES src/equilibrium.cpp src/interval.cpp src/jacobian.cpp src/kinematics.cpp src/parameter_set.cpp
          src/simulate.cpp src/vehicle.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS yaml-cpp)
