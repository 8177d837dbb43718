# trailercert::sdp — our primal–dual interior-point SDP solver.  No dependence on the rest of
# trailercert: Eigen (dense linear algebra), BLAS and LAPACK (products and eigendecompositions of
# the large blocks, dense_lapack.hpp) and CHOLMOD (sparse Schur complements) only.
trailercert_add_module(sdp
  SOURCES src/problem.cpp src/schur.cpp src/block_terms.cpp src/solver.cpp src/dense_lapack.cpp
  PUBLIC_LIBS Eigen3::Eigen
  PRIVATE_LIBS trailercert_deps::cholmod LAPACK::LAPACK BLAS::BLAS)
