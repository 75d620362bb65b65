#!/usr/bin/env bash
# Installs voxprm and uses it from outside the source tree, as a user would:
#  cmake  `cmake --install` of a finished build into a temporary prefix; tests/install_consumer
#         (find_package(voxprm CONFIG), voxprm::voxprm and voxprm::voxel, every installed
#         header) configured with CMAKE_PREFIX_PATH=<prefix>, built and run: it plans the
#         installed Easy problem (voxprm_DATA_DIR) and checks the path; the installed CLI plans
#         it too. Nothing after the install reads the source tree's data/.
#  pip    `pip install .` into a temporary virtual environment (python3 -m venv
#         --system-site-packages; pip --no-build-isolation --no-index: Debian's setuptools and
#         NumPy, no package index), then the Python tests (tests/python) against it, with the
#         working directory outside the tree and no PYTHONPATH.
# Usage: scripts/install_test.sh [cmake|pip]...   (default: both)
# Environment: VOXPRM_BUILD (the build to install, default build: built already, e.g. by
# scripts/setup.sh), VOXPRM_PYTHON (the venv's interpreter, default the build's Python3_EXECUTABLE,
# else /usr/bin/python3), VOXPRM_JOBS (compile jobs, default nproc). The build's compiler
# launcher (ccache) is used for the consumer and the pip build too.
# A part that does not apply to the build exits 77 (ctest: skipped) with one line saying why:
# either part for a sanitizer build (its libraries need the sanitizer runtime), pip for a build
# without the Python module.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "${VOXPRM_BUILD:-$here/build}" && pwd)
jobs=${VOXPRM_JOBS:-$(nproc)}
parts=("$@")
[ ${#parts[@]} -gt 0 ] || parts=(cmake pip)

cache() { sed -n "s/^$1:[A-Z]*=//p" "$build/CMakeCache.txt"; }
[ -f "$build/CMakeCache.txt" ] || { echo "install_test: $build is not a CMake build" >&2; exit 2; }
if [ -n "$(cache VOXPRM_SANITIZE)" ]; then
  echo "install_test: skipped: $build is a sanitizer build ($(cache VOXPRM_SANITIZE))"
  exit 77
fi
launcher=$(cache CMAKE_CXX_COMPILER_LAUNCHER)
launcher_arg=()
[ -z "$launcher" ] || launcher_arg=("-DCMAKE_CXX_COMPILER_LAUNCHER=$launcher")

tmp=$(mktemp -d "${TMPDIR:-/tmp}/voxprm-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT

run_cmake() {
  local t0=$SECONDS prefix=$tmp/prefix
  cmake --install "$build" --prefix "$prefix" >"$tmp/install.log"
  local data=$prefix/share/voxprm/omplapp
  for f in bin/voxprm include/voxprm/core/types.h lib/cmake/voxprm/voxprmConfig.cmake \
    lib/cmake/voxprm/voxprmConfigVersion.cmake share/voxprm/omplapp/LICENSE \
    share/voxprm/omplapp/Easy.cfg share/voxprm/omplapp/Easy_env.dae; do
    [ -e "$prefix/$f" ] || { echo "install_test: $f not installed" >&2; exit 1; }
  done
  cmake -S "$here/tests/install_consumer" -B "$tmp/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    "-DCMAKE_PREFIX_PATH=$prefix" "${launcher_arg[@]}" >"$tmp/consumer.log"
  cmake --build "$tmp/consumer" -j "$jobs" >>"$tmp/consumer.log" ||
    { cat "$tmp/consumer.log" >&2; exit 1; }
  (cd "$tmp" && "$tmp/consumer/voxel_box" && "$tmp/consumer/plan_problem")
  # The installed CLI, from a folder of its own.
  (cd "$tmp" && "$prefix/bin/voxprm" plan "$data/Easy.cfg" --seed 1 --out easy.path >cli.log)
  [ -s "$tmp/easy.path" ] || { echo "install_test: the installed voxprm wrote no path" >&2; exit 1; }
  (cd "$tmp" && "$prefix/bin/voxprm" validate "$data/Easy.cfg" easy.path >>cli.log)
  echo "install_test: cmake: installed, consumer built and run, installed CLI planned Easy" \
    "($((SECONDS - t0)) s)"
}

run_pip() {
  local t0=$SECONDS venv=$tmp/venv
  local python=${VOXPRM_PYTHON:-$(cache Python3_EXECUTABLE)}
  python=${python:-/usr/bin/python3}
  if ! compgen -G "$build/python/voxprm/_voxprm*.so" >/dev/null; then
    echo "install_test: skipped: $build has no Python module (pybind11 or Python's" \
      "development files were not found)"
    exit 77
  fi
  if ! "$python" -c 'import ensurepip, setuptools, wheel, numpy' 2>/dev/null; then
    echo "install_test: skipped: $python lacks venv, setuptools, wheel or NumPy (Debian:" \
      "python3-venv python3-setuptools python3-wheel python3-numpy; scripts/setup.sh)"
    exit 77
  fi
  "$python" -m venv --system-site-packages "$venv"
  # In the tree, as a user's `pip install .`: the CMake build is kept in build-pip/.
  (cd "$here" && CMAKE_BUILD_PARALLEL_LEVEL=$jobs CMAKE_ARGS="${launcher_arg[*]}" \
    "$venv/bin/pip" install --no-build-isolation --no-index --no-cache-dir . >"$tmp/pip.log" 2>&1) ||
    { tail -40 "$tmp/pip.log" >&2; exit 1; }
  cd "$tmp"
  unset PYTHONPATH
  "$venv/bin/python" - "$venv" <<'PY'
import pathlib, sys
import voxprm
where = pathlib.Path(voxprm.__file__).resolve()
assert pathlib.Path(sys.argv[1]).resolve() in where.parents, f"voxprm imported from {where}"
print(f"install_test: pip: voxprm {voxprm.__version__} from {where.parent}")
PY
  MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1 "$venv/bin/python" -m pytest -q -p no:cacheprovider \
    "$here/tests/python"
  echo "install_test: pip: installed into a venv, Python tests passed ($((SECONDS - t0)) s)"
}

for part in "${parts[@]}"; do
  case $part in
    cmake) run_cmake ;;
    pip) run_pip ;;
    *) echo "install_test: unknown part '$part' (expected cmake or pip)" >&2; exit 2 ;;
  esac
done
