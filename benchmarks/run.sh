#!/usr/bin/env bash
# Builds the benchmarks in Release and runs them (never part of ctest).
#
#   benchmarks/run.sh [google-benchmark flags...]     e.g. --benchmark_filter=Read
#
# env: LAMINA_BENCH_BUILD_DIR (default <repo>/build-bench), LAMINA_BENCH_N
# (box size, default 56 = 1,053,696 tets), LAMINA_BENCH_DIR (files, /tmp),
# LAMINA_BENCH_JOBS (build -j, default 2), LAMINA_BENCH_TARGETS (default: every
# benchmarks/*_bench.cpp, e.g. "mesh_bench io_bench").
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${LAMINA_BENCH_BUILD_DIR:-$repo/build-bench}
jobs=${LAMINA_BENCH_JOBS:-2}

cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLAMINA_BUILD_TESTS=OFF \
  -DLAMINA_BUILD_BENCHMARKS=ON >"$build.configure.log" 2>&1 || { cat "$build.configure.log" >&2; exit 1; }
targets=${LAMINA_BENCH_TARGETS:-$(for f in "$repo"/benchmarks/*_bench.cpp; do basename "$f" .cpp; done)}
# shellcheck disable=SC2086
cmake --build "$build" --target $targets -j"$jobs" >"$build.build.log" 2>&1 || { tail -50 "$build.build.log" >&2; exit 1; }

echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores available"
echo "mesh:    box n=${LAMINA_BENCH_N:-56} ($((6 * ${LAMINA_BENCH_N:-56} ** 3)) tets), Release build"
for t in $targets; do
  echo "== $t"
  "$build/benchmarks/$t" --benchmark_counters_tabular=true "$@"
done
