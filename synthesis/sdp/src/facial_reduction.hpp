// Facial reduction before the solve (docs/sdp.md, "Facial reduction"), with the certificate
// found among the constraints themselves: a constraint i with cᵢ = 0 whose Fᵢ is semidefinite
// (s·Fᵢ ⪰ 0, s = ±1).  Every feasible Y then has ⟨s·Fᵢ, Y⟩ = 0 with both factors PSD, hence
// Fᵢ Y = 0 block by block: Y lies in the face {Y ⪰ 0 : range(Y) ⊆ null(Fᵢ)} of the cone and has
// no interior, the case where the embedding's τ goes to 0 and the iterations drag (SDPLIB's
// gpp: ⟨eeᵀ, Y⟩ = 0).  In each block Fᵢ touches, null(Fᵢ) = {u : u_P = R u_N} for the pivots P
// of Fᵢ's pivoted Cholesky factorization and the other coordinates N, R = −F_PP⁻¹ F_PN; with
// V = [R; I] (rows P, N), Y = V Ŷ Vᵀ and the reduced problem has F̂ⱼ = Vᵀ Fⱼ V without xᵢ.
// V is the identity but for |P| rows, so the reduced data stay as sparse as they were outside
// those rows.  The reduced dual is the original one exactly; the reduced primal is solved, and
// xᵢ is then chosen large enough to make the original Z ⪰ 0 (lift_result).
//
// Double only: it runs before either precision's solve, on the problem's double data.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "trailercert/sdp.hpp"

namespace trailercert::sdp::detail {

// One block of the original problem that Fᵢ touches.
struct FaceBlock {
  int block = 0;            // in the original problem
  int reduced_block = -1;   // in the reduced one; −1 when Fᵢ is definite there (Y's block is 0)
  std::vector<int> pivots;  // P, in pivot order
  std::vector<int> kept;    // N, ascending: original coordinate kept[a] is reduced coordinate a
  std::vector<int> coupled; // the reduced coordinates whose column of R may be nonzero (Fᵢ's support)
  Eigen::MatrixXd R;        // |P|×|coupled|: u_P = R u_coupled on null(Fᵢ)
  Eigen::MatrixXd G;        // s·F_PP, positive definite (a PSD block)
  bool lp = false;          // an LP block: R is empty, and G diagonal, held in g
  Eigen::VectorXd g;
};

struct FaceReduction {
  int variable = 0;               // 0-based: xᵢ, i = variable + 1, leaves the problem
  double sign = 1;                // s
  int rank = 0;                   // Σ |P| over the blocks
  std::vector<FaceBlock> faces;   // the blocks Fᵢ touches, ascending
  std::vector<int> face_of_block; // original block → its index in faces, −1 when Fᵢ misses it
  std::vector<int> block_map;     // original block → reduced block, −1 when removed
  Problem reduced;
};

// The first constraint that certifies a face, and the problem reduced to it; nullopt when there
// is none (or when reducing would leave a constraint with no data, or no block at all).  A PSD
// block's support S of Fᵢ is factored densely, O(|P|·|S|²) multiply–adds in two |S|×|S|
// matrices: a support of more than kMaxFactorOrder coordinates, or a factorization of more than
// kMaxFactorWork, is not looked at (a rank-one Fᵢ on a block of order 4000 is, in 256 MB).  Nor
// is a face whose reduced data would take more than kMaxReductionWork accumulated terms to form
// (an entry of Fⱼ between two pivots spreads over |coupled|²/2 entries, one between a pivot and
// a kept coordinate over |coupled|).
inline constexpr int kMaxFactorOrder = 4000;
inline constexpr double kMaxFactorWork = 4e8;
inline constexpr double kMaxReductionWork = 3e7;
std::optional<FaceReduction> find_face_reduction(const Problem& problem);

// A result of the reduced problem in the original one: x with xᵢ chosen so that Z ⪰ 0, Y = V Ŷ Vᵀ,
// Z equal to Ẑ on the face (so that the reduced run's residuals carry over); the certificate of
// primal infeasibility lifted like Y, and its residual, the objectives and the DIMACS errors
// evaluated on the original problem.  The status is the reduced one, for the caller to judge
// against the new errors; a dual infeasibility certificate is not lifted (the caller solves the
// original problem instead).
Result lift_result(const Problem& original, const FaceReduction& reduction, const Result& reduced);

}  // namespace trailercert::sdp::detail
