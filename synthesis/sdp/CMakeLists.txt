# trailercert::sdp — our primal–dual interior-point SDP solver.  No dependence on the rest of
# trailercert: Eigen (dense linear algebra) and CHOLMOD (sparse Schur complements) only.
add_library(trailercert_sdp
  src/problem.cpp
  src/schur.cpp
  src/solver.cpp)
add_library(trailercert::sdp ALIAS trailercert_sdp)
set_target_properties(trailercert_sdp PROPERTIES EXPORT_NAME sdp OUTPUT_NAME trailercert_sdp)
target_include_directories(trailercert_sdp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(trailercert_sdp PUBLIC Eigen3::Eigen PRIVATE trailercert_deps::cholmod)
target_compile_features(trailercert_sdp PUBLIC cxx_std_20)
trailercert_use_build_flags(trailercert_sdp)

install(TARGETS trailercert_sdp EXPORT trailercertTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
