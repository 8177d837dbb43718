# trailercert::lq — continuous-time algebraic Riccati equation and the LQ gain (thesis 4.19-4.22).
trailercert_add_module(lq
  SOURCES src/lq.cpp
  PUBLIC_LIBS Eigen3::Eigen)
