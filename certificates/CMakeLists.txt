# certificates/ — the certificate format (bottom of the graph, beside models) and the independent
# checker, which links the format, models and GMP only: never synthesis, verify, NLopt or the SDP
# solver (tests/certificates checks the link line).
add_subdirectory(format)
add_subdirectory(check)
if(TRAILERCERT_FUZZ)
  add_subdirectory(fuzz)
endif()
