# Tests live under tests/<module>/.  Labels: `fast` (unit tests, also run under ASan+UBSan in CI),
# `slow` (tests that take more than about 30 s under ASan+UBSan: their own executables, run in the
# Release step of CI only), `cli` (the command line), `install` (find_package from an installed
# tree), `sdplib` (the SDPLIB accuracy run).
include(GoogleTest)

function(trailercert_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  trailercert_use_build_flags(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS "${T_LABELS}" DISCOVERY_TIMEOUT 60)
endfunction()

set(TRAILERCERT_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared/ folder beside the checkout (reference data); tests skip what is absent")

add_subdirectory(models)
add_subdirectory(deps)
add_subdirectory(cli)
add_subdirectory(install)
add_subdirectory(sdp)
add_subdirectory(ldi)
add_subdirectory(lq)
add_subdirectory(lmi)
add_subdirectory(report)
add_subdirectory(certify)
add_subdirectory(simulate)
add_subdirectory(certificates)
add_subdirectory(lattices)
add_subdirectory(hybrid)
