# Each core library is found, linked and does one real computation: the link lines that later
# modules (synthesis, verify, lattices, certificates) build on are checked from the start.
trailercert_add_test(test_dependencies
  SOURCES test_dependencies.cpp
  LIBS Eigen3::Eigen trailercert_deps::cholmod trailercert_deps::gmpxx NLopt::nlopt_cxx
       PkgConfig::IPOPT CGAL::CGAL
  LABELS fast)
