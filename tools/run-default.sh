#!/usr/bin/env bash
# The main job: set up, build, and run trailercert on the default vehicle (the full-scale truck
# with a dolly-steered trailer).  Extra arguments go to the command, e.g. --json.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/bootstrap-debian.sh
jobs=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build --target trailercert -j "$jobs"
exec build/tools/trailercert model info models/vehicles/truck-dolly-trailer.yaml "$@"
