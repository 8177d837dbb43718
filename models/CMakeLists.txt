# trailercert::models — the bottom of the dependency graph: geometry, kinematics, equilibria,
# error models, Jacobians, intervals, simulation.  Depends on Eigen and (privately) yaml-cpp only.
add_library(trailercert_models
  src/equilibrium.cpp
  src/interval.cpp
  src/jacobian.cpp
  src/kinematics.cpp
  src/simulate.cpp
  src/vehicle.cpp)
add_library(trailercert::models ALIAS trailercert_models)
set_target_properties(trailercert_models PROPERTIES EXPORT_NAME models OUTPUT_NAME trailercert_models)
target_include_directories(trailercert_models PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trailercert_models PUBLIC Eigen3::Eigen PRIVATE yaml-cpp)
target_compile_features(trailercert_models PUBLIC cxx_std_20)
trailercert_use_build_flags(trailercert_models)

install(TARGETS trailercert_models EXPORT trailercertTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
