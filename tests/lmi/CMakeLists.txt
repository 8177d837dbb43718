trailercert_add_test(test_lmi
  SOURCES test_lmi.cpp test_problems.cpp
  LIBS trailercert::lmi
  LABELS fast)
