#!/usr/bin/env bash
# Soak (optional, not in CI: about a quarter of an hour on 2 cores): builds bench/soak.cpp under
# ASan + UBSan at -O1 and runs many complete plans in one process (Easy and a synthetic wall,
# random sampler, planner, thread count and seed), reporting the resident set size, the heap in
# use and the heap held as it goes, and their growth per 1000 plans after the warm-up.
# Fails on a crash or sanitizer report, a leak (LeakSanitizer at exit), an invalid path, RSS
# growth after the warm-up beyond the bound, or heap in use that keeps growing (see
# bench/soak.cpp).
# Usage: scripts/soak.sh [--release] [--heaptrack | --massif] [voxprm_bench_soak options, default
#        --plans 1000]
#   --release    no sanitizer: the Release build's soak (VOXPRM_BUILD, default build), so that
#                RSS and heap are the program's own, without ASan's quarantine and redzones
#   --heaptrack  --release under heaptrack; the profile is written to soak.heaptrack.<pid>.zst
#                in the build folder (read it with heaptrack_print or heaptrack --analyze)
#   --massif     --release under valgrind's massif (slow: use a short soak); the profile is
#                written to soak.massif.<pid> in the build folder, and a detailed snapshot (the
#                heap tree between two plans) to soak.massif.<pid>.plan<N> at each report (read
#                them with ms_print); the soak's own heap figures read n/a under valgrind
# Environment: VOXPRM_ASAN_BUILD (default build-asan: the ASan build of scripts/sanitize.sh, with
# the same options plus the benchmarks, so the two share their objects), VOXPRM_BUILD (default
# build, for --release: configured as Release when it is new, else it must be a Release or
# RelWithDebInfo build without sanitizers), VOXPRM_JOBS (default nproc), VOXPRM_SANITIZE_WERROR
# as in scripts/sanitize.sh. MALLOC_ARENA_MAX and other glibc tunables pass through to a
# --release run, ASAN_OPTIONS is added to the script's own.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=${VOXPRM_JOBS:-$(nproc)}
release=0
profiler=
while [ $# -gt 0 ]; do
  case $1 in
    --release) release=1 ;;
    --heaptrack | --massif)
      release=1
      profiler=${1#--}
      ;;
    *) break ;;
  esac
  shift
done
args=("$@")
[ ${#args[@]} -gt 0 ] || args=(--plans 1000)

if [ $release = 1 ]; then
  build=${VOXPRM_BUILD:-$here/build}
  if [ -f "$build/CMakeCache.txt" ]; then
    type=$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")
    sanitize=$(sed -n 's/^VOXPRM_SANITIZE:[A-Z]*=//p' "$build/CMakeCache.txt")
    if [[ $type != Release && $type != RelWithDebInfo ]] || [ -n "$sanitize" ]; then
      echo "soak: $build is a '$type' build${sanitize:+ with sanitizers $sanitize}; --release" \
        "needs a Release or RelWithDebInfo build without sanitizers (set VOXPRM_BUILD)" >&2
      exit 2
    fi
  else
    cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$build" -j "$jobs" --target voxprm_bench_soak
  soak=$build/bench/voxprm_bench_soak
  case $profiler in
    heaptrack) exec heaptrack -o "$build/soak.heaptrack.$$" "$soak" "${args[@]}" ;;
    massif)
      exec valgrind --tool=massif "--massif-out-file=$build/soak.massif.$$" "$soak" \
        --massif-snapshots "$build/soak.massif.$$.plan" "${args[@]}"
      ;;
    *) exec "$soak" "${args[@]}" ;;
  esac
fi

build=${VOXPRM_ASAN_BUILD:-$here/build-asan}
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" -DCMAKE_CXX_FLAGS=-fno-sanitize-recover=undefined \
  -DVOXPRM_SANITIZE=address,undefined -DVOXPRM_BUILD_BENCH=ON -DVOXPRM_BUILD_PYTHON=OFF \
  "-DVOXPRM_WERROR=${VOXPRM_SANITIZE_WERROR:-OFF}" >/dev/null
cmake --build "$build" -j "$jobs" --target voxprm_bench_soak
# A 64 MB quarantine (ASan's default is 256 MB) so that RSS settles within the warm-up. Options
# already in ASAN_OPTIONS come after these and win (atexit=1:print_stats=1 prints the allocator's
# figures at exit).
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:quarantine_size_mb=64${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$here/scripts/sanitizers/lsan.supp:print_suppressions=0"
"$build/bench/voxprm_bench_soak" "${args[@]}"
