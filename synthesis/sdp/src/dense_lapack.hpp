// Dense kernels of the large PSD blocks and of large dense Schur complements, through the
// system's BLAS and LAPACK (OpenBLAS on Debian, as for CSDP and SDPA; dense_lapack.cpp).  In
// the extended-precision build (real.hpp), which never reaches the thresholds below, they are
// Eigen's (dense_eigen.cpp).  Above a few dozen rows an
// n×n product, eigendecomposition or Cholesky factorization costs more than everything else of an
// iteration together, and OpenBLAS runs them with the machine's widest vector instructions, which
// a portable build of Eigen cannot.  Below the thresholds — every block the synthesis LMIs have,
// and their dense Schur complements — the solver stays on Eigen, whose results do not depend on
// which BLAS the machine has (OpenBLAS rounds differently with the CPU and the thread count).
#pragma once

#include "real.hpp"

#include <limits>

#include <Eigen/Dense>

TRAILERCERT_SDP_DETAIL_BEGIN

// Block order from which the block kernels go to BLAS/LAPACK.  64, not lower: qap6 (one 37×37
// block, no interior) ends at 3e-8 on Eigen but, depending on the thread count, at 7e-6 on
// OpenBLAS; below 64 the gain is small anyway.
// (The extended-precision build has no BLAS: every block stays on Eigen.)
inline constexpr Eigen::Index kLapackOrder = kSystemLibraries ? 64 : std::numeric_limits<int>::max();

// Rows from which a dense Schur complement is factored by LAPACK.  200: the synthesis LMIs have
// at most a few dozen free variables per dense system (their large, lattice-wide systems are
// sparse and go to CHOLMOD from 200 rows on), so they stay on Eigen; SDPLIB's theta2 (498),
// control4 (231) and qap6 (229) gain 20–35 %, the smaller ones little (the factorization is a
// small part of their iteration).
inline constexpr Eigen::Index kLapackSchurOrder = kSystemLibraries ? 200 : std::numeric_limits<int>::max();

using ConstMatRef = Eigen::Ref<const RealMatrix>;
using MatRef = Eigen::Ref<RealMatrix>;

// out = op(A) op(B), op(X) = Xᵀ when the flag is set (dgemm).
void multiply(ConstMatRef a, bool transpose_a, ConstMatRef b, bool transpose_b, MatRef out);

// out = AᵀA (transpose) or A Aᵀ, both triangles (dsyrk: half a product's arithmetic, and the
// result exactly symmetric).
void gram(ConstMatRef a, bool transpose, MatRef out);

// out = Rᵀ X R for a symmetric X, of which only the lower triangle is read; out exactly
// symmetric (dtrmm and dsyr2k).
void congruence_transposed(ConstMatRef r, ConstMatRef x, MatRef out);

// out = R X Rᵀ, likewise.
void congruence(ConstMatRef r, ConstMatRef x, MatRef out);

// The Cholesky factor L of the symmetric positive definite A, in place in its lower triangle
// (dpotrf; the strict upper triangle is left as it was).  False when A is not numerically
// positive definite.
bool cholesky(MatRef a);

// Solves L Lᵀ x = b in place, with L from cholesky() (two dtrsv).
void cholesky_solve(ConstMatRef factor, Eigen::Ref<RealVector> b);

// y = A x for the symmetric A, of which only the upper triangle is read (dsymv).
void symmetric_multiply_upper(ConstMatRef a, const RealVector& x, RealVector& y);

// B ← L⁻¹ B for the lower triangular L, its strict upper triangle not read (dtrsm).
void lower_solve(ConstMatRef l, MatRef b);

// B ← B L for the lower triangular L, likewise (dtrmm).
void times_lower(MatRef b, ConstMatRef l);

// out = (L Lᵀ)⁻¹ from the Cholesky factor L (its strict upper triangle not read), both
// triangles, exactly symmetric (dpotri: a third of the arithmetic of L⁻¹ by dtrsm and L⁻ᵀL⁻¹).
// False when L is singular.
bool cholesky_inverse(ConstMatRef l, MatRef out);

// Eigenvalues (ascending) and orthonormal eigenvectors of the symmetric A, lower triangle read
// (dsyevd: divide and conquer).  False when LAPACK reports failure.
bool symmetric_eigen(ConstMatRef a, RealVector& values, RealMatrix& vectors);

// The eigenvalues (ascending) alone, likewise (dsyevd without vectors).
bool symmetric_eigenvalues(ConstMatRef a, RealVector& values);

TRAILERCERT_SDP_DETAIL_END
