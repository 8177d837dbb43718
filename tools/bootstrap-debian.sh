#!/usr/bin/env bash
# Installs every Debian 12 package trailercert builds, tests and benchmarks with. Idempotent:
# when all are present it changes nothing; otherwise it runs `apt-get update` first, then
# installs only the missing ones.  Run as root (or with sudo available).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config git  # toolchain
  libeigen3-dev                                  # dense linear algebra, autodiff
  libsuitesparse-dev                             # CHOLMOD sparse Cholesky (SDP solver)
  liblapack-dev libblas-dev                      # the SDP solver's large blocks (OpenBLAS at run time)
  libopenblas-serial-dev                         # OpenBLAS archive linked into the static trailercert-sdp
  libnlopt-cxx-dev                               # global optimization (LDI bounds)
  coinor-libipopt-dev                            # nonlinear programming (motion primitives)
  libcgal-dev libgmp-dev libmpfr-dev             # exact geometry and rationals (checker)
  libboost-dev                                   # Boost headers
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev  # YAML in, JSON out, command line
  libgtest-dev libgmock-dev libbenchmark-dev     # tests and benchmarks
  clang libclang-rt-14-dev                       # libFuzzer target of the certificate checker
  # SDP peers and the benchmark driver; libopenblas0-pthread named, or libopenblas0's
  # "pthread | openmp | serial" would be met by the serial build that libopenblas-serial-dev
  # brings, and every run would become single-threaded.
  coinor-csdp sdpa libopenblas0 libopenblas0-pthread python3 time
  python3-jsonschema                             # the certificate schema test
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "bootstrap: all ${#PACKAGES[@]} Debian packages are installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "bootstrap: installing ${missing[*]}"
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
