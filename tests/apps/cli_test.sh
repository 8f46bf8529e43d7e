#!/usr/bin/env bash
# CLI tests for build/bin/lamina: exit codes and output, one case per run.
# usage: cli_test.sh CASE LAMINA WORK_DIR [SOURCE_DIR]
# MPI cases use $MPIEXEC (default mpiexec) with --oversubscribe -n 2.
set -uo pipefail
case_name=$1 lamina=$2 work=$3 src=${4:-}
mpiexec=${MPIEXEC:-mpiexec}
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1
failures=0

fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# expect_exit CODE OUTFILE CMD...: runs CMD (stdout+stderr to OUTFILE), checks its exit code.
expect_exit() {
  local want=$1 out=$2; shift 2
  "$@" > "$out" 2>&1
  local got=$?
  if [ "$got" -ne "$want" ]; then
    fail "'$*' exited $got, expected $want; output:"
    head -20 "$out"
  fi
}
# expect_grep PATTERN FILE: FILE has a line matching the extended regex.
expect_grep() {
  grep -Eq -- "$1" "$2" || { fail "no line matching '$1' in $2:"; head -20 "$2"; }
}
expect_no_grep() {
  ! grep -Eq -- "$1" "$2" || fail "unexpected line matching '$1' in $2"
}
# The "counts" ... "validity" part of info --json (everything but file/ranks).
json_body() { awk '/"counts"/ { p = 1 } p { print } p && /"validity"/ { exit }' "$1"; }
# Counts, tags and bounding box of info --json (no quality).
json_counts() { awk '/"counts"/ { p = 1 } p && /"validity"/ { exit } p { print }' "$1"; }
mpirun2() { "$mpiexec" --oversubscribe -n 2 "$@"; }

# The first triangle of a .mesh file is dropped (count decremented): the
# boundary is open.
# A `demo cycle -o DIR --cycles 2 --layers 3` run printed to OUT: both
# cycles' files, a valid last mesh, the layers back, and the transferred
# field closer to the next solve in the second cycle.
check_cycle_run() {  # DIR OUT
  for k in 1 2; do
    test -s "$1/cycle_$k.msh" || fail "$1/cycle_$k.msh not written"
    test -s "$1/cycle_$k.solb" || fail "$1/cycle_$k.solb not written"
  done
  expect_exit 0 "$1-check.out" "$lamina" check "$1/cycle_2.msh"
  expect_grep "^$1/cycle_2.msh: valid" "$1-check.out"
  expect_grep '^layers: 3 requested, valid yes, tag 7: (9[5-9]|100)(\.[0-9]*)? % full' "$2"
  awk '/largest difference/ { d[++n] = $NF } END { exit !(n == 2 && d[2] < d[1]) }' "$2" \
    || fail "the transfer error did not drop: $(grep 'largest difference' "$2" | tr '\n' ' ')"
}

drop_first_triangle() {
  awk 'state == 2 { state = 3; next }
       state == 1 { print $1 - 1; state = 2; next }
       /^ *Triangles *$/ && state == 0 { state = 1 }
       { print }' "$1" > "$2"
}
# The first triangle of a .mesh file gets two vertices swapped (inward, as
# gmsh may write it).
flip_first_triangle() {
  awk 'state == 2 { t = $1; $1 = $2; $2 = t; state = 3 }
       state == 1 { state = 2 }
       /^ *Triangles *$/ && state == 0 { state = 1 }
       { print }' "$1" > "$2"
}
# A tet of the first Tetrahedra block of a .mesh file gets two vertices swapped.
invert_first_tet() {
  awk 'state == 2 { t = $1; $1 = $2; $2 = t; state = 3 }
       state == 1 { state = 2 }
       /^ *Tetrahedra *$/ && state == 0 { state = 1 }
       { print }' "$1" > "$2"
}

case $case_name in
help)
  expect_exit 0 top.out "$lamina" --help
  expect_grep '^usage: lamina' top.out
  for cmd in info check convert generate demo; do
    expect_exit 0 "$cmd.out" "$lamina" "$cmd" --help
    expect_grep "^usage: lamina $cmd" "$cmd.out"
  done
  expect_exit 0 gen-box.out "$lamina" generate box --help
  expect_grep '^usage: lamina generate box' gen-box.out
  expect_exit 2 none.out "$lamina"
  expect_grep '^usage: lamina' none.out
  ;;
check_box)
  expect_exit 0 gen.out "$lamina" generate box --n 3 -o box.msh
  test -s box.msh || fail "box.msh not written"
  expect_exit 0 check.out "$lamina" check box.msh
  expect_grep '^box.msh: valid \(64 vertices, 162 tets, 108 boundary triangles\)' check.out
  expect_exit 0 gen2.out "$lamina" generate box --n 2 --lower -1,-2,-3 --upper 1,2,3 -o box.meshb
  expect_exit 0 info.out "$lamina" info box.meshb
  expect_grep '^bounding box: \[-1, 1\] x \[-2, 2\] x \[-3, 3\]' info.out
  expect_grep '^validity: valid' info.out
  expect_exit 0 sphere.out "$lamina" generate sphere --n 8 -o sphere.mesh
  expect_exit 0 check-sphere.out "$lamina" check sphere.mesh
  expect_grep 'valid' check-sphere.out
  ;;
check_corrupt)
  expect_exit 0 gen.out "$lamina" generate box --n 3 -o box.msh
  size=$(stat -c %s box.msh)
  head -c $((size / 2)) box.msh > truncated.msh
  expect_exit 2 trunc.out "$lamina" check truncated.msh
  expect_grep 'truncated\.msh' trunc.out
  expect_exit 2 missing.out "$lamina" check does-not-exist.msh
  expect_grep 'does-not-exist\.msh' missing.out
  printf 'not a mesh at all\n' > garbage.meshb
  expect_exit 2 garbage.out "$lamina" check garbage.meshb
  expect_grep 'garbage\.meshb' garbage.out
  # A file that parses but holds an inverted tet: invalid, exit 1, named.
  expect_exit 0 gen2.out "$lamina" generate box --n 2 -o box.mesh
  invert_first_tet box.mesh inverted.mesh
  cmp -s box.mesh inverted.mesh && fail "inverted.mesh equals box.mesh (awk found no Tetrahedra)"
  expect_exit 1 inverted.out "$lamina" check inverted.mesh
  expect_grep '^inverted.mesh: INVALID' inverted.out
  expect_exit 0 info-inv.out "$lamina" info inverted.mesh
  expect_grep '^validity: INVALID' info-inv.out
  ;;
bad_options)
  n=0
  while IFS= read -r line; do
    n=$((n + 1))
    # shellcheck disable=SC2086
    expect_exit 2 "bad$n.out" "$lamina" $line
    lines=$(wc -l < "bad$n.out")
    [ "$lines" -eq 1 ] || fail "'lamina $line' printed $lines lines, expected a one-line message"
    expect_grep '^lamina' "bad$n.out"
  done <<'EOF'
frobnicate
--frobnicate
info
info a.msh b.msh
info --bogus a.msh
check
generate
generate cube -o x.msh
generate box -o x.msh
generate box --n 0 -o x.msh
generate box --n -3 -o x.msh
generate box --n nan -o x.msh
generate box --n 3.5 -o x.msh
generate box --n 99999999999999 -o x.msh
generate box --n 2
generate box --n 2 -o
generate box --n 2 --lower 0,0 -o x.msh
generate box --n 2 --lower 0,0,0,0 -o x.msh
generate box --n 2 --lower a,b,c -o x.msh
generate box --n 2 --lower nan,0,0 -o x.msh
generate box --n 2 --lower 1,1,1 --upper 0,0,0 -o x.msh
generate box --n 2 --n 3 -o x.msh
generate sphere --radius -1 -o x.msh
generate sphere --radius 3 --half-width 2 -o x.msh
generate sphere --radius inf -o x.msh
convert a.msh
convert a.msh b.mesh --binary
demo
demo -o out --n 1
EOF
  expect_grep "unknown option '--bogus'" bad5.out
  expect_grep "out of range" bad10.out
  expect_grep "needs a value" bad16.out
  test -e x.msh && fail "a failed command wrote x.msh"
  ;;
convert_roundtrip)
  expect_exit 0 gen.out "$lamina" generate sphere --n 8 -o a.msh
  expect_exit 0 c1.out "$lamina" convert a.msh b.meshb
  expect_exit 0 c2.out "$lamina" convert b.meshb c.msh --binary
  expect_exit 0 c3.out "$lamina" convert c.msh d.mesh
  expect_exit 0 c4.out "$lamina" convert d.mesh e.vtu
  expect_grep '<VTKFile' e.vtu
  expect_grep 'mean_ratio' e.vtu
  expect_exit 0 ia.out "$lamina" info --json a.msh
  expect_exit 0 id.out "$lamina" info --json d.mesh
  expect_grep '"simplex_tets": [1-9]' ia.out
  # info --json is valid JSON with the counts a reader expects.
  "$lamina" --quiet info --json a.msh > a.json 2> /dev/null
  python3 -c 'import json, sys
d = json.load(open(sys.argv[1]))
c = d["counts"]
assert c["simplex_tets"] > 0 and c["triangles"] > 0, c
assert sum(s["triangles"] for s in d["surfaces"]) == c["simplex_triangles"], d["surfaces"]
assert d["validity"]["valid"] is True
assert d["quality"]["all"]["tets"] == c["simplex_tets"]' a.json || fail "info --json is not the expected JSON"
  expect_grep '"name": "sphere"' ia.out
  expect_exit 0 ic.out "$lamina" info --json c.msh
  # Medit files carry no tag names: compare all but the names.
  json_body ia.out | grep -v '"name"' > a.body
  json_body id.out | grep -v '"name"' > d.body
  test -s a.body || fail "info --json printed no counts"
  cmp -s a.body d.body || { fail "info differs after msh->meshb->msh->mesh"; diff a.body d.body | head; }
  # MSH -> binary MSH keeps everything, names included.
  expect_exit 0 c5.out "$lamina" convert a.msh f.msh --binary
  expect_exit 0 if.out "$lamina" info --json f.msh
  json_body ia.out > a.full
  json_body if.out > f.full
  cmp -s a.full f.full || { fail "info differs after msh->binary msh"; diff a.full f.full | head; }
  ;;
convert_h5)
  expect_exit 0 gen.out "$lamina" generate box --n 3 -o a.msh
  expect_exit 0 c1.out "$lamina" convert a.msh b.h5
  test -s b.h5 || fail "b.h5 not written"
  expect_exit 0 c2.out "$lamina" convert b.h5 c.msh
  expect_exit 0 ia.out "$lamina" info --json a.msh
  expect_exit 0 ic.out "$lamina" info --json c.msh
  json_body ia.out | grep -E '"(vertices|tets|triangles|tag|count)"' > a.body
  json_body ic.out | grep -E '"(vertices|tets|triangles|tag|count)"' > c.body
  test -s a.body || fail "info --json printed no counts"
  cmp -s a.body c.body || { fail "counts differ after msh->h5->msh"; diff a.body c.body | head; }
  expect_no_grep 'DMPlex cells are tets' c1.out
  # Hybrid layers into the DMPlex: written as their tets, and said so.
  expect_exit 0 gs.out "$lamina" generate sphere --n 6 -o s.msh
  expect_exit 0 ls.out "$lamina" layers s.msh --wall sphere --layers 2 --first-height 1e-3 --hybrid -o l.msh
  expect_exit 0 c3.out "$lamina" convert l.msh l.h5
  expect_grep 'l.h5: DMPlex cells are tets: its [1-9][0-9]* prisms, pyramids and hexahedra are written as their tets' c3.out
  ;;
gmsh)
  gmsh=${GMSH:-gmsh}
  "$gmsh" -3 "$src/sphere_in_cube.geo" -o g.msh -format msh41 > gmsh.log 2>&1 || { fail "gmsh failed"; tail gmsh.log; }
  expect_exit 0 check.out "$lamina" check g.msh
  expect_grep '^g.msh: valid' check.out
  expect_exit 0 info.out "$lamina" info g.msh
  expect_grep 'fluid' info.out
  expect_grep 'boundary' info.out
  # Hybrid elements: 3 layers of prisms over the bottom triangles, quads on the sides.
  "$gmsh" -3 "$src/prism_slab.geo" -o p.msh -format msh41 > gmsh-p.log 2>&1 || { fail "gmsh failed"; tail gmsh-p.log; }
  expect_exit 0 info-p.out "$lamina" info p.msh
  prisms=$(sed -n 's/^elements: .*prisms \([0-9]*\),.*/\1/p' info-p.out)
  quads=$(sed -n 's/^elements: .*quads \([0-9]*\),.*/\1/p' info-p.out)
  bottom=$(sed -n 's/^  1 bottom: \([0-9]*\)$/\1/p' info-p.out)
  [ -n "$prisms" ] && [ "$prisms" -gt 0 ] || fail "no prisms reported: '$prisms'"
  [ -n "$quads" ] && [ "$quads" -gt 0 ] || fail "no quads reported: '$quads'"
  [ -n "$bottom" ] && [ "$prisms" = $((3 * bottom)) ] || fail "prisms $prisms != 3 x bottom triangles $bottom"
  expect_grep "^simplices: $((3 * prisms)) tets" info-p.out
  ;;
mpi)
  expect_exit 0 gen.out "$lamina" generate sphere --n 8 -o s.msh
  expect_exit 0 serial.out "$lamina" info --json s.msh
  expect_exit 0 mpi.out mpirun2 "$lamina" info --json s.msh
  expect_grep '"ranks": 2' mpi.out
  expect_grep '"valid": true' mpi.out
  # Counts, tags and bounding box agree with the serial run.
  json_counts serial.out > serial.body
  json_counts mpi.out > mpi.body
  test -s serial.body || fail "serial info printed no counts"
  cmp -s serial.body mpi.body || { fail "mpi info counts differ from serial"; diff serial.body mpi.body | head; }
  expect_exit 0 check.out mpirun2 "$lamina" check s.msh
  expect_grep 'valid .*checked on 2 ranks' check.out
  # Metric adaptation on 2 ranks: the interiors, then the interface, in
  # rounds; rank 0 writes a valid mesh mostly unit in the metric.
  expect_exit 0 box3.out "$lamina" generate box --n 3 -o box3.meshb
  expect_exit 0 adapt.out mpirun2 "$lamina" adapt box3.meshb --metric linear --h0 0.04 -o adapted.meshb
  expect_grep '^distributed over 2 ranks' adapt.out
  expect_grep '^rounds: [4-6]; per round' adapt.out
  expect_grep 'the rounds ended: ' adapt.out
  expect_grep '^after: [0-9]+ vertices, [0-9]+ tets, (8[5-9]|9[0-9])\.[0-9]* % of edges in' adapt.out
  expect_exit 0 adapted.out "$lamina" check adapted.meshb
  expect_grep '^adapted.meshb: valid' adapted.out
  # A metric file: every rank interpolates it on the input mesh. Sizes
  # 0.25 on the box's 64 vertices, as the serial case below.
  { printf 'MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n64\n1 1\n'
    for i in $(seq 64); do echo 0.25; done; echo End; } > size.sol
  expect_exit 0 adapt-file.out mpirun2 "$lamina" adapt box3.meshb --metric size.sol -o file.meshb --metric-out file.sol
  expect_grep '^after: .* (8[0-9]|9[0-9])\.[0-9]* % of edges in' adapt-file.out
  expect_exit 0 file.out "$lamina" check file.meshb
  expect_grep '^file.meshb: valid' file.out
  expect_grep '^SolAtVertices' file.sol
  # A bad metric file is refused on every rank, naming the file and vertex.
  sed 's/^0.25$/-1/' size.sol > negative.sol
  expect_exit 2 adapt-bad.out mpirun2 "$lamina" adapt box3.meshb --metric negative.sol -o x.meshb
  expect_grep 'negative.sol: vertex 1: size -1 is not positive' adapt-bad.out
  test -e x.meshb && fail "x.meshb written by a failed run"
  expect_exit 0 gen2.out "$lamina" generate box --n 3 -o box.mesh
  invert_first_tet box.mesh inverted.mesh
  expect_exit 1 inv.out mpirun2 "$lamina" check inverted.mesh
  expect_grep 'INVALID' inv.out
  flip_first_triangle box.mesh flipped.mesh
  cmp -s box.mesh flipped.mesh && fail "flipped.mesh equals box.mesh (awk found no Triangles)"
  # Readers turn boundary triangles out of the domain (gmsh orients surfaces
  # by their own parametrisation), saying so; the mesh is then valid.
  expect_exit 0 flipped.out mpirun2 "$lamina" check flipped.mesh
  expect_grep 'oriented 1 boundary triangles' flipped.out
  drop_first_triangle box.mesh open.mesh
  cmp -s box.mesh open.mesh && fail "open.mesh equals box.mesh (awk found no Triangles)"
  expect_exit 1 open-serial.out "$lamina" check open.mesh
  expect_exit 1 open.out mpirun2 "$lamina" check open.mesh
  expect_grep 'INVALID' open.out
  expect_exit 2 missing.out mpirun2 "$lamina" check missing.msh
  expect_grep 'missing\.msh' missing.out
  n_err=$(grep -c 'error:' missing.out)
  [ "$n_err" -eq 1 ] || fail "expected one error line from rank 0, got $n_err"
  # The coupling cycle on a distributed DMPlex with u as a Vec on it
  # (run_cycle_plex): rank 0 writes valid meshes, the layers come back and
  # the second cycle's mesh follows u better.
  expect_exit 0 dcycle.out mpirun2 "$lamina" demo cycle -o dcycle --cycles 2 --complexity 1500 --layers 3
  expect_grep '^cycle 2 of 2 on 2 ranks' dcycle.out
  check_cycle_run dcycle dcycle.out
  # A serial command under mpiexec says it runs on rank 0 only.
  expect_exit 0 gen3.out mpirun2 "$lamina" generate box --n 2 -o box2.mesh
  expect_grep 'runs on rank 0 only \(of 2 ranks\)' gen3.out
  # project runs distributed: onto its own surface (a discrete model), no
  # vertex is off it; a missing model is one error from rank 0.
  expect_exit 0 proj.out mpirun2 "$lamina" project s.msh --cad s.msh -o proj.msh
  expect_grep '^distributed over 2 ranks' proj.out
  expect_grep 'after 0$' proj.out
  expect_grep 'declined 0 ' proj.out
  expect_exit 0 proj-check.out "$lamina" check proj.msh
  # A layered hybrid mesh on 2 ranks: the prisms are not carried (said so),
  # the layer index is, and the result is valid.
  expect_exit 0 layers.out "$lamina" layers s.msh --wall sphere --layers 2 --first-height 1e-3 --hybrid -o l.msh
  expect_exit 0 proj-l.out mpirun2 "$lamina" project l.msh --cad s.msh -o proj-l.msh
  expect_grep 'prism/pyramid records of the input are not carried under mpiexec' proj-l.out
  expect_exit 0 proj-l-check.out "$lamina" check proj-l.msh
  expect_exit 0 proj-l-info.out "$lamina" info --json proj-l.msh
  expect_grep '"prisms": 0' proj-l-info.out
  # The layer index came through: new layers are refused without --replace-layers.
  expect_exit 2 proj-l-again.out "$lamina" layers proj-l.msh --wall sphere --layers 2 --first-height 1e-3 -o again.msh
  expect_grep 'already has boundary layers \([1-9][0-9]* layer points' proj-l-again.out
  expect_exit 0 proj-l-replace.out "$lamina" layers proj-l.msh --wall sphere --layers 2 --first-height 1e-3 \
    --replace-layers -o again.msh
  expect_exit 2 proj-missing.out mpirun2 "$lamina" project s.msh --cad missing.stp
  expect_grep 'missing\.stp' proj-missing.out
  n_err=$(grep -c 'error:' proj-missing.out)
  [ "$n_err" -eq 1 ] || fail "project: expected one error line from rank 0, got $n_err"
  ;;
demo)
  expect_exit 0 demo.out "$lamina" demo -o out --n 8
  expect_grep '^validity: valid' demo.out
  expect_grep 'sphere' demo.out
  expect_grep 'mean ratio' demo.out
  test -s out/sphere.msh || fail "out/sphere.msh not written"
  test -s out/sphere.vtu || fail "out/sphere.vtu not written"
  expect_exit 0 check.out "$lamina" check out/sphere.msh
  expect_exit 0 quiet.out "$lamina" --quiet demo -o out2 --n 8
  expect_no_grep '^wrote' quiet.out
  expect_exit 0 verbose.out "$lamina" -v demo -o out3 --n 8
  expect_grep '^debug: ' verbose.out
  expect_no_grep '^debug: ' demo.out
  expect_grep '^wrote out/sphere.msh' demo.out
  # The default job's layers: valid, full coverage, hybrid output that checks.
  expect_grep '^layers: 8 layers, full coverage on 100%' demo.out
  test -s out/layers.json || fail "out/layers.json not written"
  expect_exit 0 check-layers.out "$lamina" check out/layers.msh
  expect_exit 0 info-layers.out "$lamina" info out/layers.msh
  expect_grep 'prisms [1-9]' info-layers.out
  ;;
normals)
  # A cube body (12 open ridges, 8 convex corners): multi-normals take the
  # ridge and corner columns along each face's own normal, mono-normal along
  # the bisector (45 deg) and the diagonal (54.7 deg).
  gmsh=${GMSH:-gmsh}
  "$gmsh" -3 "$src/../data/bl_cube.geo" -o c.msh -format msh41 > gmsh.log 2>&1 || { fail "gmsh failed"; tail gmsh.log; }
  for kind in mono merged multi; do
    expect_exit 0 $kind.out "$lamina" layers c.msh --wall wall --layers 3 --first-height 1e-3 --normals $kind \
      -o $kind.msh --report $kind.json
    expect_exit 0 check-$kind.out "$lamina" check $kind.msh
  done
  python3 - mono.json merged.json multi.json <<'PY' || fail "--normals does not give the expected columns"
import json, sys
mono, merged, multi = (json.load(open(p)) for p in sys.argv[1:])
for r in (mono, merged, multi):
    assert r["valid"] is True
    assert r["coverage"]["1"]["full_fraction"] == 1.0, r["coverage"]
skew = lambda r: r["prism_column_skew_deg"]["max"]
assert skew(mono) > 50 and skew(merged) > 50, (skew(mono), skew(merged))
assert skew(multi) < 10, skew(multi)
above = lambda r: r["prism_column_skew_above_wall_bound_deg"]["max"]
assert above(mono) > 50 and above(multi) < 1, (above(mono), above(multi))
PY
  expect_grep '^    \(--normals multi gives the vertices of open ridges and corners one column per sector\)$' mono.out
  expect_no_grep 'normals multi gives' multi.out
  # A blade's trailing edge (about 160 deg): fan columns between its
  # sub-columns by default, none with --fan-angle 180.
  "$gmsh" -3 "$src/../data/bl_tip.geo" -o tip.msh -format msh41 > gmsh-tip.log 2>&1 || fail "gmsh failed on bl_tip"
  expect_exit 0 fans.out "$lamina" layers tip.msh --wall 1 --slide 3 --layers 2 --first-height 1.6e-4 -o fans.msh \
    --report fans.json
  expect_grep '^  fans: [1-9][0-9]* fan columns at [1-9][0-9]* ridge vertices' fans.out
  expect_exit 0 nofans.out "$lamina" layers tip.msh --wall 1 --slide 3 --layers 2 --first-height 1.6e-4 \
    --fan-angle 180 -o nofans.msh --report nofans.json
  expect_no_grep 'fans:' nofans.out
  python3 - fans.json nofans.json <<'PY' || fail "fan columns not reported as expected"
import json, sys
fans, nofans = (json.load(open(p)) for p in sys.argv[1:])
assert fans["valid"] and nofans["valid"]
assert fans["columns"]["fan"] > 0 and nofans["columns"]["fan"] == 0, (fans["columns"], nofans["columns"])
assert fans["columns"]["all"] == nofans["columns"]["all"] + fans["columns"]["fan"], (fans["columns"], nofans["columns"])
PY
  # The saddle body's vertex no direction sees: with merged normals its
  # column stops and the hint names --normals multi; multi-normals split it.
  "$gmsh" -3 "$src/../data/bl_saddle.geo" -o saddle.msh -format msh41 > gmsh-saddle.log 2>&1 \
    || fail "gmsh failed on bl_saddle"
  for kind in merged multi; do
    expect_exit 0 saddle-$kind.out "$lamina" layers saddle.msh --wall 1 --layers 3 --first-height 6e-4 \
      --normals $kind -o saddle-$kind.msh --report saddle-$kind.json
  done
  expect_grep '^  columns stopped \(no-visible-normal\): 1$' saddle-merged.out
  expect_grep 'their faces get fewer layers; --normals multi splits a saddle whose open ridges allow it\)$' saddle-merged.out
  expect_no_grep 'no-visible-normal' saddle-multi.out
  python3 - saddle-merged.json saddle-multi.json <<'PY' || fail "the saddle vertex is not split by multi-normals"
import json, sys
merged, multi = (json.load(open(p)) for p in sys.argv[1:])
assert merged["valid"] and multi["valid"]
assert merged["column_stops"].get("no-visible-normal") == 1, merged["column_stops"]
assert "no-visible-normal" not in multi["column_stops"], multi["column_stops"]
assert merged["coverage"]["1"]["full_fraction"] < 0.95, merged["coverage"]
assert multi["coverage"]["1"]["full_fraction"] == 1.0, multi["coverage"]
PY
  expect_exit 2 bad-normals.out "$lamina" layers c.msh --wall wall --layers 2 --first-height 1e-3 --normals many -o x.msh
  expect_grep 'normals' bad-normals.out
  expect_exit 2 bad-angle.out "$lamina" layers c.msh --wall wall --layers 2 --first-height 1e-3 --feature-angle 190 -o x.msh
  expect_grep 'feature-angle' bad-angle.out
  expect_exit 2 bad-fan.out "$lamina" layers c.msh --wall wall --layers 2 --first-height 1e-3 --fan-angle 5 -o x.msh
  expect_grep 'fan-angle: expected a value in \[10, 180\] degrees, got 5' bad-fan.out
  test -e x.msh && fail "x.msh written by a failed run"
  ;;
layers)
  expect_exit 0 gen.out "$lamina" generate sphere --n 8 -o s.msh
  expect_exit 0 layers.out "$lamina" layers s.msh --wall sphere --layers 3 --first-height 1e-3 --growth 1.3 \
    --hybrid -o l.msh --report r.json
  expect_grep '^layer 1/3: inserted ([0-9]+) of \1 points' layers.out
  # A smooth wall: every layer prism is written whole.
  expect_grep '^  hybrid output: [1-9][0-9]* prisms, 0 pyramids, 0 hexahedra written whole; 0 complete layer elements written as their tets' layers.out
  # Their corners: positive scaled Jacobians, in the summary and in info.
  expect_grep '^    scaled Jacobian \(min / 5% / median\): prisms 0\.[0-9]+ / 0\.[0-9]+ / 0\.[0-9]+ \([1-9][0-9]*\)$' layers.out
  expect_exit 0 linfo.out "$lamina" info l.msh
  expect_grep '^  hybrid elements, scaled Jacobian \(min / 5% / median\): prisms 0\.[0-9]+ / ' linfo.out
  # Layers on a mesh that has them: refused, or replaced with --replace-layers
  # (every old point goes: the result has as many vertices as a fresh run).
  expect_exit 2 again.out "$lamina" layers l.msh --wall sphere --layers 3 --first-height 1e-3 -o again.msh
  expect_grep 'l.msh: the wall already has boundary layers \([0-9]+ layer points above it\): give --replace-layers' again.out
  test -e again.msh && fail "again.msh written by a refused run"
  expect_exit 0 again.out "$lamina" layers l.msh --wall sphere --layers 3 --first-height 2e-3 --growth 1.3 \
    --replace-layers --hybrid -o again.msh
  expect_grep '^old layers: ([0-9]+) of \1 points removed \(3 layers, [0-9]+ prisms, 0 pyramids, 0 hexahedra\)$' again.out
  # The default (tets only) output carries the layer index ($ElementData
  # "lamina_layer"), so its layers are found without prisms, also in binary.
  expect_exit 0 tets.out "$lamina" layers s.msh --wall sphere --layers 3 --first-height 1e-3 -o t.msh
  expect_exit 2 tets-again.out "$lamina" layers t.msh --wall sphere --layers 3 --first-height 1e-3 -o x.msh
  expect_grep 'already has boundary layers' tets-again.out
  expect_exit 0 tconv.out "$lamina" convert t.msh tb.msh --binary
  expect_exit 0 tets-again.out "$lamina" layers tb.msh --wall sphere --layers 3 --first-height 2e-3 \
    --replace-layers -o t2.msh
  expect_grep '^old layers: ([0-9]+) of \1 points removed \(3 layers\)$' tets-again.out
  expect_exit 0 check-t2.out "$lamina" check t2.msh
  # The index as the DMPlex cell label "lamina_layer" in .h5.
  expect_exit 0 th5.out "$lamina" convert t.msh t.h5
  expect_exit 2 th5-again.out "$lamina" layers t.h5 --wall 7 --layers 3 --first-height 1e-3 -o x.msh
  expect_grep 'already has boundary layers' th5-again.out
  expect_exit 0 th5-again.out "$lamina" layers t.h5 --wall 7 --layers 3 --first-height 2e-3 --replace-layers -o t3.h5
  expect_grep '^old layers: ([0-9]+) of \1 points removed \(3 layers\)$' th5-again.out
  # Without the index (a file from elsewhere), thin wall cells are warned of.
  awk '/^\$ElementData/ { skip = 1 } !skip { print } /^\$EndElementData/ { skip = 0 }' t.msh > t-noindex.msh
  expect_exit 0 noindex.out "$lamina" layers t-noindex.msh --wall sphere --layers 2 --first-height 1e-3 -o x2.msh
  expect_grep 'warning: t-noindex.msh: the cells on the wall are thin \(median height [0-9.e-]+ of their width\)' noindex.out
  expect_no_grep 'cells on the wall are thin' tets.out
  expect_grep 'wall 7: .* full layers on 100%' again.out
  expect_exit 0 check-again.out "$lamina" check again.msh
  expect_exit 0 info-l.out "$lamina" info l.msh
  expect_exit 0 info-again.out "$lamina" info again.msh
  [ "$(grep '^vertices:' info-l.out)" = "$(grep '^vertices:' info-again.out)" ] ||
    fail "replaced layers: $(grep '^vertices:' info-again.out), a fresh run has $(grep '^vertices:' info-l.out)"
  expect_exit 2 noold.out "$lamina" layers s.msh --wall sphere --layers 3 --first-height 1e-3 --replace-layers -o x.msh
  expect_grep 'no old layers were found on the wall' noold.out
  expect_grep '^layer 3/3' layers.out
  expect_grep 'wall 7: .* full layers on 100%' layers.out
  expect_grep '^  column skew \(deg, lateral edge to base normal\): median [0-9.e-]+, 95% [0-9.e-]+, max [0-9.e-]+$' layers.out
  expect_grep '^    above the least possible for its faces: 95% [0-9.]+, max [0-9.]+ \(the least possible: max [0-9.]+\)$' layers.out
  expect_grep '^    above the least the wall allows with multi-normal sectors: 95% [0-9.]+, max [0-9.]+ \(that least: max [0-9.]+\)$' layers.out
  expect_grep '^  layer tets: min dihedral [0-9.e-]+ deg, max aspect ratio [0-9.e+-]+$' layers.out
  expect_exit 0 check.out "$lamina" check l.msh
  # An output that cannot be written is refused before any layer is built.
  mkdir -p adir.msh
  for bad in "-o nodir/l.msh" "-o l.msh --report nodir/r.json" "-o adir.msh"; do
    # shellcheck disable=SC2086
    expect_exit 2 nowrite.out "$lamina" layers s.msh --wall sphere --layers 3 --first-height 1e-3 $bad
    expect_no_grep '^layer 1/' nowrite.out
  done
  expect_grep '^lamina layers: error: adir.msh: is a directory' nowrite.out
  expect_exit 2 nowrite.out "$lamina" layers s.msh --wall sphere --layers 3 --first-height 1e-3 -o nodir/l.msh
  expect_grep 'nodir/l.msh: cannot write: directory nodir: No such file' nowrite.out
  expect_exit 2 nowrite.out "$lamina" convert s.msh nodir/s.mesh
  expect_grep 'nodir/s.mesh: cannot write: directory nodir' nowrite.out
  python3 - r.json <<'PY' || fail "layer report r.json is not what it should be"
import json, sys
r = json.load(open(sys.argv[1]))
assert r["valid"] is True, r["valid"]
assert len(r["per_layer"]) == 3
assert all(l["prisms"] > 0 and l["inserted"] == l["attempted"] for l in r["per_layer"])
assert r["coverage"]["7"]["full_fraction"] == 1.0
q = r["first_height_reached_over_requested"]
assert abs(q["min"] - 1) < 1e-9 and abs(q["max"] - 1) < 1e-9, q
v, d, i = r["volume_tet_mean_ratio"], r["volume_tet_min_dihedral_deg"], r["volume_improvement"]
assert v["count"] > 0 and v["count"] == d["count"], (v, d)
assert abs(i["worst_mean_ratio_after"] - v["min"]) < 1e-12, (i, v)
assert i["worst_mean_ratio_after"] >= i["worst_mean_ratio_before"], i
h = r["hybrid_output"]  # --hybrid: a smooth wall, every prism whole and none inverted
assert h["prisms"] > 0 and h["hexahedra"] == 0 and h["complete_elements_as_tets"] == 0, h
assert h["prism_scaled_jacobian"]["count"] == h["prisms"] and h["prism_scaled_jacobian"]["min"] > 0, h
PY
  expect_grep 'volume outside the layers: [0-9]+ tets, min dihedral' layers.out
  # --volume-quality: a high bound (0.9) finds tets to work on, 0 turns the
  # improvement off; out of [0, 1] is bad usage.
  for vq in 0.9 0; do
    expect_exit 0 vq$vq.out "$lamina" layers s.msh --wall sphere --layers 2 --first-height 1e-3 --volume-quality $vq \
      -o vq$vq.msh --report vq$vq.json
  done
  python3 - vq0.9.json vq0.json <<'PY' || fail "--volume-quality does not set the improvement's bound"
import json, sys
high, off = (json.load(open(p))["volume_improvement"] for p in sys.argv[1:])
assert high["below_before"] > 0 and high["passes"] > 0, high
assert high["edge_removals"] + high["face_swaps"] + high["moves"] > 0, high
assert off["passes"] == 0 and off["below_before"] == 0, off
PY
  expect_exit 2 bad-vq.out "$lamina" layers s.msh --wall sphere --layers 2 --first-height 1e-3 --volume-quality 2 -o x.msh
  expect_grep 'volume-quality' bad-vq.out
  # A channel (box walls z = 0 and z = 0.2, tags 5 and 6) thinner than the two
  # stacks: fitted into 0.3 of the gap by default with all layers; with
  # --gap-fraction 0 the stacks meet and say so; out of [0, 0.5] is bad usage.
  expect_exit 0 gen-ch.out "$lamina" generate box --n 6 --lower 0,0,0 --upper 1,1,0.2 -o ch.msh
  expect_exit 0 gap.out "$lamina" layers ch.msh --wall 5,6 --slide 1,2,3,4 --layers 20 --first-height 2e-3 \
    -o gap.msh --report gap.json
  expect_grep 'gaps to facing walls: [0-9]+ columns fitted' gap.out
  expect_grep 'wall 5: .* full layers on 100%' gap.out
  expect_exit 0 nogap.out "$lamina" layers ch.msh --wall 5,6 --slide 1,2,3,4 --layers 20 --first-height 2e-3 \
    --gap-fraction 0 -o nogap.msh --report nogap.json
  expect_grep 'columns stopped \(meets-facing-layers\)' nogap.out
  python3 - gap.json nogap.json <<'PY' || fail "--gap-fraction does not fit the layers into the channel"
import json, sys
fit, off = (json.load(open(p)) for p in sys.argv[1:])
assert fit["gap_fit"]["columns"] > 0 and 1 < fit["gap_fit"]["min_growth"] < 1.2, fit["gap_fit"]
assert fit["coverage"]["5"]["full_fraction"] == 1.0 and fit["coverage"]["6"]["full_fraction"] == 1.0
assert off["gap_fit"]["columns"] == 0 and off["coverage"]["5"]["full_fraction"] == 0.0, off
PY
  expect_exit 2 bad-gap.out "$lamina" layers ch.msh --wall 5,6 --layers 2 --first-height 1e-3 --gap-fraction 0.7 \
    -o x.msh
  expect_grep 'gap-fraction' bad-gap.out
  # A side left out of --slide holds its columns: the summary names the
  # surface and the option, the report counts them by tag.
  expect_exit 0 nsl.out "$lamina" layers ch.msh --wall 5 --slide 1,2,3 --layers 2 --first-height 1e-3 \
    -o nsl.msh --report nsl.json
  expect_grep 'columns stopped \(touches-non-sliding-surface\): 7' nsl.out
  expect_grep '7 on surface 4 \(ymax\): add it to --slide' nsl.out
  python3 -c 'import json,sys; r=json.load(open("nsl.json")); assert r["non_sliding_surfaces"] == {"4": 7}, r' \
    || fail "the report does not count the held columns by surface"
  # Simplicial output and the y+ route.
  expect_exit 0 yplus.out "$lamina" layers s.msh --wall 7 --layers 2 --yplus 1 --reynolds 1e6 --ref-length 1 -o t.vtu
  expect_grep 'first height 2\.35[0-9]*e-05' yplus.out  # cf = 0.026 Re^(-1/7): 2.353e-5
  grep -q 'Name="layer"' t.vtu || fail "t.vtu has no layer cell data"
  # Bad usage: exit 2 with a message naming the problem.
  expect_exit 2 bad1.out "$lamina" layers s.msh --wall sphere --layers 0 --first-height 1e-3 -o x.msh
  expect_grep 'layers' bad1.out
  expect_exit 2 bad2.out "$lamina" layers s.msh --wall wing --layers 2 --first-height 1e-3 -o x.msh
  expect_grep "no surface named 'wing'" bad2.out
  expect_exit 2 bad3.out "$lamina" layers s.msh --wall sphere --layers 2 -o x.msh
  expect_grep 'first-height' bad3.out
  expect_exit 2 bad4.out "$lamina" layers s.msh --wall sphere --layers 2 --first-height nan -o x.msh
  expect_exit 2 bad-h0.out "$lamina" layers s.msh --wall sphere --layers 2 --first-height 1e9 -o x.msh
  expect_grep 'first height 1e\+09 is larger than the mesh' bad-h0.out
  expect_exit 2 bad-slide.out "$lamina" layers s.msh --wall sphere --slide 99 --layers 2 --first-height 1e-3 -o x.msh
  expect_grep 'sliding surface 99 has no boundary triangle' bad-slide.out
  # An invalid input (a wall triangle on an internal face, a baffle) is
  # refused before any layer, with the checker's report: exit 1, no output.
  expect_exit 0 gen-baffle.out "$lamina" generate box --n 2 -o box2.mesh
  python3 - box2.mesh baffle.mesh <<'PY' || fail "could not write baffle.mesh"
import sys
lines = open(sys.argv[1]).read().split("\n")
t = lines.index("Tetrahedra")
tets = [tuple(map(int, l.split()[:4])) for l in lines[t + 2:t + 2 + int(lines[t + 1])]]
count = {}
for v in tets:
    for f in ((v[0], v[1], v[2]), (v[0], v[1], v[3]), (v[0], v[2], v[3]), (v[1], v[2], v[3])):
        count[tuple(sorted(f))] = count.get(tuple(sorted(f)), 0) + 1
inner = next(f for f, n in count.items() if n == 2)
k = lines.index("Triangles")
lines[k + 1] = str(int(lines[k + 1]) + 1)
lines.insert(k + 2, "%d %d %d 9" % inner)
open(sys.argv[2], "w").write("\n".join(lines))
PY
  expect_exit 1 baffle.out "$lamina" layers baffle.mesh --wall 9 --layers 2 --first-height 1e-3 -o baffle-out.msh
  expect_grep 'the mesh is invalid, no layers inserted' baffle.out
  expect_grep 'a wall inside the volume' baffle.out
  test -e baffle-out.msh && fail "baffle-out.msh written for an invalid input"
  expect_exit 2 bad5.out "$lamina" layers missing.msh --wall sphere --layers 2 --first-height 1e-3 -o x.msh
  expect_grep 'missing.msh' bad5.out
  test -e x.msh && fail "x.msh written by a failed run"
  ;;
adapt)
  expect_exit 0 gen.out "$lamina" generate box --n 3 -o box.meshb
  expect_exit 0 help.out "$lamina" adapt --help
  expect_grep '^usage: lamina adapt' help.out
  # The analytic linear metric, with the report and the metric on the result.
  expect_exit 0 lin.out "$lamina" adapt box.meshb --metric linear --h0 0.04 -o lin.meshb --report lin.json \
    --metric-out lin.solb
  expect_grep '^after: [0-9]+ vertices, [0-9]+ tets, (8[5-9]|9[0-9])\.[0-9]* % of edges in' lin.out
  expect_grep '"edges_in_range"' lin.json
  # That metric asks for ~13,000 unit tets: too few for a first stage.
  expect_grep '"stage_scale": 1,' lin.json
  expect_no_grep 'a first stage' lin.out
  # 162 tets and sizes 0.06, ~39,000 unit tets: a first stage 3 times coarser.
  expect_exit 0 staged.out "$lamina" adapt box.meshb --metric uniform --h0 0.06 -o staged.meshb --report staged.json
  expect_grep '^passes 1-[0-9]+: a first stage towards the metric 3 times coarser' staged.out
  expect_grep '"stage_scale": 3' staged.json
  expect_exit 0 direct.out "$lamina" adapt box.meshb --metric uniform --h0 0.06 --stage 1 -o direct.meshb \
    --report direct.json
  expect_grep '"stage_scale": 1,' direct.json
  expect_no_grep 'a first stage' direct.out
  expect_exit 2 stage.out "$lamina" adapt box.meshb --metric linear --stage 0.5 -o x.meshb
  expect_grep '--stage must be in \[1, 100\]' stage.out
  expect_exit 0 check.out "$lamina" check lin.meshb
  expect_grep '^lin.meshb: valid' check.out
  # That metric, as a file on the adapted mesh, adapts it again: it is unit
  # already, so little changes.
  expect_exit 0 again.out "$lamina" adapt lin.meshb --metric lin.solb -o again.meshb
  expect_grep '^before: [0-9]+ vertices, [0-9]+ tets, (8[5-9]|9[0-9])\.' again.out
  # A scalar size field in a .sol file: an isotropic metric.
  size_sol() { printf 'MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n%d\n1 1\n' "$1"
               for i in $(seq "$1"); do echo 0.25; done; echo End; }
  size_sol 64 > size.sol
  expect_exit 0 size.out "$lamina" adapt box.meshb --metric size.sol -o size.meshb
  expect_grep '^after: .* (8[0-9]|9[0-9])\.[0-9]* % of edges in' size.out
  # Bad input: the file and the vertex named, nothing written.
  sed 's/^0.25$/-1/' size.sol > negative.sol
  expect_exit 2 neg.out "$lamina" adapt box.meshb --metric negative.sol -o neg.meshb
  expect_grep 'negative.sol: vertex 1: size -1 is not positive' neg.out
  size_sol 63 > short.sol
  expect_exit 2 short.out "$lamina" adapt box.meshb --metric short.sol -o short.meshb
  expect_grep 'short.sol: the size field has 63 vertices, the mesh 64' short.out
  expect_exit 2 name.out "$lamina" adapt box.meshb --metric polar -o x.meshb
  expect_grep 'must be uniform, linear, polar-1, polar-2 or a .sol/.solb file' name.out
  expect_exit 2 h0.out "$lamina" adapt box.meshb --metric linear --h0 0 -o x.meshb
  expect_grep 'h0 must be in \(0, 1\]' h0.out
  expect_exit 2 noout.out "$lamina" adapt box.meshb --metric linear
  expect_grep 'missing -o OUT' noout.out
  for f in neg.meshb short.meshb x.meshb; do test -e "$f" && fail "$f written by a failed run"; done
  ;;
cycle)
  expect_exit 0 help.out "$lamina" demo cycle --help
  expect_grep '^usage: lamina demo cycle' help.out
  expect_exit 0 run.out "$lamina" demo cycle -o out --cycles 2 --complexity 1500 --layers 3
  check_cycle_run out run.out
  expect_exit 2 bad.out "$lamina" demo cycle -o out --complexity 10
  expect_grep 'complexity must be in' bad.out
  ;;
*)
  echo "unknown case $case_name"
  exit 2
  ;;
esac

if [ "$failures" -ne 0 ]; then
  echo "$case_name: $failures failure(s)"
  exit 1
fi
echo "$case_name: ok"
