#!/usr/bin/env bash
# The whole test suite, as CI runs it: set up, build Release with warnings as errors and run
# every test; then build with AddressSanitizer + UndefinedBehaviorSanitizer and run the fast tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/bootstrap-debian.sh
jobs=$(nproc 2>/dev/null || echo 2)

echo "== Release build, all tests"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DTRAILERCERT_WERROR=ON
cmake --build build -j "$jobs"
ctest --test-dir build -j "$jobs" --output-on-failure --timeout 1200

echo "== ASan + UBSan build, fast tests"
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DTRAILERCERT_SANITIZE=ON -DTRAILERCERT_WERROR=ON
cmake --build build-sanitize -j "$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build-sanitize -L fast -j "$jobs" --output-on-failure --timeout 1200
