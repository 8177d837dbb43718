# trailercert::hybrid — the lattice planner + controller as a switched system: transition maps
# along primitives, the succession graph, Lyapunov LMIs (our SDP solver), pruning, constraints,
# the hybrid certificate and closed-loop simulation of plans.
trailercert_add_module(hybrid
  SOURCES src/transition.cpp src/switched.cpp src/io.cpp src/simulate_plan.cpp
  PUBLIC_LIBS trailercert::lattices trailercert::models trailercert::sdp nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE_LIBS trailercert::lmi trailercert::check trailercert::certificate_format trailercert::simulate trailercert::report)
# Compiled on its own in unity builds (CI's Release build): inlined together with the other
# sources, nlohmann-json's json::value() draws a false -Wnull-dereference from GCC 12.
set_source_files_properties(src/io.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
