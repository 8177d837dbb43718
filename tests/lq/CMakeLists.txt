trailercert_add_test(test_lq
  SOURCES test_lq.cpp
  LIBS trailercert::lq
  LABELS fast)
