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

find_package(Boost 1.74 QUIET)
trailercert_require(Boost_FOUND "Boost headers" libboost-dev)

find_package(PkgConfig QUIET)
trailercert_require(PkgConfig_FOUND "pkg-config" pkg-config)
pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
trailercert_require(IPOPT_FOUND "Ipopt (motion-primitive optimal control)" coinor-libipopt-dev)

find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig)
if(CHOLMOD_INCLUDE_DIR AND CHOLMOD_LIBRARY AND SUITESPARSE_CONFIG_LIBRARY)
  set(CHOLMOD_FOUND TRUE)
endif()
trailercert_require(CHOLMOD_FOUND "SuiteSparse CHOLMOD (sparse Cholesky)" libsuitesparse-dev)
if(NOT TARGET trailercert_deps::cholmod)
  add_library(trailercert_deps::cholmod INTERFACE IMPORTED)
  set_target_properties(trailercert_deps::cholmod PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${CHOLMOD_LIBRARY};${SUITESPARSE_CONFIG_LIBRARY}")
endif()

find_path(GMPXX_INCLUDE_DIR gmpxx.h)
find_library(GMP_LIBRARY gmp)
find_library(GMPXX_LIBRARY gmpxx)
if(GMPXX_INCLUDE_DIR AND GMP_LIBRARY AND GMPXX_LIBRARY)
  set(GMPXX_FOUND TRUE)
endif()
trailercert_require(GMPXX_FOUND "GMP with its C++ interface (exact rational arithmetic)" libgmp-dev)
if(NOT TARGET trailercert_deps::gmpxx)
  add_library(trailercert_deps::gmpxx INTERFACE IMPORTED)
  set_target_properties(trailercert_deps::gmpxx PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${GMPXX_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${GMPXX_LIBRARY};${GMP_LIBRARY}")
endif()

find_library(MPFR_LIBRARY mpfr)
trailercert_require(MPFR_LIBRARY "MPFR (needed by CGAL)" libmpfr-dev)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL QUIET)
trailercert_require(CGAL_FOUND "CGAL (exact geometry and rationals)" libcgal-dev)

if(TRAILERCERT_BUILD_TESTS)
  find_package(GTest QUIET)
  trailercert_require(GTest_FOUND "GoogleTest" libgtest-dev)
endif()
