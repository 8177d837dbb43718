# trailercert::lmi — matrix variables, affine matrix expressions and LMI constraints compiled to
# trailercert::sdp's standard form; the Lyapunov/synthesis problems (4.13), (4.14), (4.48)-(4.50).
trailercert_add_module(lmi
  SOURCES src/lmi.cpp src/problems.cpp
  PUBLIC_LIBS trailercert::sdp Eigen3::Eigen)
