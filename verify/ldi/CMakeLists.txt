# trailercert::ldi — proved polytopic LDIs: NLopt finds entry bounds, interval branch-and-bound
# proves them on the templated model code.
trailercert_add_module(ldi
  SOURCES src/ldi.cpp
  PUBLIC_LIBS trailercert::models Eigen3::Eigen
  PRIVATE_LIBS NLopt::nlopt_cxx)
