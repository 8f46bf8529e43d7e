#!/usr/bin/env bash
# The peer of layers_bench: gmsh 4.8's boundary-layer extrusion of the same
# sphere wall (benchmarks/cases/sphere_box.geo, built-in kernel,
# Extrude{Surface{..}; Layers{..}; Recombine;}) with the same heights, then
# gmsh's tet meshing of the rest of the box. Reports gmsh's times, whether the
# volume meshing succeeded, the element counts, validity (signed volumes) and
# the first-cell heights measured as layers_bench's report measures ours
# (per column: min over the incident wall faces of (Q - P) . n, over h0).
#
#   benchmarks/layers_peer.sh            # hs 0.012, 10 layers, h0 1e-4, growth 1.2
# env: LAMINA_BENCH_DIR (files, default /tmp), LAMINA_GMSH (/usr/bin/gmsh),
#      PEER_HS, PEER_LAYERS, PEER_H0, PEER_GROWTH.
# The M6 wing is not done: its walls are OpenCASCADE faces from the STEP, and
# gmsh 4.8's normal extrusion (Extrude without a vector) exists for built-in
# kernel entities only (see benchmarks/README.md, "Boundary layers").
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
geo=$repo/benchmarks/cases/sphere_box.geo
dir=${LAMINA_BENCH_DIR:-/tmp}
gmsh=${LAMINA_GMSH:-/usr/bin/gmsh}
hs=${PEER_HS:-0.012}
nl=${PEER_LAYERS:-10}
h0=${PEER_H0:-1e-4}
r=${PEER_GROWTH:-1.2}
set_args=(-setnumber hs "$hs" -setnumber nl "$nl" -setnumber h0 "$h0" -setnumber r "$r")

echo "machine: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "gmsh $($gmsh --version 2>&1 | tail -1): sphere R 0.5 in [-4,4]^3, hs $hs, $nl layers, h0 $h0, growth $r"

# "Done meshing 3D (Wall x, CPU y)" of a gmsh log, as "x y".
stage_times() { sed -n "s/.*Done meshing $2 (Wall \([0-9.e+-]*\)s, CPU \([0-9.e+-]*\)s).*/\1 \2/p" "$1" | tail -1; }

run() {  # run NAME PEER-MODE: gmsh -3 into $dir/lamina_peer_NAME.msh (ASCII), log beside it
  local out=$dir/lamina_peer_$1.msh log=$dir/lamina_peer_$1.log
  local t0 t1 rc=0
  t0=$(date +%s.%N)
  "$gmsh" -3 "$geo" "${set_args[@]}" -setnumber peer "$2" -o "$out" -format msh41 >"$log" 2>&1 || rc=$?
  t1=$(date +%s.%N)
  local errors
  errors=$(grep -c '^Error' "$log" || true)
  printf '%-28s exit %d, %s gmsh errors, total %.2f s wall; 2D (wall cpu): %s s; 3D (wall cpu): %s s\n' \
    "$1" "$rc" "$errors" "$(echo "$t1 - $t0" | bc)" "$(stage_times "$log" 2D)" "$(stage_times "$log" 3D)"
  return 0
}

echo "== gmsh runs"
run plain 0          # the tet mesh layers_bench starts from (no layers)
run layers_only 2    # the extrusion alone: 3D = the prism layers
run layers_volume 1  # extrusion + tet mesh of the rest

echo "== peer mesh (layers + volume): elements, validity, first-cell heights"
python3 - "$dir/lamina_peer_layers_volume.msh" "$h0" <<'EOF'
import math, sys

def read_msh41_ascii(path):
    nodes, elems = {}, {}
    with open(path) as f:
        it = iter(f.read().split('\n'))
    for line in it:
        if line == '$Nodes':
            nb = int(next(it).split()[0])
            for _ in range(nb):
                n = int(next(it).split()[3])
                tags = [int(next(it)) for _ in range(n)]
                for t in tags:
                    nodes[t] = tuple(map(float, next(it).split()[:3]))
        elif line == '$Elements':
            nb = int(next(it).split()[0])
            for _ in range(nb):
                _, _, etype, n = map(int, next(it).split())
                out = elems.setdefault(etype, [])
                for _ in range(n):
                    out.append([int(x) for x in next(it).split()[1:]])
    return nodes, elems

def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
def cross(a, b): return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
def vol(p, a, b, c): return dot(sub(a, p), cross(sub(b, p), sub(c, p))) / 6

path, h0 = sys.argv[1], float(sys.argv[2])
try:
    X, E = read_msh41_ascii(path)
except (OSError, StopIteration, ValueError) as e:
    print('cannot read', path, ':', e); sys.exit(1)
tets, prisms = E.get(4, []), E.get(6, [])
print(f'  {len(X)} nodes, {len(tets)} tets, {len(prisms)} prisms, {len(E.get(5, []))} hexes, {len(E.get(7, []))} pyramids')
bad_tets = sum(1 for t in tets if vol(*[X[v] for v in t]) <= 0)
def prism_ok(p):
    b, t = [X[v] for v in p[:3]], [X[v] for v in p[3:]]
    s = [vol(b[i], b[(i + 1) % 3], b[(i + 2) % 3], t[i]) for i in range(3)]
    s += [vol(t[i], t[(i + 2) % 3], t[(i + 1) % 3], b[i]) for i in range(3)]
    return all(x > 0 for x in s) or all(x < 0 for x in s)
bad_prisms = sum(1 for p in prisms if not prism_ok(p))
print(f'  validity: {bad_tets} tets with volume <= 0, {bad_prisms} prisms with inconsistent corner volumes')
# First layer: prisms whose bottom stands on the sphere (radius 0.5).
R = 0.5
on_wall = lambda v: abs(math.sqrt(dot(X[v], X[v])) - R) < 1e-9
col_top, col_normals = {}, {}
for p in prisms:
    if not all(on_wall(v) for v in p[:3]):
        continue
    b = [X[v] for v in p[:3]]
    n = cross(sub(b[1], b[0]), sub(b[2], b[0]))
    ln = math.sqrt(dot(n, n))
    n = (n[0] / ln, n[1] / ln, n[2] / ln)
    up = sub(X[p[3]], b[0])
    if dot(n, up) < 0: n = (-n[0], -n[1], -n[2])
    for i in range(3):
        col_top[p[i]] = p[i + 3]
        col_normals.setdefault(p[i], []).append(n)
ratios, ridges = [], []
for v, top in col_top.items():
    step = sub(X[top], X[v])
    ns = col_normals[v]
    h = min(dot(step, n) for n in ns)
    ratios.append(h / h0)
    if min(dot(a, b) for a in ns for b in ns) < math.cos(math.radians(30)):
        ridges.append(h / h0)
def summary(xs):
    return f'n {len(xs)} min {min(xs):.4f} mean {sum(xs) / len(xs):.4f} max {max(xs):.4f}' if xs else 'n 0'
print(f'  first layer: {len(col_top)} columns on the wall')
print(f'  first height / requested: {summary(ratios)}')
print(f'  same at ridges (incident faces > 30 deg apart): {summary(ridges)}')
EOF
