trailercert_add_test(test_sdp
  SOURCES test_sdpa_format.cpp test_solver.cpp test_dense_lapack.cpp test_small_dense.cpp test_block_terms.cpp
          test_schur.cpp test_facial_reduction.cpp
  LIBS trailercert::sdp
  LABELS "fast;sanitize"
  ENVIRONMENT OPENBLAS_NUM_THREADS=1)
target_include_directories(test_sdp PRIVATE ${PROJECT_SOURCE_DIR}/synthesis/sdp/src)  # dense_lapack.hpp, small_dense.hpp, block_terms.hpp, schur.hpp, facial_reduction.hpp
# The extended-precision build's dense kernels (src/real.hpp, src/dense_eigen.cpp).
trailercert_add_test(test_sdp_extended
  SOURCES test_dense_eigen.cpp
  LIBS trailercert::sdp
  LABELS "fast;sanitize")
target_include_directories(test_sdp_extended PRIVATE ${PROJECT_SOURCE_DIR}/synthesis/sdp/src)
target_compile_definitions(test_sdp_extended PRIVATE TRAILERCERT_SDP_EXTENDED)
target_link_libraries(test_sdp_extended PRIVATE trailercert_sdp_extended_flags)  # long double on purpose
# SDPLIB accuracy: every file in ${TRAILERCERT_SHARED_DIR}/data/sdplib (skipped when absent).
trailercert_add_test(test_sdplib
  SOURCES test_sdplib.cpp
  LIBS trailercert::sdp
  LABELS sdplib
  ENVIRONMENT OPENBLAS_NUM_THREADS=1)
target_compile_definitions(test_sdplib PRIVATE
  TRAILERCERT_SDPLIB_DIR="${TRAILERCERT_SHARED_DIR}/data/sdplib"
  TRAILERCERT_LMI_DIR="${TRAILERCERT_SHARED_DIR}/data/lmi")

# In-process benchmarks (Google Benchmark): built, never run by ctest.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_sdp bench_sdp.cpp)
  target_link_libraries(bench_sdp PRIVATE trailercert::sdp benchmark::benchmark)
  trailercert_use_build_flags(bench_sdp)
  target_compile_definitions(bench_sdp PRIVATE TRAILERCERT_LMI_DIR="${TRAILERCERT_SHARED_DIR}/data/lmi")
endif()
