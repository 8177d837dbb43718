# trailercert::lattices — state lattice: motion primitives by optimal control (3.3) with Ipopt,
# symmetries and time reversal, reduction, A* over the lattice (thesis 3.5.1).
trailercert_add_module(lattices
  SOURCES src/ocp.cpp src/spec.cpp src/build.cpp src/io.cpp src/plan.cpp
  PUBLIC_LIBS trailercert::models trailercert::certificate_format Eigen3::Eigen
  PRIVATE_LIBS PkgConfig::IPOPT yaml-cpp nlohmann_json::nlohmann_json)
