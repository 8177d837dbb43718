# Finds every Debian package trailercert builds on.  A missing one stops configuration with the
# name of the Debian package that provides it (tools/bootstrap-debian.sh installs them all).

function(trailercert_require found what debian_package)
  if(NOT ${found})
    message(FATAL_ERROR
      "trailercert: ${what} was not found.\n"
      "  Install the Debian package '${debian_package}' (apt-get install ${debian_package}),\n"
      "  or run tools/bootstrap-debian.sh, which installs every dependency.")
  endif()
endfunction()

find_package(Eigen3 3.3 QUIET NO_MODULE)
trailercert_require(Eigen3_FOUND "Eigen 3 (linear algebra)" libeigen3-dev)

find_package(yaml-cpp QUIET)
trailercert_require(yaml-cpp_FOUND "yaml-cpp (vehicle and lattice specifications)" libyaml-cpp-dev)

find_package(nlohmann_json 3.2 QUIET)
trailercert_require(nlohmann_json_FOUND "nlohmann-json (JSON output and certificates)" nlohmann-json3-dev)

find_package(CLI11 QUIET)
trailercert_require(CLI11_FOUND "CLI11 (command line)" libcli11-dev)

# Debian ships two NLoptConfig.cmake files (C and C++); the C++ one defines NLopt::nlopt_cxx.
find_package(NLopt QUIET CONFIG HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
if(NOT TARGET NLopt::nlopt_cxx)
  set(NLopt_FOUND FALSE)
endif()
trailercert_require(NLopt_FOUND "NLopt with its C++ interface (global optimization of LDI bounds)" libnlopt-cxx-dev)

# The SDP solver's large blocks (OpenBLAS through Debian's alternatives when libopenblas0 is
# installed, the reference BLAS otherwise).
set(BLA_SIZEOF_INTEGER 4)  # dense_lapack.cpp declares the Fortran interfaces with 32-bit int
# libblas.so and liblapack.so, whichever implementation Debian's alternatives select at run time:
# FindBLAS would otherwise take libopenblas.so, which libopenblas-serial-dev (bootstrap, for the
# static front end of trailercert-sdp) also installs, and so one OpenBLAS build for every run.
if(NOT DEFINED BLA_VENDOR AND NOT DEFINED ENV{BLA_VENDOR})
  set(BLA_VENDOR Generic)
endif()
find_package(LAPACK QUIET)
trailercert_require(LAPACK_FOUND "BLAS and LAPACK" liblapack-dev)
if(NOT TARGET BLAS::BLAS)
  find_package(BLAS QUIET)
  trailercert_require(BLAS_FOUND "BLAS" libblas-dev)
endif()

find_package(Boost 1.74 QUIET)
trailercert_require(Boost_FOUND "Boost headers" libboost-dev)

find_package(PkgConfig QUIET)
trailercert_require(PkgConfig_FOUND "pkg-config" pkg-config)
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
trailercert_require(IPOPT_FOUND "Ipopt (motion-primitive optimal control)" coinor-libipopt-dev)

# An imported target for a library that ships neither a CMake config nor a pkg-config file:
#   trailercert_import_library(TARGET HEADER <header> [SUFFIX <include subdir>] LIBS <names...>)
function(trailercert_import_library target)
  cmake_parse_arguments(L "" "HEADER;SUFFIX;WHAT;PACKAGE" "LIBS" ${ARGN})
  string(MAKE_C_IDENTIFIER "${target}" id)
  find_path(${id}_INCLUDE_DIR ${L_HEADER} PATH_SUFFIXES ${L_SUFFIX})
  set(found TRUE)
  if(NOT ${id}_INCLUDE_DIR)
    set(found FALSE)
  endif()
  set(libs "")
  foreach(name ${L_LIBS})
    find_library(${id}_${name}_LIBRARY ${name})
    if(NOT ${id}_${name}_LIBRARY)
      set(found FALSE)
    endif()
    list(APPEND libs "${${id}_${name}_LIBRARY}")
  endforeach()
  trailercert_require(found "${L_WHAT}" ${L_PACKAGE})
  if(NOT TARGET ${target})
    add_library(${target} INTERFACE IMPORTED GLOBAL)
    set_target_properties(${target} PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${${id}_INCLUDE_DIR}" INTERFACE_LINK_LIBRARIES "${libs}")
  endif()
endfunction()

trailercert_import_library(trailercert_deps::cholmod HEADER cholmod.h SUFFIX suitesparse
  LIBS cholmod suitesparseconfig WHAT "SuiteSparse CHOLMOD (sparse Cholesky)" PACKAGE libsuitesparse-dev)
trailercert_import_library(trailercert_deps::gmpxx HEADER gmpxx.h LIBS gmpxx gmp
  WHAT "GMP with its C++ interface (exact rational arithmetic)" PACKAGE libgmp-dev)

find_library(MPFR_LIBRARY mpfr)
trailercert_require(MPFR_LIBRARY "MPFR (needed by CGAL)" libmpfr-dev)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL QUIET)
trailercert_require(CGAL_FOUND "CGAL (exact geometry and rationals)" libcgal-dev)

if(TRAILERCERT_BUILD_TESTS)
  find_package(GTest QUIET)
  trailercert_require(GTest_FOUND "GoogleTest" libgtest-dev)
endif()
