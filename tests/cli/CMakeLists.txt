trailercert_add_test(test_cli
  SOURCES test_cli.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS "cli;fast"
  ENVIRONMENT OPENBLAS_NUM_THREADS=1)  # its threads' start and end cost seconds on a busy machine
add_dependencies(test_cli trailercert trailercert-check trailercert-sdp)
# `trailercert-sdp` is the static front end where it is built (tools/CMakeLists.txt,
# TRAILERCERT_SDP_STATIC_FRONT), and the target trailercert-sdp then the full executable it
# hands over to, trailercert-sdp-full.
get_property(sdp_front GLOBAL PROPERTY TRAILERCERT_SDP_FRONT)
if(sdp_front)
  add_dependencies(test_cli trailercert-sdp-front)
  set(sdp_cli "$<TARGET_FILE:trailercert-sdp-front>")
  target_compile_definitions(test_cli PRIVATE TRAILERCERT_SDP_FULL_CLI="$<TARGET_FILE:trailercert-sdp>"
                             TRAILERCERT_SDPLIB_DIR="${TRAILERCERT_SHARED_DIR}/data/sdplib")
  get_property(sdp_front_blas GLOBAL PROPERTY TRAILERCERT_SDP_FRONT_BLAS)
  if(sdp_front_blas)  # OpenBLAS linked into the front end (TRAILERCERT_SDP_FRONT_BLAS)
    target_compile_definitions(test_cli PRIVATE TRAILERCERT_SDP_FRONT_BLAS)
    # The front end's results are bit for bit the full executable's where the BLAS and LAPACK
    # the latter loads (the sonames its trampolines open, beside the BLAS found, through
    # Debian's alternatives) are one OpenBLAS of the archive's release (libopenblasp-r0.3.21.so
    # against libopenblas-r0.3.21.a).
    get_property(lazy_sonames GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_LAZY)
    list(GET lazy_sonames 0 blas_soname)
    list(GET lazy_sonames 1 lapack_soname)
    list(GET BLAS_LIBRARIES 0 blas_library)
    get_filename_component(blas_directory "${blas_library}" DIRECTORY)
    get_filename_component(runtime_blas "${blas_directory}/${blas_soname}" REALPATH)
    get_filename_component(runtime_lapack "${blas_directory}/${lapack_soname}" REALPATH)
    get_filename_component(runtime_directory "${runtime_blas}" DIRECTORY)
    get_filename_component(lapack_directory "${runtime_lapack}" DIRECTORY)
    get_filename_component(runtime_openblas "${runtime_directory}/libopenblas.so.0" REALPATH)
    if(NOT lapack_directory STREQUAL runtime_directory)
      set(runtime_openblas "")  # LAPACK from elsewhere
    endif()
    get_filename_component(archive_openblas "${TRAILERCERT_SERIAL_OPENBLAS_ARCHIVE}" REALPATH)
    get_filename_component(runtime_name "${runtime_openblas}" NAME)
    get_filename_component(archive_name "${archive_openblas}" NAME)
    set(release_pattern "^libopenblas[a-z]*-(r[0-9][0-9.]*)\\.(so|a)$")
    if(runtime_openblas AND EXISTS "${runtime_openblas}" AND runtime_name MATCHES "${release_pattern}")
      set(runtime_release "${CMAKE_MATCH_1}")
      if(archive_name MATCHES "${release_pattern}" AND CMAKE_MATCH_1 STREQUAL runtime_release)
        target_compile_definitions(test_cli PRIVATE TRAILERCERT_SDP_FRONT_SAME_BLAS)
        message(STATUS "tests/cli: the front end's OpenBLAS is the full executable's (${runtime_release})")
      endif()
    endif()
    # and with it the one Fortran runtime routine its LAPACK calls
    trailercert_add_test(test_fortran_runtime
      SOURCES test_fortran_runtime.cpp ${PROJECT_SOURCE_DIR}/tools/trailercert-sdp/fortran_runtime.cpp
      LABELS "cli;fast")
  endif()
else()
  set(sdp_cli "$<TARGET_FILE:trailercert-sdp>")
endif()
trailercert_add_test(test_cli_certify
  SOURCES test_cli_certify.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS "cli;slow")
add_dependencies(test_cli_certify trailercert)
target_compile_definitions(test_cli_certify PRIVATE TRAILERCERT_CLI="$<TARGET_FILE:trailercert>"
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles")
target_compile_definitions(test_cli PRIVATE
  TRAILERCERT_CLI="$<TARGET_FILE:trailercert>"
  TRAILERCERT_CHECK_CLI="$<TARGET_FILE:trailercert-check>"
  TRAILERCERT_SDP_CLI="${sdp_cli}"
  TRAILERCERT_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/certificates/examples"
  TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles")

# trailercert-sdp is the solver alone: no Ipopt, MUMPS, NLopt, yaml-cpp or GMP on its link line and
# none of the other modules' code in it (what the SDP benchmark's whole-process times rely on).
add_test(NAME SdpExecutable.LinksOnlyTheSolver
  COMMAND sh -c "[ -x \"$1\" ] || exit 1; ldd \"$1\" | grep -E 'ipopt|mumps|nlopt|yaml|gmp' && exit 1; nm -C \"$1\" | grep -E 'trailercert::(lmi|lq|ldi|sim|report|check|certificate|lattice|lattices|hybrid|certify)::|trailercert::certify\\(|trailercert::certificate_json|trailercert::InputError|trailercert::VehicleGeometry' && exit 1; \"$1\" --help | grep -q Usage" sh $<TARGET_FILE:trailercert-sdp>)
set_tests_properties(SdpExecutable.LinksOnlyTheSolver PROPERTIES LABELS "fast;cli")
# Linked statically (tools/CMakeLists.txt, TRAILERCERT_STATIC_SDP_TOOL): no shared CHOLMOD chain
# or C++ runtime left to load at start-up.
get_property(sdp_tool_static GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_STATIC)
if(sdp_tool_static)
  add_test(NAME SdpExecutable.LoadsNoSharedSuiteSparseOrCxxRuntime
    COMMAND sh -c "[ -x \"$1\" ] || exit 1; ldd \"$1\" | grep -E 'cholmod|amd|suitesparse|libstdc|libgomp' && exit 1; exit 0" sh $<TARGET_FILE:trailercert-sdp>)
  set_tests_properties(SdpExecutable.LoadsNoSharedSuiteSparseOrCxxRuntime PROPERTIES LABELS "cli")
endif()
# Linked position-dependent (TRAILERCERT_SDP_TOOL_NO_PIE): an ELF executable, not a shared object.
get_property(sdp_tool_no_pie GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_NO_PIE)
if(sdp_tool_no_pie AND CMAKE_READELF)
  add_test(NAME SdpExecutable.IsPositionDependent
    COMMAND sh -c "LC_ALL=C \"$1\" -h \"$2\" | grep -Eq 'Type: +EXEC'" sh ${CMAKE_READELF} $<TARGET_FILE:trailercert-sdp>)
  set_tests_properties(SdpExecutable.IsPositionDependent PROPERTIES LABELS "fast;cli")
endif()
# Its code laid out by tools/trailercert-sdp/hot-sections.txt (TRAILERCERT_ORDER_SDP_TOOL): the
# listed functions together and in the listed order in the binary.
get_property(sdp_tool_hot_sections GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_HOT_SECTIONS)
if(sdp_tool_hot_sections)
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME SdpExecutable.LaysOutItsCodeByTheHotSectionList
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_code_layout.py $<TARGET_FILE:trailercert-sdp>
            ${sdp_tool_hot_sections})
  set_tests_properties(SdpExecutable.LaysOutItsCodeByTheHotSectionList PROPERTIES LABELS "fast;cli")
endif()
# The static front end: no program interpreter, so nothing for the dynamic loader to do; its code
# laid out as the full executable's.
if(sdp_front AND CMAKE_READELF)
  add_test(NAME SdpExecutable.FrontEndIsStatic
    COMMAND sh -c "[ -x \"$2\" ] || exit 1; h=$(LC_ALL=C \"$1\" -lW \"$2\") || exit 1; echo \"$h\" | grep -q 'Program Headers' || exit 1; echo \"$h\" | grep -q INTERP && exit 1; exit 0" sh ${CMAKE_READELF}
            $<TARGET_FILE:trailercert-sdp-front>)
  set_tests_properties(SdpExecutable.FrontEndIsStatic PROPERTIES LABELS "fast;cli")
  if(sdp_tool_hot_sections)
    add_test(NAME SdpExecutable.FrontEndLaysOutItsCodeByTheHotSectionList
      COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_code_layout.py $<TARGET_FILE:trailercert-sdp-front>
              ${sdp_tool_hot_sections})
    set_tests_properties(SdpExecutable.FrontEndLaysOutItsCodeByTheHotSectionList PROPERTIES LABELS "fast;cli")
  endif()
endif()
# BLAS, LAPACK and METIS bound lazily (tools/trailercert-sdp/lazy_libraries.cpp): none of them
# loaded at start-up, and the trampolines, linked as in the tool, forward to the real routines.
get_property(sdp_tool_lazy GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_LAZY)
if(sdp_tool_lazy)
  add_test(NAME SdpExecutable.LoadsNoBlasLapackOrMetisAtStartUp
    COMMAND sh -c "[ -x \"$1\" ] || exit 1; ldd \"$1\" | grep -E 'blas|lapack|metis|gfortran' && exit 1; exit 0" sh $<TARGET_FILE:trailercert-sdp>)
  set_tests_properties(SdpExecutable.LoadsNoBlasLapackOrMetisAtStartUp PROPERTIES LABELS "cli")
  list(GET sdp_tool_lazy 0 blas_soname)
  list(GET sdp_tool_lazy 1 lapack_soname)
  list(GET sdp_tool_lazy 2 metis_soname)
  get_property(sdp_tool_archives GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_ARCHIVES)
  find_package(Threads REQUIRED)
  trailercert_add_test(test_lazy_libraries
    SOURCES test_lazy_libraries.cpp
    LIBS trailercert_sdp_lazy_libraries ${sdp_tool_archives} Threads::Threads Eigen3::Eigen
    LABELS "cli;fast")
  target_compile_definitions(test_lazy_libraries PRIVATE TRAILERCERT_LAZY_BLAS="${blas_soname}"
                             TRAILERCERT_LAZY_LAPACK="${lapack_soname}" TRAILERCERT_LAZY_METIS="${metis_soname}")
  target_link_options(test_lazy_libraries PRIVATE LINKER:--as-needed)
endif()

# The tools' malloc policy: the heap's next MiB marked for transparent huge pages.
trailercert_add_test(test_allocator_policy SOURCES test_allocator_policy.cpp LABELS "cli;fast")
