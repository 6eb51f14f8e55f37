#!/usr/bin/env bash
# Builds everything (core, biofab, devfab) in Release with warnings as errors and runs the
# whole test suite, including the install, packaging and stand-alone build checks; then the
# ThreadSanitizer build (clang) and its tests of the parallel parts of both halves (about
# 7 minutes on 2 cores). The AddressSanitizer + UndefinedBehaviorSanitizer run of the whole
# suite (`cmake --workflow --preset asan`) is run by hand, to keep this command short.
# Installs the Debian packages it needs first (cmake/install-deps.sh, idempotent).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake/install-deps.sh
cmake/fetch-cgal-data.sh build/cgal-data   # CGAL's data meshes for the devfab tests on real meshes
cmake --workflow --preset release
cmake --workflow --preset tsan
