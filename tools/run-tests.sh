#!/usr/bin/env bash
# The whole test suite, as CI runs it: set up, build Release with warnings as errors and run
# every test (GCC); then build with AddressSanitizer + UndefinedBehaviorSanitizer (clang) and run
# the tests labelled `sanitize`; then fuzz the certificate checker with libFuzzer (clang) for a
# bounded time.  docs/architecture.md ("Build configurations") gives each step's time.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/bootstrap-debian.sh
jobs=$(nproc 2>/dev/null || echo 2)
# Ninja: a target's objects compile while the libraries it links are still being built (Make
# waits for each whole target), so the one long object, synthesis/sdp/src/solver.cpp, overlaps
# the rest of the build.  A build directory configured earlier keeps its generator.
generator() { [ -f "$1/CMakeCache.txt" ] || echo "-GNinja"; }
step() { echo "== $* ($(date -u +%H:%M:%S) UTC, ${SECONDS} s)"; }

step "Release build, all tests"
# A unity build (CMake batches a target's sources into one translation unit): the Eigen, CLI11
# and nlohmann-json templates every file instantiates are compiled once per batch, not once per
# file, which takes a third off the build.  The fuzz build below compiles the checker file by
# file, so a checker source that only builds thanks to its batch neighbours' includes fails CI.
cmake -S . -B build $(generator build) -DCMAKE_BUILD_TYPE=Release -DTRAILERCERT_WERROR=ON -DCMAKE_UNITY_BUILD=ON
cmake --build build -j "$jobs"
step "Release tests"
ctest --test-dir build -j "$jobs" --output-on-failure --timeout 1200

step "ASan + UBSan build (clang), the sanitize tests"
# Only the target sanitize_tests (what `ctest -L sanitize` runs: the certificate format and
# checker, the SDP solver, the models; tests/CMakeLists.txt says why not all), as a unity build.
# -g1: line tables are all ASan and UBSan need for file:line in their reports; full -g makes the
# objects twice as large and the build slower.  clang, not GCC: it compiles this tree in two
# thirds of GCC's time (GCC's front end spends minutes in the fixed-size Eigen kernels of
# synthesis/sdp/src/solver.cpp), and a second compiler's warnings, as errors, come with it.
cmake -S . -B build-sanitize $(generator build-sanitize) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-g1 \
  -DTRAILERCERT_SANITIZE=ON -DTRAILERCERT_WERROR=ON -DCMAKE_UNITY_BUILD=ON
cmake --build build-sanitize -j "$jobs" --target sanitize_tests
# A sanitize test whose executable sanitize_tests missed would silently vanish from
# `ctest -L sanitize`: both builds must list the same sanitize tests.
count() { ctest --test-dir "$1" -N -L sanitize | grep -c ' Test *#'; }
if [ "$(count build)" -ne "$(count build-sanitize)" ]; then
  echo "run-tests: the sanitizer build has $(count build-sanitize) sanitize tests, the Release build $(count build)" >&2
  exit 1
fi
step "sanitizer tests"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize -L sanitize -j "$jobs" --output-on-failure --timeout 1200 --no-tests=error

# 40 CPU-seconds of fuzzing, spread over the cores: fork mode runs one fuzzing process per core on
# the shared corpus and stops at the first crash, with a non-zero exit.
fuzz_seconds=$(( (40 + jobs - 1) / jobs ))
step "libFuzzer (clang, ASan + UBSan): the certificate reader and checker, $jobs x $fuzz_seconds s"
cmake -S . -B build-fuzz $(generator build-fuzz) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRAILERCERT_FUZZ=ON -DTRAILERCERT_BUILD_TESTS=OFF
cmake --build build-fuzz -j "$jobs" --target fuzz_check
corpus=$(mktemp -d)
trap 'rm -rf "$corpus"' EXIT
cp certificates/examples/*.json "$corpus"/   # seeds: the shipped certificates
build-fuzz/certificates/fuzz/fuzz_check -fork="$jobs" -max_total_time="$fuzz_seconds" -max_len=131072 -timeout=10 \
  -rss_limit_mb=4096 -print_final_stats=1 "$corpus"
step "done"
