# trailercert::report — SVG plots and one self-contained HTML file (no dependencies but the STL).
trailercert_add_module(report
  SOURCES src/svg.cpp src/html.cpp)
