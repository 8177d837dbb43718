# trailercert::check — the independent certificate checker (docs/certificate-format.md).
trailercert_add_module(check
  SOURCES src/exact.cpp src/check.cpp src/check_hybrid.cpp src/check_report.cpp
  PUBLIC_LIBS trailercert::certificate_format
  PRIVATE_LIBS trailercert::models trailercert_deps::gmpxx)
