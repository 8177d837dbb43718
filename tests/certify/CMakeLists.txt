# The cheap input checks are `fast`; the whole certify job on the default truck takes
# 40 s to 2.5 min a test under ASan + UBSan, so it is its own executable, labelled `slow`:
# CI runs it in the Release step only.
trailercert_add_test(test_certify
  SOURCES test_certify.cpp
  LIBS trailercert::certify
  LABELS fast)
trailercert_add_test(test_certify_slow
  SOURCES test_certify_slow.cpp
  LIBS trailercert::certify
  LABELS slow)
foreach(t test_certify test_certify_slow)
  target_compile_definitions(${t} PRIVATE
    TRAILERCERT_VEHICLES_DIR="${PROJECT_SOURCE_DIR}/models/vehicles")
endforeach()
