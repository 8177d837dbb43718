# Installs headers, libraries, the trailercert binary and a CMake package so that consumers can
#   find_package(trailercert REQUIRED)   target_link_libraries(app PRIVATE trailercert::models)
include(CMakePackageConfigHelpers)

install(EXPORT trailercertTargets
  NAMESPACE trailercert::
  FILE trailercertTargets.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trailercert)

configure_package_config_file(
  ${CMAKE_CURRENT_SOURCE_DIR}/cmake/trailercertConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/trailercertConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trailercert
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/trailercertConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/trailercertConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/trailercertConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/trailercert)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/models/vehicles
  DESTINATION ${CMAKE_INSTALL_DATADIR}/trailercert)
