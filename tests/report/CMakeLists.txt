trailercert_add_test(test_report
  SOURCES test_report.cpp
  LIBS trailercert::report
  LABELS fast)
