trailercert_add_test(test_lmi
  SOURCES test_lmi.cpp test_problems.cpp
  LIBS trailercert::lmi
  LABELS fast)
# The 1,024-vertex box LDI takes about two minutes under ASan + UBSan: its own executable,
# labelled `slow`, which CI runs in the Release step only.
trailercert_add_test(test_lmi_slow
  SOURCES test_problems_slow.cpp
  LIBS trailercert::lmi
  LABELS slow)
