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

# Attach the project's flags to a target without exporting them to consumers.
function(trailercert_use_build_flags target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:trailercert_build_flags>)
endfunction()
