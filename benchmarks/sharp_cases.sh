#!/usr/bin/env bash
# Layer strategies side by side on sharp geometry (issue 5, sections 5 and 6):
# meshes each case of tests/data/bl_*.geo (and the ONERA M6 of
# ../shared/cases) with gmsh, runs sharp_cases_bench (N = 20 layers, growth
# 1.2) on it in each mode (mono: mono-normal with normal smoothing, merged:
# merged normals, multi: merge + multi-normals when the build has them), one
# run at a time, and prints markdown tables (benchmarks/cases/sharp_table.py):
# the measures per case and mode, the same by column class, and the targets
# of issue 5 as pass / fail. The JSON reports stay in the output dir. Never
# part of ctest. See benchmarks/README.md, "Sharp geometry"; the peers on the
# same meshes are benchmarks/sharp_peers.sh.
#
#   benchmarks/sharp_cases.sh [case ...]        cases: cube step fins saddle m6 (default: all)
#
# env: LAMINA_BENCH_BUILD_DIR (default <repo>/build-bench, Release),
# LAMINA_SHARP_DIR (meshes and reports, default /tmp/lamina-sharp),
# LAMINA_BENCH_JOBS (build -j, default 2), LAMINA_M6_STEP (the STEP file),
# LAMINA_SHARP_LAYERS (default 20), LAMINA_SHARP_GROWTH (default 1.2),
# LAMINA_SHARP_MODES (default "mono merged multi"). A mode the build lacks
# (bench exit 4) is shown as "not available in this build", not a failure.
#
# First heights: h0 = wall mesh size / 500, so the 20 layers (total
# h0 (1.2^20 - 1) / 0.2 = 187 h0) are 0.37 of the wall size on every case.
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${LAMINA_BENCH_BUILD_DIR:-$repo/build-bench}
out=${LAMINA_SHARP_DIR:-/tmp/lamina-sharp}
jobs=${LAMINA_BENCH_JOBS:-2}
m6_step=${LAMINA_M6_STEP:-$repo/../shared/cases/onera-m6-sharp-te.stp}
layers=${LAMINA_SHARP_LAYERS:-20}
growth=${LAMINA_SHARP_GROWTH:-1.2}
modes=${LAMINA_SHARP_MODES:-mono merged multi}
mkdir -p "$out"

cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLAMINA_BUILD_TESTS=OFF \
  -DLAMINA_BUILD_BENCHMARKS=ON >"$out/configure.log" 2>&1 || { cat "$out/configure.log" >&2; exit 1; }
cmake --build "$build" --target sharp_cases_bench -j"$jobs" >"$out/build.log" 2>&1 || { tail -50 "$out/build.log" >&2; exit 1; }

# case -> "geo | gmsh args | wall tags | slide tags | first height"
declare -A spec=(
  [cube]="bl_cube.geo||1||5e-4"
  [step]="bl_step.geo||1|3|4e-4"
  [fins]="bl_fins.geo||1||2.4e-4"
  [saddle]="bl_saddle.geo||1||6e-4"
  [m6]="bl_m6.geo|-setstring cad $m6_step|1|3|8e-5"
)
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(cube step fins saddle m6)

echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), load $(cut -d' ' -f1-3 /proc/loadavg), gmsh $(gmsh --version 2>&1 | tail -1), N=$layers, r=$growth, modes: $modes"
echo
: >"$out/summary_lines.tsv"
for c in "${cases[@]}"; do
  IFS='|' read -r geo args wall slide h0 <<<"${spec[$c]}"
  msh="$out/$c.msh"
  # shellcheck disable=SC2086
  if ! gmsh -3 "$repo/tests/data/$geo" $args -o "$msh" -format msh41 >"$out/$c.gmsh.log" 2>&1; then
    for m in $modes; do echo "gmsh failed, see $out/$c.gmsh.log" >"$out/$c.$m.note"; done
    continue
  fi
  for m in $modes; do
    rm -f "$out/$c.$m.summary.json" "$out/$c.$m.note"
    set +e
    line=$("$build/benchmarks/sharp_cases_bench" --case "$c" --mode "$m" --mesh "$msh" --wall "$wall" \
      ${slide:+--slide "$slide"} --layers "$layers" --growth "$growth" --first-height "$h0" --out "$out" \
      2>"$out/$c.$m.bench.log")
    rc=$?
    set -e
    case $rc in
      0) ;;
      4) echo "not available in this build" >"$out/$c.$m.note" ;;
      3) echo "THREW: ${line#*THREW: }" >"$out/$c.$m.note" ;;
      *) if [ $rc -gt 128 ]; then echo "CRASHED (signal $((rc - 128))), input $msh" >"$out/$c.$m.note"
         else echo "exit $rc, see $out/$c.$m.bench.log" >"$out/$c.$m.note"; fi ;;
    esac
    echo "$line" >>"$out/summary_lines.tsv"
  done
done
python3 "$repo/benchmarks/cases/sharp_table.py" "$out" "${cases[*]}" "$modes"
echo
echo "reports: $out/<case>.<mode>.{features,layers,by_feature,summary}.json"
