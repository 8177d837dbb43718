# Tests live under tests/<module>/.  Labels: `fast` (unit tests, also run under ASan+UBSan in CI),
# `slow` (tests that take more than about 30 s under ASan+UBSan: their own executables, run in the
# Release step of CI only), `cli` (the command line), `install` (find_package from an installed
# tree), `sdplib` (the SDPLIB accuracy run).
include(GoogleTest)

function(trailercert_add_test name)
  # ENVIRONMENT: variables the tests run with, e.g. OPENBLAS_NUM_THREADS=1 where results depend on
  # OpenBLAS's rounding, which changes with its thread count.
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS;ENVIRONMENT" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  trailercert_use_build_flags(${name})
  # `slow` tests start first under ctest -j: a clean build has no CTestCostData.txt, and the
  # longest test (two minutes in Release) started last kept one core idle at the end of the run.
  set(cost 0)
  if("slow" IN_LIST T_LABELS)
    set(cost 100)
  endif()
  set(environment "")
  if(T_ENVIRONMENT)
    set(environment ENVIRONMENT "${T_ENVIRONMENT}")
  endif()
  gtest_discover_tests(${name} PROPERTIES COST ${cost} ${environment} DISCOVERY_TIMEOUT 60)
  # The labels are set by a script of our own, run after the discovered tests are included:
  # gtest_discover_tests flattens its PROPERTIES into one list of names and values, so a second
  # label ("cli;slow") became a property name and the test kept only its first label.
  set(label_script "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
  file(WRITE "${label_script}"
       "if(${name}_TESTS)\n  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS \"${T_LABELS}\")\nendif()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${label_script}")
  if("fast" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY TRAILERCERT_FAST_TEST_TARGETS ${name})
  endif()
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

# `fast_tests` builds what `ctest -L fast` runs and nothing else (no slow, sdplib or benchmark
# executables): the sanitizer step of tools/run-tests.sh builds this target only, since an
# unoptimized ASan + UBSan build of everything costs minutes for tests it never runs.  Every
# trailercert_add_test(... LABELS fast) executable is listed automatically; a fast add_test()
# that runs another target appends it to TRAILERCERT_FAST_TEST_TARGETS beside its add_test().
get_property(trailercert_fast_test_targets GLOBAL PROPERTY TRAILERCERT_FAST_TEST_TARGETS)
add_custom_target(fast_tests)
add_dependencies(fast_tests ${trailercert_fast_test_targets})
