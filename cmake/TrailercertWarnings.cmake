# Warning and sanitizer flags shared by every trailercert target.
add_library(trailercert_build_flags INTERFACE)
target_compile_options(trailercert_build_flags INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
  -Wold-style-cast -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion -Wformat=2
  -Wimplicit-fallthrough
  # GCC 12 reports -Wrestrict on std::string concatenation in libstdc++ itself (GCC bug 105329).
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
if(TRAILERCERT_WERROR)
  target_compile_options(trailercert_build_flags INTERFACE -Werror)
endif()
if(TRAILERCERT_SANITIZE)
  target_compile_options(trailercert_build_flags INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(trailercert_build_flags INTERFACE -fsanitize=address,undefined)
endif()

if(TRAILERCERT_FUZZ)
  # Coverage instrumentation for libFuzzer in every library the fuzz target links.
  target_compile_options(trailercert_build_flags INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(trailercert_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# Attach the project's flags to a target without exporting them to consumers.
function(trailercert_use_build_flags target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:trailercert_build_flags>)
endfunction()

# One library target per module, the same way for every module:
#   trailercert_add_module(<short name> SOURCES ... PUBLIC_LIBS ... PRIVATE_LIBS ...)
# makes trailercert_<name> with the alias trailercert::<name>, public headers in include/,
# the project's warnings, and its installation into the exported package.
function(trailercert_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  set(target trailercert_${name})
  add_library(${target} ${M_SOURCES})
  add_library(trailercert::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${M_PUBLIC_LIBS} PRIVATE ${M_PRIVATE_LIBS})
  target_compile_features(${target} PUBLIC cxx_std_20)
  trailercert_use_build_flags(${target})
  install(TARGETS ${target} EXPORT trailercertTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
