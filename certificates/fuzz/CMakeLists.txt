# libFuzzer target for the certificate reader and checker (clang only; TRAILERCERT_FUZZ=ON).
# tools/run-tests.sh builds it in build-fuzz and runs it for a bounded time, seeded with the
# shipped certificates.
add_executable(fuzz_check fuzz_check.cpp)
target_link_libraries(fuzz_check PRIVATE trailercert::check)
target_compile_options(fuzz_check PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_check PRIVATE -fsanitize=fuzzer,address,undefined)
