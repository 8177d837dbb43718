# trailercert: proofs that path-following controllers and motion primitives are safe for
# truck-and-trailer vehicles.  One library target per module; dependencies point one way:
#   models (+ the certificate format)  <-  synthesis, lattices  <-  verify  <-  tools (CLI)
cmake_minimum_required(VERSION 3.25)
project(trailercert VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Certified path-following control for truck-and-trailer vehicles")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TRAILERCERT_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(TRAILERCERT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TRAILERCERT_BUILD_TESTS "Build the test suite" ON)
option(TRAILERCERT_FUZZ "Build the libFuzzer target of the certificate checker (clang only)" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(TrailercertWarnings)
include(TrailercertDependencies)

add_subdirectory(models)
add_subdirectory(certificates)
add_subdirectory(synthesis)
add_subdirectory(lattices)
add_subdirectory(verify)
add_subdirectory(tools)

if(TRAILERCERT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(TrailercertPackage)
