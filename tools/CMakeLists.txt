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

# Start-up of the standalone solver: it is timed whole-process against CSDP and SDPA, and most
# SDPLIB files solve in a few milliseconds, so loading and relocating CHOLMOD's chain of shared
# libraries (cholmod, amd, camd, colamd, ccolamd, suitesparseconfig, libgomp) and libstdc++ was
# a fifth of such a run.  Where Debian ships the archives (libsuitesparse-dev, GCC's libgomp.a),
# they are linked in statically; --as-needed then drops the shared CHOLMOD the solver library
# names.  METIS (no archive in Debian), BLAS and LAPACK stay shared, opened on first use (below).  The
# library target trailercert::sdp itself, and so find_package users, link as before.  Only when
# the solver library is itself static (a shared one would bring its own libstdc++ and CHOLMOD:
# two C++ runtimes in one process), with GCC, and not under the sanitizers.
option(TRAILERCERT_STATIC_SDP_TOOL "Link trailercert-sdp statically against SuiteSparse, libgomp and the C++ runtime" ON)
option(TRAILERCERT_LAZY_SDP_LIBRARIES "With the static trailercert-sdp: open BLAS, LAPACK and METIS on first use" ON)
get_target_property(sdp_library_type trailercert_sdp TYPE)
if(TRAILERCERT_STATIC_SDP_TOOL AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT TRAILERCERT_SANITIZE
   AND sdp_library_type STREQUAL "STATIC_LIBRARY")
  set(static_found TRUE)
  set(static_archives "")
  foreach(name cholmod amd colamd camd ccolamd suitesparseconfig)
    find_library(TRAILERCERT_${name}_ARCHIVE lib${name}.a)
    if(NOT TRAILERCERT_${name}_ARCHIVE)
      set(static_found FALSE)
    endif()
    list(APPEND static_archives "${TRAILERCERT_${name}_ARCHIVE}")
  endforeach()
  find_library(TRAILERCERT_METIS_LIBRARY NAMES metis libmetis.so.5)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgomp.a
                  OUTPUT_VARIABLE gomp_archive OUTPUT_STRIP_TRAILING_WHITESPACE)
  find_package(Threads)
  if(static_found AND TRAILERCERT_METIS_LIBRARY AND IS_ABSOLUTE "${gomp_archive}" AND EXISTS "${gomp_archive}"
     AND Threads_FOUND)
    # BLAS, LAPACK and METIS bound lazily (lazy_libraries.cpp says why): opened by soname on
    # first use, so that small problems never load them.  Only when BLAS is one shared library,
    # LAPACK one more (FindLAPACK lists the BLAS after it), METIS one, each with a soname (read
    # by objdump); a BLAS split over several libraries (MKL, BLIS with libflame) is linked as usual.
    set(blas_soname "")
    set(lapack_soname "")
    set(metis_soname "")
    if(TRAILERCERT_LAZY_SDP_LIBRARIES AND CMAKE_OBJDUMP)
      function(trailercert_soname library out)
        set(soname "")
        if(library MATCHES "\\.so" AND EXISTS "${library}")
          execute_process(COMMAND ${CMAKE_OBJDUMP} -p "${library}" OUTPUT_VARIABLE dynamic_section ERROR_QUIET)
          if(dynamic_section MATCHES "SONAME +([^ \n]+)")
            set(soname "${CMAKE_MATCH_1}")
          endif()
        endif()
        set(${out} "${soname}" PARENT_SCOPE)
      endfunction()
      set(lapack_own "${LAPACK_LIBRARIES}")
      if(BLAS_LIBRARIES)
        list(REMOVE_ITEM lapack_own ${BLAS_LIBRARIES})
      endif()
      list(LENGTH BLAS_LIBRARIES blas_count)
      list(LENGTH lapack_own lapack_count)
      if(blas_count EQUAL 1 AND lapack_count EQUAL 1)
        trailercert_soname("${BLAS_LIBRARIES}" blas_soname)
        trailercert_soname("${lapack_own}" lapack_soname)
        trailercert_soname("${TRAILERCERT_METIS_LIBRARY}" metis_soname)
      endif()
      if(NOT (blas_soname AND lapack_soname AND metis_soname))
        message(STATUS "trailercert-sdp: BLAS (${BLAS_LIBRARIES}), LAPACK (${LAPACK_LIBRARIES}) or METIS is not one shared library with a soname each; linked at start-up")
      endif()
    endif()
    if(blas_soname AND lapack_soname AND metis_soname)
      # An object library, not an archive: its definitions must be in the link before the static
      # CHOLMOD that calls them, whatever the order of the link line.  tests/cli links it too.
      add_library(trailercert_sdp_lazy_libraries OBJECT trailercert-sdp/lazy_libraries.cpp)
      target_compile_definitions(trailercert_sdp_lazy_libraries PRIVATE TRAILERCERT_LAZY_BLAS="${blas_soname}"
                                 TRAILERCERT_LAZY_LAPACK="${lapack_soname}" TRAILERCERT_LAZY_METIS="${metis_soname}")
      target_link_libraries(trailercert_sdp_lazy_libraries INTERFACE ${CMAKE_DL_LIBS})
      trailercert_use_build_flags(trailercert_sdp_lazy_libraries)
      # Outside LTO: dense_lapack.cpp declares the same routines with their hidden lengths, and
      # the C routines' two declarations (formally mismatched, equal in the ABI) would stop an
      # LTO link with -Wlto-type-mismatch.
      set_property(TARGET trailercert_sdp_lazy_libraries PROPERTY INTERPROCEDURAL_OPTIMIZATION OFF)
      set(eager_libraries trailercert_sdp_lazy_libraries)
      message(STATUS "trailercert-sdp: ${blas_soname}, ${lapack_soname} and ${metis_soname} opened on first use")
      # tests/cli checks the trampolines, linked as here.
      set_property(GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_LAZY "${blas_soname};${lapack_soname};${metis_soname}")
      set_property(GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_ARCHIVES ${static_archives} "${gomp_archive}")
    else()
      set(eager_libraries ${TRAILERCERT_METIS_LIBRARY} LAPACK::LAPACK BLAS::BLAS)
    endif()
    target_link_libraries(trailercert-sdp PRIVATE ${static_archives} ${eager_libraries} "${gomp_archive}"
                          Threads::Threads ${CMAKE_DL_LIBS})
    target_link_options(trailercert-sdp PRIVATE -static-libstdc++ -static-libgcc LINKER:--as-needed)
    message(STATUS "trailercert-sdp: SuiteSparse, libgomp and libstdc++ linked statically")
    # The static front end (trailercert-sdp/hand_over.hpp says why): `trailercert-sdp` linked
    # fully statically, which hands what it cannot solve itself to the executable configured
    # here, renamed `trailercert-sdp-full`: the problems that need CHOLMOD with OpenBLAS linked
    # in (TRAILERCERT_SDP_FRONT_BLAS below), else those that can call BLAS, LAPACK or METIS.
    # Only with the lazy trampolines (the front end's own copy hands over instead of loading)
    # and where the C library's archives make a static link possible.
    option(TRAILERCERT_SDP_STATIC_FRONT "trailercert-sdp linked fully statically, handing the problems it cannot solve to trailercert-sdp-full" ON)
    if(TRAILERCERT_SDP_STATIC_FRONT AND TARGET trailercert_sdp_lazy_libraries)
      include(CheckCXXSourceCompiles)
      set(CMAKE_REQUIRED_LINK_OPTIONS -static)
      set(CMAKE_REQUIRED_LIBRARIES Threads::Threads)
      check_cxx_source_compiles("#include <iostream>\n#include <thread>\nint main() { std::thread t([] { std::cout << 1; }); t.join(); }"
                                TRAILERCERT_HAS_STATIC_LIBC)
      unset(CMAKE_REQUIRED_LIBRARIES)
      unset(CMAKE_REQUIRED_LINK_OPTIONS)
      if(TRAILERCERT_HAS_STATIC_LIBC)
        set_target_properties(trailercert-sdp PROPERTIES OUTPUT_NAME trailercert-sdp-full)
        # BLAS and LAPACK inside the front end: a single-threaded OpenBLAS archive (Debian's
        # libopenblas-serial-dev), linked statically, costs next to nothing at start-up, where
        # opening the shared OpenBLAS costs about 3 ms (its 14 000 symbolic relocations,
        # libgfortran and libquadmath) and the hand-over's second start 1–2 ms more: every
        # problem but CHOLMOD's then stays in the front end.  Single-threaded: a threaded
        # OpenBLAS starts its threads in its constructor, in every run, and its sums depend on
        # the thread count.  Its Fortran LAPACK needs one routine of GCC's Fortran runtime,
        # which fortran_runtime.cpp defines (and says why not libgfortran.a).
        option(TRAILERCERT_SDP_FRONT_BLAS "The static trailercert-sdp with a single-threaded OpenBLAS archive linked in (TRAILERCERT_SERIAL_OPENBLAS_ARCHIVE)" ON)
        set(front_blas "")
        if(TRAILERCERT_SDP_FRONT_BLAS)
          find_library(TRAILERCERT_SERIAL_OPENBLAS_ARCHIVE NAMES libopenblas.a
                       PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/openblas-serial NO_DEFAULT_PATH)
          if(TRAILERCERT_SERIAL_OPENBLAS_ARCHIVE)
            # Every routine the solver calls (dense_lapack.cpp), linked statically with the
            # runtime routine alone; checked again when the archive (its path or time) or the
            # check's source changes.
            file(READ trailercert-sdp/fortran_runtime.cpp fortran_runtime)
            set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS trailercert-sdp/fortran_runtime.cpp)
            set(routines dgemm_ dsyrk_ dsyr2k_ dtrmm_ dtrsv_ dsymv_ dtrsm_ dpotrf_ dpotri_ dsyevd_)
            set(declarations "")
            set(calls "")
            foreach(routine ${routines})
              string(APPEND declarations "extern \"C\" void ${routine}();\n")
              string(APPEND calls " ${routine}();")
            endforeach()
            set(check_source "${fortran_runtime}\n${declarations}int main(int argc, char**) { if (argc > 5) {${calls} } }")
            file(TIMESTAMP "${TRAILERCERT_SERIAL_OPENBLAS_ARCHIVE}" archive_time "%s" UTC)
            string(SHA256 checked "${TRAILERCERT_SERIAL_OPENBLAS_ARCHIVE} ${archive_time} ${check_source}")
            if(NOT checked STREQUAL "${TRAILERCERT_SERIAL_OPENBLAS_CHECKED}")
              unset(TRAILERCERT_HAS_STATIC_SERIAL_OPENBLAS CACHE)
              set(TRAILERCERT_SERIAL_OPENBLAS_CHECKED "${checked}" CACHE INTERNAL "what TRAILERCERT_HAS_STATIC_SERIAL_OPENBLAS was checked with")
            endif()
            set(CMAKE_REQUIRED_LINK_OPTIONS -static)
            set(CMAKE_REQUIRED_LIBRARIES "${TRAILERCERT_SERIAL_OPENBLAS_ARCHIVE}" Threads::Threads)
            check_cxx_source_compiles("${check_source}" TRAILERCERT_HAS_STATIC_SERIAL_OPENBLAS)
            unset(CMAKE_REQUIRED_LIBRARIES)
            unset(CMAKE_REQUIRED_LINK_OPTIONS)
            if(TRAILERCERT_HAS_STATIC_SERIAL_OPENBLAS)
              set(front_blas "${TRAILERCERT_SERIAL_OPENBLAS_ARCHIVE}")
            endif()
          endif()
          if(NOT front_blas)
            message(STATUS "trailercert-sdp: no single-threaded OpenBLAS archive (libopenblas-serial-dev) that links statically; the front end hands problems that need BLAS or LAPACK over")
          endif()
        endif()
        add_executable(trailercert-sdp-front trailercert-sdp/main.cpp trailercert/sdp_commands.cpp
                       trailercert-sdp/hand_over.cpp trailercert-sdp/cholmod_hand_over.cpp)
        set_target_properties(trailercert-sdp-front PROPERTIES OUTPUT_NAME trailercert-sdp)
        target_compile_definitions(trailercert-sdp-front PRIVATE TRAILERCERT_VERSION="${PROJECT_VERSION}"
                                   TRAILERCERT_SDP_STATIC_FRONT TRAILERCERT_SDP_FULL_NAME="$<TARGET_FILE_NAME:trailercert-sdp>")
        trailercert_use_build_flags(trailercert-sdp-front)
        # The solver's archive itself, not its target: the target's link interface names the
        # shared CHOLMOD, BLAS and LAPACK, which a static link cannot take.  CHOLMOD is replaced
        # by hand-overs (cholmod_hand_over.cpp), and with it METIS and the OpenMP runtime.
        target_include_directories(trailercert-sdp-front PRIVATE $<TARGET_PROPERTY:trailercert_sdp,INTERFACE_INCLUDE_DIRECTORIES>
                                   $<TARGET_PROPERTY:trailercert_deps::cholmod,INTERFACE_INCLUDE_DIRECTORIES>)
        target_link_libraries(trailercert-sdp-front PRIVATE $<TARGET_FILE:trailercert_sdp> Eigen3::Eigen CLI11::CLI11
                              nlohmann_json::nlohmann_json Threads::Threads)
        if(front_blas)
          target_compile_definitions(trailercert-sdp-front PRIVATE TRAILERCERT_SDP_FRONT_BLAS)
          target_sources(trailercert-sdp-front PRIVATE trailercert-sdp/fortran_runtime.cpp)
          target_link_libraries(trailercert-sdp-front PRIVATE ${front_blas})
          set_property(GLOBAL PROPERTY TRAILERCERT_SDP_FRONT_BLAS ON)  # tests/cli checks it
          message(STATUS "trailercert-sdp: a static front end with ${TRAILERCERT_SERIAL_OPENBLAS_ARCHIVE}; problems that need CHOLMOD go to trailercert-sdp-full")
        else()
          # The trampolines, built to hand over at their first call.
          add_library(trailercert_sdp_front_trampolines OBJECT trailercert-sdp/lazy_libraries.cpp)
          target_compile_definitions(trailercert_sdp_front_trampolines PRIVATE TRAILERCERT_LAZY_HAND_OVER
                                     TRAILERCERT_LAZY_BLAS="${blas_soname}" TRAILERCERT_LAZY_LAPACK="${lapack_soname}"
                                     TRAILERCERT_LAZY_METIS="${metis_soname}")
          trailercert_use_build_flags(trailercert_sdp_front_trampolines)
          set_property(TARGET trailercert_sdp_front_trampolines PROPERTY INTERPROCEDURAL_OPTIMIZATION OFF)
          target_link_libraries(trailercert-sdp-front PRIVATE trailercert_sdp_front_trampolines)
          message(STATUS "trailercert-sdp: a static front end; problems that need BLAS, LAPACK or METIS go to trailercert-sdp-full")
        endif()
        add_dependencies(trailercert-sdp-front trailercert_sdp)
        target_link_options(trailercert-sdp-front PRIVATE -static)
        install(TARGETS trailercert-sdp-front RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
        set_property(GLOBAL PROPERTY TRAILERCERT_SDP_FRONT ON)  # tests/cli checks it
      endif()
    endif()
    # A position-dependent executable: no relocation of its own image at start-up and fewer
    # copied pages, 0.25–0.35 ms off every run on the benchmark machine (truss1: 2.80 → 2.50 ms
    # whole process, hinf1 5.95 → 5.60).  What it gives up is ASLR for the executable's own
    # image (libc and the heap stay randomized), for a solver that reads one file and writes
    # its result.  The code is the same (compiled position-independent either way).
    option(TRAILERCERT_SDP_TOOL_NO_PIE "Link trailercert-sdp as a position-dependent executable (faster start-up)" ON)
    if(TRAILERCERT_SDP_TOOL_NO_PIE)
      include(CheckLinkerFlag)
      check_linker_flag(CXX "-no-pie" TRAILERCERT_HAS_NO_PIE)
      if(TRAILERCERT_HAS_NO_PIE)
        target_link_options(trailercert-sdp PRIVATE -no-pie)
        set_property(GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_NO_PIE ON)  # tests/cli checks the result
        message(STATUS "trailercert-sdp: position-dependent executable")
      endif()
    endif()
    # Code layout: the functions a solve runs, placed together (trailercert-sdp/order_sections.py
    # says why and how hot-sections.txt is made): a small problem's run then holds about 1 MiB of
    # code resident instead of 2.  Each function in a section of its own, ordered by gold.  The
    # code itself is the same; only its addresses change.
    option(TRAILERCERT_ORDER_SDP_TOOL "Lay out trailercert-sdp's code by tools/trailercert-sdp/hot-sections.txt (gold)" ON)
    if(TRAILERCERT_ORDER_SDP_TOOL)
      include(CheckLinkerFlag)
      check_linker_flag(CXX "-fuse-ld=gold" TRAILERCERT_HAS_GOLD)
      if(TRAILERCERT_HAS_GOLD)
        set(hot_sections "${CMAKE_CURRENT_SOURCE_DIR}/trailercert-sdp/hot-sections.txt")
        # The project's own code (the lazy trampolines only where they are built); BLAS and
        # LAPACK, when linked as usual, are imported targets and compiled elsewhere.
        foreach(target trailercert_sdp trailercert_sdp_extended trailercert-sdp trailercert_sdp_lazy_libraries
                       trailercert-sdp-front trailercert_sdp_front_trampolines)
          if(TARGET ${target})
            target_compile_options(${target} PRIVATE -ffunction-sections)
          endif()
        endforeach()
        foreach(target trailercert-sdp trailercert-sdp-front)
          if(TARGET ${target})
            target_link_options(${target} PRIVATE -fuse-ld=gold "LINKER:--section-ordering-file=${hot_sections}")
            set_property(TARGET ${target} APPEND PROPERTY LINK_DEPENDS "${hot_sections}")
          endif()
        endforeach()
        set_property(GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_HOT_SECTIONS "${hot_sections}")  # tests/cli checks the layout
        message(STATUS "trailercert-sdp: code laid out by ${hot_sections}")
      else()
        message(STATUS "trailercert-sdp: no gold linker; code in the usual order")
      endif()
    endif()
    set_property(GLOBAL PROPERTY TRAILERCERT_SDP_TOOL_STATIC ON)  # tests/cli checks the result
  else()
    message(STATUS "trailercert-sdp: the SuiteSparse archives, METIS or libgomp.a not found; linked against the shared libraries")
  endif()
endif()
