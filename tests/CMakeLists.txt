# Tests live under tests/<module>/.  Labels: `fast` (unit tests), `slow` (tests that take more than
# about 30 s under ASan+UBSan: their own executables), `sanitize` (the executables CI also builds
# and runs under ASan+UBSan: the modules at the bottom of the dependency graph), `cli` (the command
# line), `install` (find_package from an installed tree), `sdplib` (the SDPLIB accuracy run).
include(GoogleTest)

function(trailercert_add_test name)
  # ENVIRONMENT: variables the tests run with, e.g. OPENBLAS_NUM_THREADS=1 where results depend on
  # OpenBLAS's rounding, which changes with its thread count.
  # KEEP_O3: the test's sources are compiled at the libraries' -O3 in Release (see below).
  cmake_parse_arguments(T "KEEP_O3" "" "SOURCES;LIBS;LABELS;ENVIRONMENT" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  trailercert_use_build_flags(${name})
  # Test code is compiled at -O1 in Release: the libraries it tests keep -O3, and the tests spend
  # their time in them, while GCC compiles test sources at -O1 in three quarters of the time of
  # -O3 (test_sdp: 51 s against 68 s).  The last -O on the command line wins.
  if(NOT T_KEEP_O3)
    target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  endif()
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
  if("sanitize" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY TRAILERCERT_SANITIZE_TEST_TARGETS ${name})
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

# `sanitize_tests` builds what `ctest -L sanitize` runs and nothing else: the sanitizer step of
# tools/run-tests.sh builds this target only.  Every trailercert_add_test(... LABELS sanitize)
# executable is listed automatically.  The label covers the certificate format and checker (the
# code that reads untrusted files and decides), the SDP solver (raw BLAS and CHOLMOD buffers,
# strided views) and the models; an ASan + UBSan build of the whole tree and its tests took
# 11 of the suite's 25 minutes on a 2-core machine, over CI's 20-minute budget.
get_property(trailercert_sanitize_test_targets GLOBAL PROPERTY TRAILERCERT_SANITIZE_TEST_TARGETS)
add_custom_target(sanitize_tests)
add_dependencies(sanitize_tests ${trailercert_sanitize_test_targets})
