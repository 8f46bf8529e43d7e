#!/usr/bin/env bash
# CAD reprojection on 1 and 2 ranks (`lamina project`, serial and under
# mpiexec) on the ONERA M6, meshed by gmsh and refined linearly so the new
# wall vertices are off the model. Prints one line per run: wall seconds,
# rounds, moves, the distance after, and PETSc's own time in DMPlex
# interpolation and distribution (from -log_view), where the distributed
# runs spend most of their time.
#
#   benchmarks/project_ranks.sh [H] [RUNS]     H: gmsh size (default 0.034: 600,688 tets)
#
# env: LAMINA_BENCH_BUILD_DIR (a Release build with bin/lamina, default
# <repo>/build), LAMINA_BENCH_DIR (files, default /tmp/lamina_project_ranks).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
build=${LAMINA_BENCH_BUILD_DIR:-$repo/build}
work=${LAMINA_BENCH_DIR:-/tmp/lamina_project_ranks}
h=${1:-0.034}
runs=${2:-3}
step=$repo/../shared/cases/onera-m6-sharp-te.stp
lamina=$build/bin/lamina
[ -x "$lamina" ] || { echo "no $lamina: build first (scripts/setup.sh)" >&2; exit 1; }
[ -f "$step" ] || { echo "no $step" >&2; exit 1; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
mkdir -p "$work" && cd "$work"
if [ ! -f "fine_$h.msh" ]; then
  gmsh -3 "$repo/tests/data/proj_m6.geo" -setstring cad "$step" -setnumber h "$h" -o "coarse_$h.msh" \
    -format msh41 > gmsh.log 2>&1
  gmsh "coarse_$h.msh" -refine -o "fine_$h.msh" -format msh41 >> gmsh.log 2>&1
fi
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "mesh: $("$lamina" info "fine_$h.msh" 2>/dev/null | sed -n 's/^elements: tets \([0-9]*\).*/\1 tets/p')"
petsc_time() { awk -v e="$1" '$1 == e { print $4; f = 1 } END { if (!f) print 0 }' log_view.txt; }
printf "%-6s %-4s %8s %7s %7s %12s %10s %10s\n" ranks run wall_s rounds moved after interp_s distrib_s
for ranks in 1 2; do
  for run in $(seq 1 "$runs"); do
    cmd=("$lamina" project "fine_$h.msh" --cad "$step" -o "out_$ranks.msh")
    [ "$ranks" -gt 1 ] && cmd=(mpiexec -n "$ranks" "${cmd[@]}")
    start=$(date +%s.%N)
    PETSC_OPTIONS="-log_view :log_view.txt" "${cmd[@]}" > out.txt 2>&1
    wall=$(echo "$(date +%s.%N) - $start" | bc)
    after=$(sed -n 's/.*largest distance to the model: before [^,]*, after \([^ ]*\).*/\1/p' out.txt | head -1)
    if [ "$ranks" -gt 1 ]; then
      rounds=$(sed -n 's/^rounds: \([0-9]*\),.*/\1/p' out.txt)
      moved=$(sed -n 's/^vertices moved \([0-9]*\) .*/\1/p' out.txt)
    else
      rounds=-
      moved=$(sed -n 's/^vertices: [0-9]* candidates, \([0-9]*\) moved.*/\1/p' out.txt)
    fi
    printf "%-6s %-4s %8.2f %7s %7s %12s %10s %10s\n" "$ranks" "$run" "$wall" "$rounds" "$moved" "$after" \
      "$(petsc_time DMPlexInterp)" "$(petsc_time DMPlexDistribute)"
  done
  "$lamina" check "out_$ranks.msh" > /dev/null || { echo "out_$ranks.msh is invalid" >&2; exit 1; }
done
