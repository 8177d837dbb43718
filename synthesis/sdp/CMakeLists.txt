# trailercert::sdp — our primal–dual interior-point SDP solver.  No dependence on the rest of
# trailercert: Eigen (dense linear algebra), BLAS and LAPACK (products and eigendecompositions of
# the large blocks, dense_lapack.hpp) and CHOLMOD (sparse Schur complements) only.
trailercert_add_module(sdp
  SOURCES src/problem.cpp src/schur.cpp src/block_terms.cpp src/solver.cpp src/dense_lapack.cpp src/facial_reduction.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS trailercert_deps::cholmod LAPACK::LAPACK BLAS::BLAS)

# The same internals in extended precision (src/real.hpp: long double, Eigen's kernels in place
# of BLAS and LAPACK, dense Schur complements only), for Settings::precision.  Its objects go
# into trailercert_sdp itself.  The problem's double data and literals are promoted to long
# double there by design, hence -Wno-double-promotion (clang warns on each); GCC 12 at -O3
# reports a null dereference inside Eigen's scalar functions for long double (MathFunctions.h,
# through inlining; no pointer is involved), hence -Wno-null-dereference.
add_library(trailercert_sdp_extended OBJECT
  src/schur.cpp src/block_terms.cpp src/solver.cpp src/dense_eigen.cpp)
target_compile_definitions(trailercert_sdp_extended PRIVATE TRAILERCERT_SDP_EXTENDED)
target_include_directories(trailercert_sdp_extended PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(trailercert_sdp_extended PRIVATE Eigen3::Eigen)
target_compile_features(trailercert_sdp_extended PRIVATE cxx_std_20)
trailercert_use_build_flags(trailercert_sdp_extended)
# After the project's flags (an interface library linked after them), so that they win.
add_library(trailercert_sdp_extended_flags INTERFACE)
target_compile_options(trailercert_sdp_extended_flags INTERFACE -Wno-double-promotion -Wno-null-dereference)
target_link_libraries(trailercert_sdp_extended PRIVATE $<BUILD_INTERFACE:trailercert_sdp_extended_flags>)
set_target_properties(trailercert_sdp_extended PROPERTIES POSITION_INDEPENDENT_CODE ${CMAKE_POSITION_INDEPENDENT_CODE})
target_sources(trailercert_sdp PRIVATE $<TARGET_OBJECTS:trailercert_sdp_extended>)

# Every function of the solver starts on a 64-byte boundary, so that its loops keep their
# alignment whatever code comes before them: with the default 16 bytes, growing an unrelated
# function of trailercert-sdp by a few hundred bytes (its hot code is laid out in one run,
# tools/CMakeLists.txt) made control3 4 % slower (56.6 → 58.9 ms, median of 300), and this
# flag took it back (56.8 ms); about 40 KiB more code.  Speed only: the instructions are the same.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-falign-functions=64 TRAILERCERT_HAS_ALIGN_FUNCTIONS)
if(TRAILERCERT_HAS_ALIGN_FUNCTIONS)
  target_compile_options(trailercert_sdp PRIVATE -falign-functions=64)
  target_compile_options(trailercert_sdp_extended PRIVATE -falign-functions=64)
endif()
