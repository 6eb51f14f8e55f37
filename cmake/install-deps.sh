#!/usr/bin/env bash
# Installs the Debian 12 packages the toolkit needs to build, test and package.
# Idempotent: packages already present are left alone; safe to run any number of times.
#   cmake/install-deps.sh            everything (core, biofab, devfab, tests, benchmarks)
#   cmake/install-deps.sh core       only what core needs
#   cmake/install-deps.sh biofab     core + biofab
#   cmake/install-deps.sh devfab     core + devfab
set -euo pipefail

base=(build-essential cmake ninja-build pkg-config dpkg-dev file
      libeigen3-dev libsuitesparse-dev
      libopenblas0-serial)  # optimised single-threaded BLAS for CHOLMOD's supernodal factorisation
tests=(libgtest-dev libgmock-dev libbenchmark-dev libnanoflann-dev
       help2man    # manual pages of the installed commands, made from their --help
       lintian     # the packaging test checks every .deb with it
       librsvg2-bin   # rsvg-convert: the devfab tests render the blueprints they write
       clang libclang-rt-14-dev libomp-dev)  # the fuzz smoke test (libFuzzer, sanitizers) and the tsan preset
biofab=(nlohmann-json3-dev
        libopenvdb-dev libboost-iostreams-dev)  # the spheroid surfaces (BIOFAB_WITH_OPENVDB); OpenVDB brings TBB
devfab=(libcgal-dev libgmp-dev libmpfr-dev)

case "${1:-all}" in
  core)   want=("${base[@]}" "${tests[@]}") ;;
  biofab) want=("${base[@]}" "${tests[@]}" "${biofab[@]}") ;;
  devfab) want=("${base[@]}" "${tests[@]}" "${devfab[@]}") ;;
  all)    want=("${base[@]}" "${tests[@]}" "${biofab[@]}" "${devfab[@]}") ;;
  *) echo "install-deps.sh: unknown part '$1' (use core, biofab, devfab or all)" >&2; exit 2 ;;
esac

missing=()
for p in "${want[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q '^install ok installed$' || missing+=("$p")
done
((${#missing[@]})) || exit 0

sudo=""
[[ $(id -u) -eq 0 ]] || sudo="sudo"
echo "install-deps.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y --no-install-recommends "${missing[@]}"
