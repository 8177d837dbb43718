# The `trailercert` command line: the top of the dependency graph.
add_executable(trailercert
  trailercert/main.cpp
  trailercert/model_commands.cpp
  trailercert/sdp_commands.cpp
  trailercert/certify_commands.cpp
  trailercert/check_commands.cpp
  trailercert/lattice_commands.cpp
  trailercert/hybrid_commands.cpp)
target_link_libraries(trailercert PRIVATE trailercert::models trailercert::sdp trailercert::certify trailercert::report
                      trailercert::check trailercert::lattices trailercert::hybrid CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(trailercert PRIVATE TRAILERCERT_VERSION="${PROJECT_VERSION}")
trailercert_use_build_flags(trailercert)
install(TARGETS trailercert EXPORT trailercertTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The checker alone: the certificate format, models, GMP and CLI11 — nothing of synthesis or
# verify, no NLopt (tests/certificates checks its link line).
add_executable(trailercert-check trailercert-check/main.cpp trailercert/check_commands.cpp)
target_link_libraries(trailercert-check PRIVATE trailercert::check CLI11::CLI11)
target_compile_definitions(trailercert-check PRIVATE TRAILERCERT_VERSION="${PROJECT_VERSION}")
trailercert_use_build_flags(trailercert-check)
install(TARGETS trailercert-check EXPORT trailercertTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The SDP solver alone: the solver library, CLI11 and nlohmann-json (tests/cli checks its link
# line).  tools/benchmarks/sdp.py times it against CSDP and SDPA, whole process.
add_executable(trailercert-sdp trailercert-sdp/main.cpp trailercert/sdp_commands.cpp)
target_link_libraries(trailercert-sdp PRIVATE trailercert::sdp CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(trailercert-sdp PRIVATE TRAILERCERT_VERSION="${PROJECT_VERSION}")
trailercert_use_build_flags(trailercert-sdp)
install(TARGETS trailercert-sdp EXPORT trailercertTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
