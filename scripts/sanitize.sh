#!/usr/bin/env bash
# Sanitizer jobs (CI runs them after scripts/test.sh, which has installed the packages):
#  1. ASan + UBSan: the whole test suite built at -O1 (UB is fatal: -fno-sanitize-recover), run
#     by ctest; leaks are reported by LeakSanitizer at each test process's exit.
#  2. TSan: the multi-threaded parts (distance field, voxelization, voxel map, LIDAR simulator,
#     PRM planners, sampler preparation, collision checker) built at -O1, their test executables
#     run directly.
# Usage: scripts/sanitize.sh [asan|tsan]...   (default: both)
# Environment: VOXPRM_ASAN_BUILD, VOXPRM_TSAN_BUILD (build folders, default build-asan and
# build-tsan), VOXPRM_JOBS (build and test parallelism, default nproc), VOXPRM_SANITIZE_WERROR
# (ON makes warnings errors here too; default OFF: scripts/test.sh is the -Werror gate, and
# GCC's warnings change with -O1 and the instrumentation).
# Builds use the default compiler (g++ on Debian, as the Release build) and skip the benchmarks.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
asan_build=${VOXPRM_ASAN_BUILD:-$here/build-asan}
tsan_build=${VOXPRM_TSAN_BUILD:-$here/build-tsan}
jobs=${VOXPRM_JOBS:-$(nproc)}
jobs_list=("$@")
[ ${#jobs_list[@]} -gt 0 ] || jobs_list=(asan tsan)

# -O1 keeps the instrumented tests fast enough; -g1 gives file:line in the reports.
# The Python module is off: an instrumented extension needs the sanitizer runtime preloaded into
# the (uninstrumented) interpreter, and CPython's own allocations then swamp LeakSanitizer.
# MPI is off too: Open MPI keeps allocations it never frees, which LeakSanitizer would report in
# every bench test; the MPI sweep is tested in scripts/test.sh's build, and the sanitizer build
# tests the refusal to run under a launcher without it.
common=(-G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1"
        -DVOXPRM_BUILD_BENCH=OFF -DVOXPRM_BUILD_PYTHON=OFF -DVOXPRM_MPI=OFF
        "-DVOXPRM_WERROR=${VOXPRM_SANITIZE_WERROR:-OFF}")

# A sanitizer report exits 86, never 1 or 2, which the CLI tests read as "no solution" / "bad
# input" exit codes.
export ASAN_OPTIONS="exitcode=86:halt_on_error=1:detect_leaks=1:strict_string_checks=1:check_initialization_order=1:detect_invalid_pointer_pairs=0"
export UBSAN_OPTIONS="exitcode=86:halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="exitcode=86:suppressions=$here/scripts/sanitizers/lsan.supp:print_suppressions=0"
export TSAN_OPTIONS="exitcode=86:halt_on_error=1:second_deadlock_stack=1:suppressions=$here/scripts/sanitizers/tsan.supp"

run_asan() {
  local t0=$SECONDS
  cmake -S "$here" -B "$asan_build" "${common[@]}" -DVOXPRM_SANITIZE=address,undefined \
    -DCMAKE_CXX_FLAGS=-fno-sanitize-recover=undefined >/dev/null
  cmake --build "$asan_build" -j "$jobs"
  echo "sanitize: asan+ubsan build $((SECONDS - t0)) s" >&2
  # Excluded: label "browser" (browser.viewer): it tests the viewer's JavaScript in headless
  # Chromium, which is not instrumented; the C++ it drives (voxprm view, the fixture) is run under
  # ASan by the scene and CLI tests and by scene.gltf_validator.
  # Planning time limits that a test needs to be long enough (PlanCli.NoSolution..., which
  # expects roadmap vertices within 0.5 s; the RoadmapCli queries' 10 s) are scaled 10x: ASan at
  # -O1 runs the voxel map and the checks several times slower (tests/cli/cli_runner.h).
  t0=$SECONDS
  VOXPRM_TEST_TIME_SCALE=10 ctest --test-dir "$asan_build" --output-on-failure -j "$jobs" \
    --timeout 900 -LE browser
  echo "sanitize: asan+ubsan tests $((SECONDS - t0)) s" >&2
}

run_tsan() {
  local t0=$SECONDS
  # The multi-threaded code and the tests that run it with 2 or 3 threads.
  local targets=(voxprm_voxel_test voxprm_sensor_test voxprm_planning_test voxprm_sampling_test
                 voxprm_collision_test)
  cmake -S "$here" -B "$tsan_build" "${common[@]}" -DVOXPRM_SANITIZE=thread >/dev/null
  cmake --build "$tsan_build" -j "$jobs" --target "${targets[@]}"
  echo "sanitize: tsan build $((SECONDS - t0)) s" >&2
  t0=$SECONDS
  local t
  for t in "${targets[@]}"; do
    echo "sanitize: tsan $t" >&2
    (cd "$tsan_build/tests" && "./$t" --gtest_brief=1)
  done
  echo "sanitize: tsan tests $((SECONDS - t0)) s" >&2
}

for j in "${jobs_list[@]}"; do
  case $j in
    asan) run_asan ;;
    tsan) run_tsan ;;
    *) echo "sanitize: unknown job '$j' (expected asan or tsan)" >&2; exit 2 ;;
  esac
done
echo "sanitize: ${jobs_list[*]} clean" >&2
