#!/usr/bin/env bash
# The README's first command: set up, build, and run the main job on a bundled problem.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
out="$here/out/Easy"
mkdir -p "$out"
"$here/build/apps/voxprm/voxprm" voxelize "$here/data/omplapp/Easy.cfg" --out-dir "$out"
if "$here/build/apps/voxprm/voxprm" plan --help >/dev/null 2>&1; then
  "$here/build/apps/voxprm/voxprm" plan "$here/data/omplapp/Easy.cfg" --out "$out/Easy.path"
fi
