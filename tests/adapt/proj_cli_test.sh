#!/bin/bash
# CLI test of `lamina project` on a CAD model (LABELS cad):
#   proj_cli_test.sh LAMINA GMSH STEP SOURCE_DIR WORK_DIR MPIEXEC
# Meshes the model with gmsh (tests/data/proj_m6.geo), refines the mesh
# linearly without the geometry (new wall vertices off the CAD), projects it
# back and checks the distances, the declined count and validity; then the
# same on 2 ranks (mpiexec -n 2), which must reach the same distance.
set -u
lamina=$1 gmsh=$2 step=$3 src=$4 work=$5 mpiexec=$6
fail() { echo "FAIL: $*"; exit 1; }
mkdir -p "$work" && cd "$work" || fail "cannot use $work"
rm -f coarse.msh fine.msh projected.msh projected2.msh out.txt out2.txt
"$gmsh" -3 "$src/tests/data/proj_m6.geo" -setstring cad "$step" -setnumber h 0.1 -o coarse.msh -format msh41 \
  > gmsh.log 2>&1 || fail "gmsh meshing (see $work/gmsh.log)"
"$gmsh" coarse.msh -refine -o fine.msh -format msh41 >> gmsh.log 2>&1 || fail "gmsh -refine"

# Bad usage is reported, not crashed on.
"$lamina" project fine.msh > /dev/null 2>&1; [ $? -eq 2 ] || fail "missing --cad should exit 2"
"$lamina" project fine.msh --cad missing.stp > err.txt 2>&1; [ $? -eq 2 ] || fail "missing model should exit 2"
grep -q "missing.stp" err.txt || fail "the error should name the missing model: $(cat err.txt)"

"$lamina" project fine.msh --cad "$step" -o projected.msh > out.txt 2>&1 || fail "project failed: $(tail -5 out.txt)"
cat out.txt
line=$(grep "largest distance to the model" out.txt) || fail "no distance line"
before=$(echo "$line" | sed -E 's/.*before ([^,]+),.*/\1/')
after=$(echo "$line" | sed -E 's/.*after ([^ ]+)$/\1/')
declined=$(grep "^declined moves:" out.txt | sed -E 's/declined moves: ([0-9]+).*/\1/')
candidates=$(grep "^vertices:" out.txt | sed -E 's/vertices: ([0-9]+) candidates.*/\1/')
echo "before $before after $after declined $declined of $candidates"
# The refined wall is off the model by the chordal error (> 1e-3); after
# projection only the STEP's edge tolerances remain (~1e-5 on this model).
awk -v b="$before" -v a="$after" 'BEGIN { exit !(b > 1e-3 && a < 1e-4 && a < b / 100) }' \
  || fail "distances before $before / after $after"
awk -v d="$declined" -v c="$candidates" 'BEGIN { exit !(c > 1000 && d <= c / 100) }' \
  || fail "declined $declined of $candidates"
"$lamina" check projected.msh > check.txt 2>&1 || fail "projected mesh invalid: $(cat check.txt)"

# Distributed: rank 0 reads, every rank projects its partition interior.
"$mpiexec" -n 2 "$lamina" project fine.msh --cad "$step" -o projected2.msh > out2.txt 2>&1 \
  || fail "project on 2 ranks failed: $(tail -5 out2.txt)"
cat out2.txt
grep -q "^distributed over 2 ranks" out2.txt || fail "no 'distributed over 2 ranks' line"
after2=$(grep "largest distance to the model" out2.txt | sed -E 's/.*after ([^ ]+)$/\1/')
echo "2 ranks: after $after2 (1 rank: $after)"
awk -v a="$after2" -v s="$after" 'BEGIN { exit !(a < 1e-4 && a <= 1.01 * s) }' \
  || fail "distance after on 2 ranks $after2 against $after on one"
grep -q "declined 0 " out2.txt || fail "moves declined on 2 ranks: $(grep 'last round' out2.txt)"
"$lamina" check projected2.msh > check2.txt 2>&1 || fail "mesh projected on 2 ranks invalid: $(cat check2.txt)"
echo "project_m6: ok"
