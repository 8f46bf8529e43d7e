#!/usr/bin/env bash
# Metric-based adaptation (`lamina adapt`) on the UGAWG benchmark cases of
# ../shared/cases/ugawg: the linear metric on the unit cube and the polar-1
# and polar-2 metrics on the cube-cylinder (new boundary points onto the
# STEP model), h0 = 0.001 as the benchmark sets it. Prints per run the wall
# seconds, passes, vertices and tets reached, the UGAWG measures (edges of
# metric length in [1/sqrt2, sqrt2], min/max length, mean-ratio min/mean,
# tets below 0.2) and vertices created per second.
#
#   benchmarks/adapt_ugawg.sh [RUNS] [PASSES]     (defaults 3, 30)
#
# env: LAMINA_BENCH_BUILD_DIR (a Release build with bin/lamina, default
# <repo>/build), LAMINA_BENCH_DIR (files, default /tmp/lamina_adapt_ugawg),
# LAMINA_BENCH_RANKS (run under mpiexec -n R, default 1),
# LAMINA_BENCH_ADAPT_ARGS (more options for lamina adapt, e.g. "--stage 1").
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${LAMINA_BENCH_BUILD_DIR:-$repo/build}
work=${LAMINA_BENCH_DIR:-/tmp/lamina_adapt_ugawg}
runs=${1:-3}
passes=${2:-30}
cases=$repo/../shared/cases/ugawg
lamina=$build/bin/lamina
[ -x "$lamina" ] || { echo "no $lamina: build first (scripts/setup.sh)" >&2; exit 1; }
[ -d "$cases" ] || { echo "no $cases" >&2; exit 1; }
ranks=${LAMINA_BENCH_RANKS:-1}
launch=()
if [ "$ranks" -gt 1 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  launch=(mpiexec -n "$ranks")
fi
mkdir -p "$work" && cd "$work"
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "ranks: $ranks; lamina adapt options: --passes $passes ${LAMINA_BENCH_ADAPT_ARGS:-}"
printf "%-8s %-3s %7s %6s %7s %7s %8s %9s %7s %8s %8s %6s %9s\n" \
  metric run wall_s passes verts tets in_range len_min len_max q_min q_mean "q<0.2" verts/s
row() {  # metric run wall report.json
  awk -v metric="$1" -v run="$2" -v wall="$3" '
    /"after": \{/ && !done { a = 1 }
    a && /"vertices"/ { gsub(/[^0-9.eE+-]/, "", $2); v = $2 }
    a && /"tets"/ { gsub(/[^0-9.eE+-]/, "", $2); t = $2 }
    a && /"edges_in_range"/ { gsub(/[^0-9.eE+-]/, "", $2); r = $2 }
    a && /"length_min"/ { gsub(/[^0-9.eE+-]/, "", $2); lmin = $2 }
    a && /"length_max"/ { gsub(/[^0-9.eE+-]/, "", $2); lmax = $2 }
    a && /"quality_min"/ { gsub(/[^0-9.eE+-]/, "", $2); qmin = $2 }
    a && /"quality_mean"/ { gsub(/[^0-9.eE+-]/, "", $2); qmean = $2 }
    a && /"quality_below_0.2"/ { gsub(/[^0-9.eE+-]/, "", $2); low = $2; a = 0; done = 1 }
    /"splits"/ { ++passes }
    END { printf "%-8s %-3s %7.2f %6d %7d %7d %7.2f%% %9.4f %7.3f %8.4f %8.4f %6d %9.0f\n",
                 metric, run, wall, passes, v, t, 100 * r, lmin, lmax, qmin, qmean, low, v / wall }' "$4"
}
for spec in "linear cube-linear-00.meshb" "polar-1 cube-cylinder.meshb" "polar-2 cube-cylinder.meshb"; do
  set -- $spec
  metric=$1 mesh=$cases/$2
  cad=()
  [ "$2" = cube-cylinder.meshb ] && cad=(--cad "$cases/cube-cylinder.step")
  for run in $(seq 1 "$runs"); do
    start=$(date +%s.%N)
    # shellcheck disable=SC2086  # LAMINA_BENCH_ADAPT_ARGS is a list of options
    "${launch[@]}" "$lamina" --quiet adapt "$mesh" --metric "$metric" "${cad[@]}" --passes "$passes" \
      -o "$metric.meshb" --report "$metric.json" ${LAMINA_BENCH_ADAPT_ARGS:-} > "$metric.out" 2>&1 \
      || { cat "$metric.out"; exit 1; }
    wall=$(echo "$(date +%s.%N) - $start" | bc)
    row "$metric" "$run" "$wall" "$metric.json"
  done
  "$lamina" check "$metric.meshb" | tail -1
done
