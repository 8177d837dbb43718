# trailercert::report — SVG plots and one self-contained HTML file (the STL, and the atomic file writer of the certificate format).
trailercert_add_module(report
  SOURCES src/svg.cpp src/html.cpp
  PUBLIC_LIBS trailercert::certificate_format)
