#!/usr/bin/env bash
# Regenerates the shipped example certificates: one per shipped vehicle (the default truck in both
# directions), each written by `trailercert certify` only after the independent checker accepted
# it, and the hybrid certificate of the default lattice (`trailercert prune`); then all are checked
# once more from the files.  Usage (from the repository root, after a build):
#   bash certificates/examples/regenerate.sh [path/to/trailercert]
set -euo pipefail
cd "$(dirname "$0")/../.."
tc=${1:-build/tools/trailercert}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
certify() {  # VEHICLE DIRECTION NAME
  "$tc" certify "models/vehicles/$1.yaml" --direction "$2" --monte-carlo 20 --seed 1 --out "$out/$3" >/dev/null 2>&1
  cp "$out/$3/certificate.json" "certificates/examples/$3.json"
  echo "certificates/examples/$3.json"
}
certify truck-dolly-trailer backward truck-dolly-trailer-backward
certify truck-dolly-trailer forward truck-dolly-trailer-forward
certify car-offaxle-trailer backward car-offaxle-trailer-backward
certify bicycle backward bicycle-backward
# The hybrid certificate of the default lattice with the two truck certificates (docs/hybrid.md).
"$tc" lattice build models/vehicles/truck-dolly-trailer.yaml lattices/specs/default.yaml --out "$out/lattice.json" >/dev/null 2>&1
"$tc" prune "$out/lattice.json" certificates/examples/truck-dolly-trailer-backward.json \
  certificates/examples/truck-dolly-trailer-forward.json --out "$out/constraints.json" \
  --certificate certificates/examples/truck-dolly-trailer-hybrid.json >/dev/null 2>&1
echo "certificates/examples/truck-dolly-trailer-hybrid.json"
"$tc" check certificates/examples/*.json
