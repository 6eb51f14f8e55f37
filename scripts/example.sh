#!/usr/bin/env bash
# The main job on the shipped examples: builds the commands in Release, then
#  - biofab: simulates the fusion of the shipped spheroid pair (examples/scenes/fusion_pair.json)
#    into out/fusion_pair/ (particle frames as PLY, metrics.csv, plots/metrics.svg, report.json),
#    and 100 frames of thesis figure 5.4's pair with its surfaces into out/fusion_surfaces/
#    (surface/frame_%05d.obj, plots/silhouettes.svg);
#  - devfab: computes the curvature-aligned cross-field and candidate paths of the shipped
#    mesh (examples/meshes/) into out/field/ (cross_field.csv, singularities.csv, paths.obj, field.svg),
#    and runs the whole pipeline on it within 2 % of the diagonal into out/devfab/: the strips to cut
#    (patches.obj, flattened in its vt), the blueprint (blueprint.svg, patches/), a 3D preview and
#    report.json.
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

echo "== fabcore-info: the shipped mesh's validation report and measures"
"$bin/core/fabcore-info" examples/meshes/ellipsoid.obj

if [[ -x $bin/biofab/biofab ]]; then
  echo "== biofab: fusion of two solid spheroids -> out/fusion_pair/"
  "$bin/biofab/biofab" run examples/scenes/fusion_pair.json --out out/fusion_pair
  tail -n 1 out/fusion_pair/metrics.csv | awk -F, '{printf "final frame %s: doublet length %s, width %s, contact length %s, sin2theta %s\n", $1, $3, $4, $5, $6}'
  echo "== biofab: the pair of thesis figure 5.4 with its advected surfaces, 100 frames -> out/fusion_surfaces/"
  "$bin/biofab/biofab" run examples/scenes/figure_5_4_surfaces.json --frames 100 --out out/fusion_surfaces
fi

if [[ -x $bin/devfab/devfab ]]; then
  echo "== devfab: curvature-aligned cross-field and candidate paths -> out/field/"
  "$bin/devfab/devfab" field examples/meshes/ellipsoid.obj --out out/field
  echo "== devfab: ruling patches, strips and blueprint within 2 % of the diagonal -> out/devfab/"
  "$bin/devfab/devfab" run examples/meshes/ellipsoid.obj --emax 0.02 --tabs --out out/devfab
fi
echo "== outputs are in out/ (see README.md, 'Where outputs go')"
