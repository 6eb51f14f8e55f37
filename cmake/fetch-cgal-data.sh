#!/usr/bin/env bash
# Fetches CGAL's data meshes (data/meshes/*.off of Debian's libcgal-demo) into DIR, for the
# tests that run devfab on real meshes. Idempotent: nothing is done when DIR holds them.
# The meshes are CGAL's, under its licences: they are downloaded, never committed.
#   cmake/fetch-cgal-data.sh build/cgal-data
set -euo pipefail
dir=${1:?"usage: fetch-cgal-data.sh DIR (e.g. build/cgal-data)"}
[[ -f "$dir/meshes/blobby.off" ]] && exit 0
mkdir -p "$(dirname "$dir")"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# apt-get download needs no root, but the package lists; fetch them once if they lack it.
if ! (cd "$work" && apt-get download libcgal-demo >/dev/null 2>&1); then
  sudo=""
  [[ $(id -u) -eq 0 ]] || sudo="sudo"
  $sudo apt-get update -qq
  (cd "$work" && apt-get download libcgal-demo)
fi
dpkg-deb -x "$work"/libcgal-demo_*.deb "$work/package"
mkdir -p "$work/data"
tar -xzf "$work/package/usr/share/doc/libcgal-dev/data.tar.gz" -C "$work/data" data/meshes
rm -rf "$dir"
mv "$work/data/data" "$dir"
echo "fetch-cgal-data.sh: CGAL's data meshes in $dir ($(ls "$dir/meshes" | wc -l) files)"
