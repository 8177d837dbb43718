#!/usr/bin/env bash
# The whole test suite, as CI runs it: set up, build Release with warnings as errors and run
# every test (GCC); then build with AddressSanitizer + UndefinedBehaviorSanitizer (clang) and run
# the fast tests; then fuzz the certificate checker with libFuzzer (clang) for a bounded time.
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
# file, which takes a third off the build.  The sanitizer build below compiles file by file, so a
# source that only builds thanks to its batch neighbours' includes still fails CI.
cmake -S . -B build $(generator build) -DCMAKE_BUILD_TYPE=Release -DTRAILERCERT_WERROR=ON -DCMAKE_UNITY_BUILD=ON
cmake --build build -j "$jobs"
step "Release tests"
ctest --test-dir build -j "$jobs" --output-on-failure --timeout 1200

step "ASan + UBSan build (clang), fast tests"
# Only the target fast_tests (what `ctest -L fast` runs), not the slow, sdplib and benchmark
# executables.  -g1: line tables are all ASan and UBSan need for file:line in their reports;
# full -g makes the objects twice as large and the build slower.  clang, not GCC: it builds this
# tree in half GCC's time (GCC's front end spends minutes in the fixed-size Eigen kernels of
# synthesis/sdp/src/solver.cpp), and a second compiler's warnings, as errors, come with it.
cmake -S . -B build-sanitize $(generator build-sanitize) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-g1 \
  -DTRAILERCERT_SANITIZE=ON -DTRAILERCERT_WERROR=ON
cmake --build build-sanitize -j "$jobs" --target fast_tests
# A fast test whose executable fast_tests missed would silently vanish from `ctest -L fast`:
# both builds must list the same fast tests.
fast_release=$(ctest --test-dir build -N -L fast | grep -c ' Test *#')
fast_sanitize=$(ctest --test-dir build-sanitize -N -L fast | grep -c ' Test *#')
if [ "$fast_release" -ne "$fast_sanitize" ]; then
  echo "run-tests: the sanitizer build has $fast_sanitize fast tests, the Release build $fast_release" >&2
  exit 1
fi
step "sanitizer tests"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize -L fast -j "$jobs" --output-on-failure --timeout 1200

# 60 CPU-seconds of fuzzing, spread over the cores: fork mode runs one fuzzing process per core on
# the shared corpus and stops at the first crash, with a non-zero exit.
fuzz_seconds=$(( (60 + jobs - 1) / jobs ))
step "libFuzzer (clang, ASan + UBSan): the certificate reader and checker, $jobs x $fuzz_seconds s"
cmake -S . -B build-fuzz $(generator build-fuzz) -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTRAILERCERT_FUZZ=ON -DTRAILERCERT_BUILD_TESTS=OFF
cmake --build build-fuzz -j "$jobs" --target fuzz_check
corpus=$(mktemp -d)
trap 'rm -rf "$corpus"' EXIT
cp certificates/examples/*.json "$corpus"/   # seeds: the shipped certificates
build-fuzz/certificates/fuzz/fuzz_check -fork="$jobs" -max_total_time="$fuzz_seconds" -max_len=131072 -timeout=10 \
  -rss_limit_mb=4096 -print_final_stats=1 "$corpus"
step "done"
