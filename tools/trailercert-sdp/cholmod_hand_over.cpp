// The static front end's CHOLMOD (hand_over.hpp): the ten routines the solver calls, each
// handing the run over to trailercert-sdp-full. The solver factors a Schur complement by
// CHOLMOD only in double precision, when told to (--linear-solver sparse), or from 200
// variables on when the Schur complement's pattern is sparse enough. The front end hands a
// request over before solving, and every problem of 200 variables or more too without OpenBLAS
// linked in (sdp::may_use_system_libraries), with it those for which the solver will choose
// CHOLMOD (sdp::may_choose_sparse_schur), after the parse; so these are not reached there.
// Should the solver's choice differ from that prediction, cholmod_start hands over while the
// solver is set up, before its first iteration. Leaving CHOLMOD, its
// orderings and the OpenMP runtime out of the front end saves their start-up (0.1 ms on
// truss1) and 0.5 MB of its executable. The declarations come from cholmod.h itself, so that
// a changed signature fails to compile.
#include <cholmod.h>

extern "C" [[noreturn]] void trailercert_sdp_hand_over(const char* routine);

extern "C" {
int cholmod_start(cholmod_common*) { trailercert_sdp_hand_over("cholmod_start"); }
int cholmod_finish(cholmod_common*) { trailercert_sdp_hand_over("cholmod_finish"); }
cholmod_sparse* cholmod_allocate_sparse(size_t, size_t, size_t, int, int, int, int, cholmod_common*) {
  trailercert_sdp_hand_over("cholmod_allocate_sparse");
}
cholmod_dense* cholmod_allocate_dense(size_t, size_t, size_t, int, cholmod_common*) {
  trailercert_sdp_hand_over("cholmod_allocate_dense");
}
cholmod_factor* cholmod_analyze(cholmod_sparse*, cholmod_common*) { trailercert_sdp_hand_over("cholmod_analyze"); }
int cholmod_factorize(cholmod_sparse*, cholmod_factor*, cholmod_common*) { trailercert_sdp_hand_over("cholmod_factorize"); }
int cholmod_free_dense(cholmod_dense**, cholmod_common*) { trailercert_sdp_hand_over("cholmod_free_dense"); }
int cholmod_free_factor(cholmod_factor**, cholmod_common*) { trailercert_sdp_hand_over("cholmod_free_factor"); }
int cholmod_free_sparse(cholmod_sparse**, cholmod_common*) { trailercert_sdp_hand_over("cholmod_free_sparse"); }
cholmod_dense* cholmod_solve(int, cholmod_factor*, cholmod_dense*, cholmod_common*) {
  trailercert_sdp_hand_over("cholmod_solve");
}
}
