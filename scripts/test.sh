#!/usr/bin/env bash
# Builds everything (core, biofab, devfab) in Release with warnings as errors and runs the
# whole test suite, including the install, packaging and stand-alone build checks; then the
# ThreadSanitizer build (clang) and its tests of the parallel parts of both halves; then the
# AddressSanitizer + UndefinedBehaviorSanitizer build and the whole suite under it (but the
# install checks, which build the same code again). Installs the Debian packages it needs
# first (cmake/install-deps.sh, idempotent).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake/install-deps.sh
cmake/fetch-cgal-data.sh build/cgal-data   # CGAL's data meshes for the devfab tests on real meshes
cmake --workflow --preset release
cmake --workflow --preset tsan
cmake --workflow --preset asan
