#!/usr/bin/env bash
# The main job on the shipped examples: builds the commands in Release, then
#  - biofab: simulates the fusion of the shipped spheroid pair (examples/scenes/fusion_pair.json)
#    into out/fusion_pair/ (particle frames as PLY, metrics.csv, report.json);
#  - devfab: computes the curvature-aligned cross-field and candidate paths of the shipped
#    mesh (examples/meshes/) into out/field/ (cross_field.csv, singularities.csv, paths.obj, field.svg).
# Installs the Debian packages it needs first (cmake/install-deps.sh, idempotent).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake/install-deps.sh
cmake --preset release >/dev/null
targets=(fabcore-info)
[[ -f biofab/CMakeLists.txt ]] && targets+=(biofab-command)
[[ -f devfab/CMakeLists.txt ]] && targets+=(devfab-command)
cmake --build --preset release --target "${targets[@]}"
bin=build/release
mkdir -p out
