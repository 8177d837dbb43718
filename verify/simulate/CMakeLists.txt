# trailercert::simulate — the nonlinear closed loop and Monte Carlo falsification.
trailercert_add_module(simulate
  SOURCES src/simulate.cpp
  PUBLIC_LIBS trailercert::models Eigen3::Eigen)
