#!/usr/bin/env python3
"""Random option sweep of `lamina layers` (robustness, never part of ctest).

Meshes the layer cases of tests/data with gmsh (and, when ../shared/cases
has them, the ONERA M6, uniform and curvature-refined, the hemisphere-cylinder
and the UGAWG cube-cylinder), then runs `lamina layers` N times with
options drawn at random (layers, growth, first height from 1e-4 to 0.2 of
the wall size, normals mode, feature angle, fan angle, sliding planes on or off,
thickness cap, gap fraction, volume quality, hybrid output). A run passes
when it exits 0 and `lamina check` finds its output valid, or exits 1 or 2
with a message. Anything else (a crash, a hang past the timeout, an exit 1
without a message, an invalid output) is listed with its command line, and
its output and stderr are kept. One line per run goes to OUT/results.tsv.
40 % of the runs get a second run on their output with --replace-layers
and options drawn afresh (case name "<case>+replace").

  benchmarks/layers_sweep.py LAMINA OUT [--runs N] [--seed S] [--cases a,b]
                             [--timeout SECONDS]

LAMINA is the lamina binary (e.g. build-bench/bin/lamina; an ASan build
finds more: the runs get ASAN_OPTIONS=detect_leaks=0 unless it is set, since
Open MPI's own leaks would fail every run). Exit status 1 when a run failed.
"""
import argparse
import os
import random
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(REPO, "tests", "data")
SHARED = os.path.join(os.path.dirname(REPO), "shared", "cases")

M6 = "-setstring cad " + os.path.join(SHARED, "onera-m6-sharp-te.stp")
HC = "-setstring cad " + os.path.join(SHARED, "hemisph-cyl.stp")
# case -> (source, wall tags, slide tags, wall size[, gmsh arguments, file the
# case needs])
CASES = {
    "cube": ("bl_cube.geo", "1", "", 0.25),
    "step": ("bl_step.geo", "1", "3", 0.2),
    "fins": ("bl_fins.geo", "1", "", 0.12),
    "saddle": ("bl_saddle.geo", "1", "", 0.3),
    "saddle-flat": ("bl_saddle.geo", "1", "", 0.3, "-setnumber zs 0.5"),
    "tip": ("bl_tip.geo", "1", "3", 0.08),
    "cyl": ("bl_cyl.geo", "1", "3", 0.1),
    "channel": ("bl_channel.geo", "1", "2", 0.05),
    "annulus": ("bl_annulus.geo", "1", "2", 0.05),
    "ugawg-cylinder": (os.path.join(SHARED, "ugawg", "cube-cylinder.meshb"), "5", "1,2,4,7", 0.1),
    "m6": ("bl_m6.geo", "1", "3", 0.04, M6, M6.split()[-1]),
    # the tip closes into the sharp trailing edge: cells down to 0.005 there
    "m6-curv": ("bl_m6.geo", "1", "3", 0.04, M6 + " -setnumber curv 24 -setnumber hmin 0.005", M6.split()[-1]),
    "hc": ("bl_hc.geo", "1", "3,4", 0.05, HC, HC.split()[-1]),
}


def mesh_case(name, out):
    src = CASES[name][0]
    if src.endswith(".meshb"):
        return src if os.path.exists(src) else None
    extra = CASES[name][4].split() if len(CASES[name]) > 4 else []
    if len(CASES[name]) > 5 and not os.path.exists(CASES[name][5]):
        return None
    msh = os.path.join(out, name + ".msh")
    if not os.path.exists(msh):
        log = open(msh + ".log", "w")
        if subprocess.run(["gmsh", "-3", os.path.join(DATA, src)] + extra + ["-o", msh, "-format", "msh41"],
                          stdout=log, stderr=log).returncode != 0:
            return None
    return msh


def draw(rng, mesh, wall, slide, h):
    args = ["layers", mesh, "--wall", wall, "--layers", str(rng.choice([1, 3, 10, 20, 40])),
            "--first-height", "%g" % (h * rng.choice([1e-4, 2e-3, 1e-2, 5e-2, 0.2])),
            "--growth", str(rng.choice([1.0, 1.1, 1.2, 1.3, 1.5])),
            "--normals", rng.choice(["multi", "merged", "mono"]),
            "--feature-angle", str(rng.choice([10, 30, 30, 60, 89]))]
    if slide and rng.random() < 0.8:
        args += ["--slide", slide]
    if rng.random() < 0.3:
        args += ["--thickness", "%g" % (h * rng.choice([0.05, 0.3, 1]))]
    if rng.random() < 0.3:
        args += ["--gap-fraction", str(rng.choice([0, 0.1, 0.25, 0.5]))]
    if rng.random() < 0.2:
        args += ["--volume-quality", str(rng.choice([0, 0.5, 0.9]))]
    if rng.random() < 0.4:
        args += ["--hybrid"]
    if rng.random() < 0.5:
        args += ["--fan-angle", str(rng.choice([10, 30, 45, 135, 180]))]
    return args


def run_one(a, res, name, i, args, out):
    """Runs lamina with args and checks its output; one line to res."""
    start = time.time()
    try:
        p = subprocess.run([a.lamina, "--quiet"] + args, capture_output=True, text=True, timeout=a.timeout)
        rc, err = p.returncode, p.stderr
    except subprocess.TimeoutExpired:
        rc, err = "timeout", ""
    check = "-"
    if rc == 0:
        q = subprocess.run([a.lamina, "--quiet", "check", out], capture_output=True, text=True)
        check = str(q.returncode)
        err += q.stdout + q.stderr
    ok = (rc == 0 and check == "0") or (rc in (1, 2) and err.strip() and "INVALID" not in err)
    line = "\t".join(map(str, [a.seed, i, name, rc, check, "%.1f" % (time.time() - start),
                               "ok" if ok else "FAILED", " ".join(args)]))
    res.write(line + "\n")
    res.flush()
    print(line, flush=True)
    if not ok:
        with open(out + ".err", "w") as f:
            f.write(err)
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("lamina")
    ap.add_argument("out")
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--timeout", type=float, default=600)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    meshes = {}
    for c in a.cases.split(","):
        if c not in CASES:
            sys.exit(f"layers_sweep: unknown case '{c}' (known: {', '.join(CASES)})")
        m = mesh_case(c, a.out)
        if m:
            meshes[c] = m
        else:
            print(f"{c}: no mesh (gmsh failed or the file is missing), left out", file=sys.stderr)
    if not meshes:
        sys.exit("no case to run")
    os.environ.setdefault("ASAN_OPTIONS", "detect_leaks=0")
    rng = random.Random(a.seed)
    failed = total = 0
    with open(os.path.join(a.out, "results.tsv"), "a") as res:
        for i in range(a.runs):
            c = rng.choice(sorted(meshes))
            wall, slide, h = CASES[c][1:4]
            out = os.path.join(a.out, f"r{a.seed}_{i}.msh")
            args = draw(rng, meshes[c], wall, slide, h) + ["-o", out, "--report", out + ".json"]
            runs = [(c, args, out)]
            # The output gets its layers replaced 40 % of the time
            # (--replace-layers on it, other options drawn afresh).
            replace = rng.random() < 0.4
            if replace:
                again = os.path.join(a.out, f"r{a.seed}_{i}_replaced.msh")
                runs.append((c + "+replace", draw(rng, out, wall, slide, h) +
                             ["--replace-layers", "-o", again, "--report", again + ".json"], again))
            for name, run_args, run_out in runs:
                if run_out != out and not os.path.exists(out):
                    break  # the first run wrote nothing to replace layers in
                ok = run_one(a, res, name, i, run_args, run_out)
                total += 1
                failed += not ok
                if not ok:
                    break
            for _, _, run_out in runs:
                for f in (run_out, run_out + ".json"):
                    if os.path.exists(f) and not os.path.exists(run_out + ".err"):
                        os.remove(f)
    print(f"{total - failed} of {total} runs passed ({a.runs} drawn, some with a replacement run)", file=sys.stderr)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
