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
