#!/usr/bin/env bash
# Installs the Debian 12 packages voxprm needs (as root, or with sudo), then configures and
# builds it. Usage: scripts/setup.sh [build-dir]   (default: build)
# Environment: VOXPRM_CMAKE_ARGS adds CMake options (e.g. -DVOXPRM_WERROR=ON).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$here/build}

packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libfcl-dev libccd-dev libassimp-dev libcli11-dev
  nlohmann-json3-dev libgtest-dev libgmock-dev libbenchmark-dev libompl-dev
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libode-dev
  libpng-dev python3 python3-numpy python3-scipy chromium
  libfreetype-dev fonts-dejavu-core  # the PNG plots' text: FreeType, DejaVu Sans (compiled in)
  libembree-dev  # the LIDAR simulator (src/voxprm/sensor): Embree 3 and its TBB
  liboctomap-dev liblzf-dev  # sensor input: OctoMap prior maps, PCL's compressed PCD data
  libdynamicedt3d-dev  # bench/edt: the incremental distance field against DynamicEDT3D
  python3-dev pybind11-dev python3-pytest python3-matplotlib  # the Python module and its tests
  python3-venv python3-setuptools python3-wheel python3-pip  # pip install . (scripts/install_test.sh)
  clang libclang-rt-14-dev  # scripts/fuzz.sh: clang's libFuzzer and sanitizer runtimes
  libopenmpi-dev openmpi-bin  # bench under mpirun (VOXPRM_MPI): Open MPI and its mpirun
)
# Node.js and npm build the viewer's bundle; a machine may already have them from elsewhere
# (NodeSource's nodejs ships npm and conflicts with Debian's npm package), so only the missing
# commands are installed.
command -v node >/dev/null 2>&1 || packages+=(nodejs)
command -v npm >/dev/null 2>&1 || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
fi

# shellcheck disable=SC2086
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release ${VOXPRM_CMAKE_ARGS:-} >&2
cmake --build "$build" -j "$(nproc)" >&2
