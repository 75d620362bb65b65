#!/usr/bin/env bash
# The README's second command: set up, build (warnings as errors), and run every test.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build="$here/build"
VOXPRM_CMAKE_ARGS="-DVOXPRM_WERROR=ON ${VOXPRM_CMAKE_ARGS:-}" "$here/scripts/setup.sh" "$build"
ctest --test-dir "$build" --output-on-failure -j "$(nproc)" --timeout 600
