#!/usr/bin/env bash
# Layers between walls that face each other across a gap narrower than the
# two stacks: meshes tests/data/bl_channel.geo and bl_annulus.geo with gmsh
# and runs `lamina layers` (20 layers, growth 1.2, first height 1e-3 and
# 5e-4: 0.19 and 0.09 thick against gaps of 0.1) with the gap fitting off
# (--gap-fraction 0: the stacks meet) and at 0.25, 0.3 (the default) and 0.4,
# printing one markdown row per run: coverage, stops, what the fitting did,
# the volume outside the layers, time, and `lamina check` of the output.
# Never part of ctest; see benchmarks/README.md.
#
# env: LAMINA_BENCH_BUILD_DIR (default <repo>/build-bench, Release),
# LAMINA_GAP_DIR (meshes and outputs, default /tmp/lamina-gaps).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${LAMINA_BENCH_BUILD_DIR:-$repo/build-bench}
out=${LAMINA_GAP_DIR:-/tmp/lamina-gaps}
mkdir -p "$out"
cmake -S "$repo" -B "$build" -DCMAKE_BUILD_TYPE=Release -DLAMINA_BUILD_TESTS=OFF \
  -DLAMINA_BUILD_BENCHMARKS=ON >"$out/configure.log" 2>&1 || { cat "$out/configure.log" >&2; exit 1; }
cmake --build "$build" --target lamina_cli -j2 >"$out/build.log" 2>&1 || { tail -50 "$out/build.log" >&2; exit 1; }
lamina=$build/bin/lamina

echo "| case | first height | gap fraction | full layers | mean layers | stops | fitted columns (min growth, min thickness / requested) | volume tets: min dihedral, min mean ratio | wall s (run) | check |"
echo "| --- | ---: | ---: | ---: | ---: | --- | --- | --- | ---: | --- |"
for c in channel annulus; do
  gmsh -3 "$repo/tests/data/bl_$c.geo" -o "$out/$c.msh" -format msh41 >"$out/$c.gmsh.log" 2>&1
  for h0 in 1e-3 5e-4; do
    for f in 0 0.25 0.3 0.4; do
      o="$out/$c.$h0.$f"
      start=$(date +%s.%N)
      "$lamina" --quiet layers "$out/$c.msh" --wall 1 --slide 2 --layers 20 --first-height "$h0" --gap-fraction "$f" \
        -o "$o.msh" --report "$o.json" >"$o.log" 2>&1 || true
      end=$(date +%s.%N)
      chk=$("$lamina" --quiet check "$o.msh" >/dev/null 2>&1 && echo valid || echo INVALID)
      python3 - "$o.json" "$c" "$h0" "$f" "$start" "$end" "$chk" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
cov = r["coverage"]["1"]
stops = ", ".join(f"{k} {v}" for k, v in r["column_stops"].items()) or "-"
g = r["gap_fit"]
fit = f'{g["columns"]} ({g["min_growth"]:.3f}, {g["min_thickness_over_requested"]:.3f})' if g["columns"] else "-"
vd, vm = r["volume_tet_min_dihedral_deg"]["min"], r["volume_tet_mean_ratio"]["min"]
print(f"| {sys.argv[2]} | {sys.argv[3]} | {sys.argv[4]} | {100 * cov['full_fraction']:.1f} % | {cov['mean_layers']:.2f} | "
      f"{stops} | {fit} | {vd:.2f} deg, {vm:.3f} | {float(sys.argv[6]) - float(sys.argv[5]):.2f} | {sys.argv[7]} |")
PY
    done
  done
done
