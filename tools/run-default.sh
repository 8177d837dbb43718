#!/usr/bin/env bash
# The main job: set up, build, and certify the default vehicle (the full-scale truck with a
# dolly-steered trailer) backwards and forwards.  Writes out/<direction>/certificate.json and
# out/<direction>/report.html, then checks both certificates with the standalone independent
# checker, as a user's CI would.  Extra arguments go to both certify runs, e.g. --json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/bootstrap-debian.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target trailercert trailercert-check -j "$jobs"
vehicle=models/vehicles/truck-dolly-trailer.yaml
build/tools/trailercert model info "$vehicle"
for direction in backward forward; do
  build/tools/trailercert certify "$vehicle" --direction "$direction" --out "out/$direction" "$@"
done
build/tools/trailercert-check out/backward/certificate.json out/forward/certificate.json
