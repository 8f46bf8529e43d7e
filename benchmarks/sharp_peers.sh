#!/usr/bin/env bash
# Peers of benchmarks/sharp_cases.sh on the same cases, meshes and heights
# (issue 5, sections 5 and 6): gmsh 4.8's boundary-layer extrusion
# (benchmarks/cases/gmsh_bl_peer.py: geo.extrudeBoundaryLayer of the same wall
# triangles, Recombine, then a tet mesh of the rest where the wall is closed)
# and Netgen 6.2's boundary layers (../shared/peers/netgen_bl.py --mode stack
# --dummy-segs 3, measured by benchmarks/cases/peer_measure.py). Prints a
# markdown table; JSON lines stay in the output dir. Never part of ctest.
#
#   benchmarks/sharp_peers.sh [case ...]        cases: cube step fins saddle m6 (default: all)
#
# Needs Debian's python3-gmsh and python3-netgen (run with /usr/bin/python3).
# Reuses LAMINA_SHARP_DIR/<case>.msh from sharp_cases.sh, or meshes it the
# same way. env: LAMINA_SHARP_DIR (default /tmp/lamina-sharp), LAMINA_M6_STEP,
# LAMINA_SHARP_LAYERS (20), LAMINA_SHARP_GROWTH (1.2), LAMINA_PEER_TIMEOUT (s, 600).
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
out=${LAMINA_SHARP_DIR:-/tmp/lamina-sharp}
m6_step=${LAMINA_M6_STEP:-$repo/../shared/cases/onera-m6-sharp-te.stp}
netgen_bl=${LAMINA_NETGEN_BL:-$repo/../shared/peers/netgen_bl.py}
layers=${LAMINA_SHARP_LAYERS:-20}
growth=${LAMINA_SHARP_GROWTH:-1.2}
tmo=${LAMINA_PEER_TIMEOUT:-600}
py=/usr/bin/python3
# The peers' Python modules (Debian packages): installed when missing and root.
if ! "$py" -c 'import gmsh, netgen' 2>/dev/null; then
  if [ "$(id -u)" = 0 ]; then
    echo "sharp_peers.sh: installing python3-gmsh python3-netgen" >&2
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-gmsh python3-netgen >/dev/null
  else
    echo "sharp_peers.sh: needs python3-gmsh and python3-netgen (apt-get install python3-gmsh python3-netgen)" >&2
    exit 1
  fi
fi
mkdir -p "$out"
out=$(cd "$out" && pwd)
# case -> "geo | gmsh args | wall tag | first height" (as sharp_cases.sh)
declare -A spec=(
  [cube]="bl_cube.geo||1|5e-4"
  [step]="bl_step.geo||1|4e-4"
  [fins]="bl_fins.geo||1|2.4e-4"
  [saddle]="bl_saddle.geo||1|6e-4"
  [m6]="bl_m6.geo|-setstring cad $m6_step|1|8e-5"
)
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(cube step fins saddle m6)
res=$out/peers.jsonl
: >"$res"
echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), load $(cut -d' ' -f1-3 /proc/loadavg), gmsh $(gmsh --version 2>&1 | tail -1), netgen $(dpkg-query -W -f '${Version}' python3-netgen 2>/dev/null), N=$layers, r=$growth"
for c in "${cases[@]}"; do
  IFS='|' read -r geo args wall h0 <<<"${spec[$c]}"
  msh="$out/$c.msh"
  if [ ! -s "$msh" ]; then
    # shellcheck disable=SC2086
    gmsh -3 "$repo/tests/data/$geo" $args -o "$msh" -format msh41 >"$out/$c.gmsh.log" 2>&1 ||
      { echo "{\"case\": \"$c\", \"peer\": \"all\", \"error\": \"gmsh failed\"}" >>"$res"; continue; }
  fi
  # gmsh extrusion (two runs: layers alone, layers + volume)
  set +e
  timeout "$tmo" "$py" "$repo/benchmarks/cases/gmsh_bl_peer.py" "$msh" "$out/$c.gmshbl" --wall "$wall" --h0 "$h0" \
    --layers "$layers" --growth "$growth" >"$out/$c.gmshbl.log" 2>&1
  rc=$?
  set -e
  grep '^RESULT ' "$out/$c.gmshbl.log" | sed "s/^RESULT {/{\"case\": \"$c\", \"peer\": \"gmsh\", /" >>"$res" || true
  [ $rc -eq 0 ] || echo "{\"case\": \"$c\", \"peer\": \"gmsh\", \"run\": \"-\", \"error\": \"exit $rc, see $out/$c.gmshbl.log\"}" >>"$res"
  # Netgen boundary layers
  set +e
  # (in $out: Netgen writes BndLayerDebug.log into the working directory)
  (cd "$out" && timeout "$tmo" "$py" "$netgen_bl" "$msh" "$out/$c.netgen2.msh" --mode stack --dummy-segs 3 \
    --layers "$layers" --h0 "$h0" --growth "$growth" --wall "$wall") >"$out/$c.netgen.log" 2>&1
  rc=$?
  set -e
  if [ $rc -eq 0 ] && grep -q '^RESULT ' "$out/$c.netgen.log"; then
    ins=$(grep '^RESULT ' "$out/$c.netgen.log" | sed 's/^RESULT //')
    set +e
    meas=$(timeout "$tmo" "$py" "$repo/benchmarks/cases/peer_measure.py" "$out/$c.netgen2.msh" "$msh" --wall "$wall" \
      --h0 "$h0" --layers "$layers" 2>"$out/$c.netgen.measure.log" | sed -n 's/^RESULT //p')
    set -e
    "$py" -c 'import json,sys; a=json.loads(sys.argv[1]); b=json.loads(sys.argv[2] or "{}"); b.update({"case": sys.argv[3], "peer": "netgen", "run": "stack", "error": None if b.get("prisms") is not None else "measure failed", "seconds": a["t_insert"], "insert": a}); b["prisms_per_second"] = b.get("prisms", 0) / a["t_insert"] if a["t_insert"] > 0 else 0; print(json.dumps(b))' \
      "$ins" "$meas" "$c" >>"$res"
  else
    why=$(grep -v '^RESULT' "$out/$c.netgen.log" | tail -1 | tr -d '"\\' | cut -c1-160)
    [ $rc -gt 128 ] && why="CRASHED (signal $((rc - 128))): $why"
    [ $rc -eq 124 ] && why="timeout ${tmo}s"
    echo "{\"case\": \"$c\", \"peer\": \"netgen\", \"run\": \"stack\", \"error\": \"exit $rc: $why\"}" >>"$res"
  fi
done
"$py" - "$res" <<'PYEOF'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
def d3(d):
    return "-" if not d else f"{d['min']:.3g} / {d['q5']:.3g} / {d['median']:.3g}"
def sk(d):
    return "-" if not d else f"{d['median']:.1f} / {d['q95']:.1f} / {d['max']:.1f}"
print()
print("| case | peer | run | result | wall faces | coverage: full % / mean layers | first height / requested: ridges + corners (min / 5 % / median) | first height: smooth (min / median) | skew smooth (median / 95 % / max) | skew ridges + corners (median / 95 % / max) | prisms | tets | invalid: tets / prisms (corner tets, Jacobian) | time s (CPU s) | prisms per s |")
print("| --- | --- | --- | --- | ---: | --- | --- | --- | --- | --- | ---: | ---: | --- | ---: | ---: |")
for r in rows:
    if r.get("prisms") is None:
        print(f"| {r['case']} | {r['peer']} | {r.get('run', '-')} | {r.get('error')} | | | | | | | | | | | |")
        continue
    ok = "ok" if not r.get("error") else r["error"][:80]
    fs = r.get("first_smooth")
    fs = "-" if not fs else f"{fs['min']:.3g} / {fs['median']:.3g}"
    t = f"{r['seconds']:.3f}" + (f" ({r['cpu_seconds']:.3f})" if "cpu_seconds" in r else "")
    rate = r.get("prisms_per_cpu_second", r.get("prisms_per_second", 0))
    print(f"| {r['case']} | {r['peer']} | {r['run']} | {ok} | {r['wall_faces']} | {100 * r['full_faces_fraction']:.1f} % / {r['mean_layers']:.1f} "
          f"| {d3(r['first_ridge'])} | {fs} | {sk(r['skew_smooth'])} | {sk(r['skew_ridge'])} | {r['prisms']} | {r['tets']} "
          f"| {r['bad_tets']} / {r['bad_prisms']}, {r.get('prisms_nonpositive_jacobian', '-')} | {t} | {rate / 1e3:.0f}k |")
PYEOF
echo
echo "results: $res; meshes: $out/<case>.gmshbl.{layers,volume}.msh, $out/<case>.netgen2.msh"
