#!/usr/bin/env bash
# The README's first command: set up, build, and run the main job on a bundled problem:
# plan a path for OMPL.app's Easy problem with voxprm's default planner, check it, and write
# pictures (distance-field slices and an offline HTML viewer of the solution).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
"$here/scripts/setup.sh" "$here/build"
voxprm="$here/build/apps/voxprm/voxprm"
problem="$here/data/omplapp/Easy.cfg"
out="$here/out/Easy"
mkdir -p "$out"
"$voxprm" plan "$problem" --out "$out/Easy.path"
"$voxprm" validate "$problem" "$out/Easy.path" --resolution-scale 0.1
"$voxprm" voxelize "$problem" --out-dir "$out" --quiet
if "$voxprm" view "$problem" --path "$out/Easy.path" --html "$out/Easy.html" --medial; then
  echo "demo: open $out/Easy.html in a browser to watch the robot move along the path"
fi
