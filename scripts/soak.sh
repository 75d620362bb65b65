#!/usr/bin/env bash
# Soak (optional, not in CI: about a quarter of an hour on 2 cores): builds bench/soak.cpp under
# ASan + UBSan at -O1 and runs many complete plans in one process (Easy and a synthetic wall,
# random sampler, planner, thread count and seed), reporting the resident set size as it goes.
# Fails on a crash or sanitizer report, a leak (LeakSanitizer at exit), an invalid path, or RSS
# growth after the warm-up beyond the bound (see bench/soak.cpp).
# Usage: scripts/soak.sh [voxprm_bench_soak options, default --plans 1000]
# Environment: VOXPRM_ASAN_BUILD (default build-asan: the ASan build of scripts/sanitize.sh, with
# the same options plus the benchmarks, so the two share their objects), VOXPRM_JOBS (default
# nproc), VOXPRM_SANITIZE_WERROR as in scripts/sanitize.sh.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${VOXPRM_ASAN_BUILD:-$here/build-asan}
jobs=${VOXPRM_JOBS:-$(nproc)}
args=("$@")
[ ${#args[@]} -gt 0 ] || args=(--plans 1000)

cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" -DCMAKE_CXX_FLAGS=-fno-sanitize-recover=undefined \
  -DVOXPRM_SANITIZE=address,undefined -DVOXPRM_BUILD_BENCH=ON -DVOXPRM_BUILD_PYTHON=OFF \
  "-DVOXPRM_WERROR=${VOXPRM_SANITIZE_WERROR:-OFF}" >/dev/null
cmake --build "$build" -j "$jobs" --target voxprm_bench_soak
# A 64 MB quarantine (ASan's default is 256 MB) so that RSS settles within the warm-up.
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:quarantine_size_mb=64"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$here/scripts/sanitizers/lsan.supp:print_suppressions=0"
"$build/bench/voxprm_bench_soak" "${args[@]}"
