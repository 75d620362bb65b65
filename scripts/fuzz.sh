#!/usr/bin/env bash
# libFuzzer job: builds the fuzz/ targets with clang (-fsanitize=fuzzer,address,undefined; the
# library layers with fuzzer-no-link so their code is coverage-guided too), then runs each target
# from its checked-in seeds (fuzz/corpus/<target>/) for a fixed number of inputs with a fixed
# seed, so that CI runs nearly the same inputs every time (a new finding shows up with the change
# that causes it rather than at random in a later run; coverage feedback from the threaded code
# still varies a little: two runs kept 293 and 299 cfg_parse inputs). Fails on any crash, sanitizer report, oracle
# mismatch (the targets abort), leak, timeout or out-of-memory.
# Usage: scripts/fuzz.sh [target]...   (default: all of cfg_parse mesh_voxelize edt_oracle nn_oracle
#        roadmap_read path_read queries_read sensor_ply sensor_pcd sensor_kitti sensor_tum
#        sensor_octomap)
# Environment: VOXPRM_FUZZ_BUILD (default build-fuzz), VOXPRM_FUZZ_SEED (default 1),
# VOXPRM_FUZZ_SECONDS (set: run each target for that long instead, with a random seed - for
# exploring, not CI), VOXPRM_JOBS (build parallelism, default nproc).
# New inputs found go to <build>/corpus/<target>/, crashes to <build>/artifacts/; the checked-in
# seeds are only read. To keep a finding as a seed: copy it into fuzz/corpus/<target>/.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${VOXPRM_FUZZ_BUILD:-$here/build-fuzz}
seconds=${VOXPRM_FUZZ_SECONDS:-}
seed=${VOXPRM_FUZZ_SEED:-1}
# Inputs per target in CI: about 20-30 s of CPU each on this 2-core machine (its wall time when
# the machine is otherwise idle); the sensor readers' about 8-10 s each, so that CI stays within
# its time.
declare -A runs_of=([cfg_parse]=100000 [mesh_voxelize]=800 [edt_oracle]=10000 [nn_oracle]=50000
  [roadmap_read]=170000 [path_read]=330000 [queries_read]=200000
  [sensor_ply]=140000 [sensor_pcd]=105000 [sensor_kitti]=135000 [sensor_tum]=160000
  [sensor_octomap]=70000)
# Longest input per target: 4096 bytes, but a version-3 roadmap with landmarks (the smallest a
# build writes is 4.6 KB) needs more.
declare -A max_len_of=([roadmap_read]=6144)
jobs=${VOXPRM_JOBS:-$(nproc)}
targets=("$@")
[ ${#targets[@]} -gt 0 ] ||
  targets=(cfg_parse mesh_voxelize edt_oracle nn_oracle roadmap_read path_read queries_read
    sensor_ply sensor_pcd sensor_kitti sensor_tum sensor_octomap)

command -v clang++ >/dev/null || { echo "fuzz: clang++ not found (scripts/setup.sh installs it)" >&2; exit 2; }
t0=$SECONDS
# -O1 -g1: fast enough for many executions per second, file:line in reports. Only the layers the
# targets use are built (no tests, benchmarks, CLI, Python module).
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
  -DCMAKE_CXX_FLAGS=-fno-sanitize-recover=undefined \
  -DVOXPRM_SANITIZE=address,undefined,fuzzer-no-link -DVOXPRM_BUILD_FUZZ=ON \
  -DVOXPRM_BUILD_TESTS=OFF -DVOXPRM_BUILD_BENCH=OFF -DVOXPRM_BUILD_PYTHON=OFF \
  -DVOXPRM_WITH_OMPL=OFF -DVOXPRM_WITH_VIEWER=OFF -DVOXPRM_WERROR=OFF >/dev/null
cmake --build "$build" -j "$jobs" --target "${targets[@]/#/voxprm_fuzz_}"
echo "fuzz: build $((SECONDS - t0)) s" >&2

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# Leaks inside assimp itself are suppressed (scripts/sanitizers/lsan.supp says why).
export LSAN_OPTIONS="suppressions=$here/scripts/sanitizers/lsan.supp:print_suppressions=0"
status=0
for t in "${targets[@]}"; do
  seeds=$here/fuzz/corpus/$t
  [ -d "$seeds" ] || { echo "fuzz: no seeds in $seeds" >&2; exit 2; }
  mkdir -p "$build/corpus/$t" "$build/artifacts"
  log=$build/fuzz-$t.log
  t1=$SECONDS
  # The first corpus folder receives new inputs; the seeds folder is only read. -timeout: one
  # input taking over 10 s is reported as a hang; -rss_limit_mb: as a memory blow-up.
  if [ -n "$seconds" ]; then
    budget=(-max_total_time="$seconds")
  else
    # A fresh corpus folder, so that the same seed sees the same inputs; the time cap only
    # guards a machine far slower than this one.
    rm -rf "$build/corpus/$t" && mkdir -p "$build/corpus/$t"
    budget=(-seed="$seed" -runs="${runs_of[$t]:-10000}" -max_total_time=600)
  fi
  if "$build/fuzz/voxprm_fuzz_$t" "$build/corpus/$t" "$seeds" "${budget[@]}" \
    -timeout=10 -rss_limit_mb=2048 -max_len="${max_len_of[$t]:-4096}" -print_final_stats=1 \
    -artifact_prefix="$build/artifacts/$t-" >"$log" 2>&1; then
    runs=$(grep -Eo 'stat::number_of_executed_units: *[0-9]+' "$log" | grep -Eo '[0-9]+$' || echo "?")
    echo "fuzz: $t ok: $runs inputs in $((SECONDS - t1)) s, corpus $(ls "$build/corpus/$t" | wc -l) files" >&2
  else
    echo "fuzz: $t FAILED (log $log, input in $build/artifacts/):" >&2
    grep -E -A30 'ERROR:|==ERROR|runtime error|mismatch|deadly signal|abort' "$log" | head -60 >&2 || tail -40 "$log" >&2
    status=1
  fi
done
exit $status
