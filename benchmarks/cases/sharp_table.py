#!/usr/bin/env python3
"""Markdown tables of benchmarks/sharp_cases.sh from the JSON files of
sharp_cases_bench (DIR/CASE.MODE.{summary,by_feature}.json), with the targets
of issue 5 checked per case and mode.

  sharp_table.py DIR "cube step ..." "mono merged multi"

A case/mode without a summary (multi not in this build, a crash, a throw) is
shown with the note DIR/CASE.MODE.note holds (one line), if any.

Targets (issue 5): coverage >= 99 % of wall faces (cube, step), >= 97 % (m6);
first-cell height within 5 % of requested at every column that has a layer;
skew <= 45 deg at ridges and corners, <= 10 deg on smooth parts (max, with a
0.05 deg tolerance for round-off: the bisector of two faces is 45.0000x);
every element valid. A failed skew target also shows the least skew any
single direction could have at the worst column of the class (acos of the
most-normal visibility of the wall faces it stands on): where that is above
the target, no column there can meet it.

The last column checks the skew targets as the closing notes propose to
restate them: each prism lateral edge at most max(45, b + 1) deg at ridges
and corners and max(10, b + 1) deg on smooth parts. b is the wall vertex's
geometric bound: its fan of wall faces split into the sectors multi-normals
give a column each (the builder's rules, whatever the mode), the largest over
those sectors of the least skew one direction can have on a sector's faces
(within the vertex's sliding planes; layers/skew.hpp wall_skew_bounds). A mono-normal column across an
open ridge is held to the sectors' bound, so it fails where multi-normals
would have done better. The cell shows the largest skew minus its target.
"""
import json
import os
import sys

COVERAGE_TARGET = {"cube": 0.99, "step": 0.99, "m6": 0.97}
SKEW_TOL = 0.05
CLASSES = [("smooth", "smooth"), ("convex_ridge", "convex ridge"), ("concave_ridge", "concave ridge"),
           ("flat_ridge", "flat ridge"), ("corner", "corner"), ("saddle", "saddle")]


def q(d, i):  # quantile i of 0,5,25,50,75,95,100 %
    return d["quantiles_0_5_25_50_75_95_100"][i]


def g(x, f="%.3g"):
    return f % x


def first_heights(d):
    return "-" if d["count"] == 0 else f"{g(d['min'])} / {g(q(d, 1))} / {g(q(d, 3))}"


def skews(d):
    return "-" if d["count"] == 0 else f"{q(d, 3):.1f} / {q(d, 5):.1f} / {d['max']:.1f}"


def bound_max(d):
    """Largest per-column least skew (one direction on the column's wall
    faces: acos of their most-normal visibility), or None."""
    bd = d.get("column_skew_bound_deg")
    return None if not bd or bd["count"] == 0 else bd["max"]


def with_bound(cell, d):
    bmax = bound_max(d)
    return cell if bmax is None else cell[:-1] + f"; least possible {bmax:.1f})"


def first_vs_bound(d):
    """Max skew of the first layer's prisms and the largest least-possible
    skew of the class's columns (on the wall both depend on the normals
    only: equal when every column takes its best direction)."""
    fl, bmax = d.get("column_skew_first_layer_deg"), bound_max(d)
    if not fl or fl["count"] == 0 or bmax is None:
        return "-"
    return f"{fl['max']:.1f} / {bmax:.1f}"


def excess(d):
    e = d.get("column_skew_excess_deg")
    return "-" if not e or e["count"] == 0 else f"{q(e, 5):.2f} / {e['max']:.2f}"


def stops(st):
    n = sum(st.values())
    return "0" if n == 0 else f"{n} (" + ", ".join(f"{k} {v}" for k, v in sorted(st.items())) + ")"


def load(dirname, case, mode):
    base = os.path.join(dirname, f"{case}.{mode}")
    try:
        with open(base + ".summary.json") as f:
            s = json.load(f)
        with open(base + ".by_feature.json") as f:
            b = json.load(f)
        return s, b, None
    except OSError:
        note = "no result"
        if os.path.exists(base + ".note"):
            with open(base + ".note") as f:
                note = f.read().strip() or note
        return None, None, note


def verdict(ok, text):
    return ("pass" if ok else "**FAIL**") + f" ({text})"


def targets(case, s, b):
    cov = s["coverage"]
    faces = sum(c["faces"] for c in cov.values())
    full = sum(c["faces"] * c["full_fraction"] for c in cov.values()) / max(faces, 1)
    t = COVERAGE_TARGET.get(case)
    c_cell = "n/a (%.1f %%)" % (100 * full) if t is None else verdict(full >= t, "%.1f %% vs %g %%" % (100 * full, 100 * t))
    fa = b["all"]["first_height_over_requested"]
    if fa["count"]:
        h_ok = fa["min"] >= 0.95 and fa["max"] <= 1.05
        h_cell = verdict(h_ok, f"{g(fa['min'])}-{g(fa['max'])}")
    else:
        h_cell = "n/a"
    sk_f = b["features"]["column_skew_deg"]
    sk_s = b["smooth"]["column_skew_deg"]
    f_cell = verdict(sk_f["max"] <= 45 + SKEW_TOL, f"max {sk_f['max']:.1f}") if sk_f["count"] else "n/a"
    s_cell = verdict(sk_s["max"] <= 10 + SKEW_TOL, f"max {sk_s['max']:.1f}") if sk_s["count"] else "n/a"
    if f_cell.startswith("**FAIL**"):
        f_cell = with_bound(f_cell, b["features"])
    if s_cell.startswith("**FAIL**"):
        s_cell = with_bound(s_cell, b["smooth"])
    v_cell = verdict(s["valid"], "valid" if s["valid"] else f"{s['problems']} problems")
    return [c_cell, h_cell, f_cell, s_cell, v_cell, restated(b)]


def restated(b):
    """The restated skew targets over every column (see the module text)."""
    rm = b["all"].get("restated_skew_margin_deg")
    if not rm or rm["count"] == 0:
        return "n/a"
    return verdict(rm["max"] <= SKEW_TOL, f"worst skew - target {rm['max']:+.1f} deg")


def optional_table(rows, row, title, header, align):
    """A table of the rows whose summary has the figures (row returns None otherwise)."""
    print("\n" + title + "\n")
    print(header)
    print(align)
    for c, m, s, b, note in rows:
        if s is not None:
            line = row(c, m, s)
            if line:
                print(line)


def main():
    dirname, cases, modes = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
    rows = [(c, m) + load(dirname, c, m) for c in cases for m in modes]

    print("| case | mode | wall faces | coverage tag: full % / mean layers | first height / requested at ridges + corners (min / 5 % / median) | min dihedral of layer tets (min / 5 %, deg) | skew smooth (median / 95 % / max) | skew ridges + corners (median / 95 % / max) | columns stopped | valid | prisms | prisms per CPU s | CPU s (wall s) |")
    print("| --- | --- | ---: | --- | --- | --- | --- | --- | --- | --- | ---: | ---: | ---: |")
    for c, m, s, b, note in rows:
        if s is None:
            print(f"| {c} | {m} | {note} |")
            continue
        cov = " ".join(f"{t}: {100 * v['full_fraction']:.1f} % / {v['mean_layers']:.1f}" for t, v in s["coverage"].items())
        print(f"| {c} | {m} | {s['wall_faces']} | {cov} | {first_heights(b['features']['first_height_over_requested'])} "
              f"| {s['min_dihedral_deg']:.2f} / {s['min_dihedral_q5']:.2f} | {skews(b['smooth']['column_skew_deg'])} "
              f"| {skews(b['features']['column_skew_deg'])} | {stops(s['stops'])} of {s['columns']} "
              f"| {'yes' if s['valid'] else 'NO (%d)' % s['problems']} | {s['prisms']} "
              f"| {s['prisms_per_cpu_second'] / 1e3:.0f}k | {s['cpu_seconds']:.2f} ({s['seconds']:.2f}) |")

    print("\nBy column class:\n")
    print("| case | mode | column class | columns | full N layers | first height / requested (min / 5 % / median) | skew deg (median / 95 % / max) | first layer: max skew / least possible (deg) | skew above the least possible, all layers (95 % / max) | stops |")
    print("| --- | --- | --- | ---: | ---: | --- | --- | ---: | ---: | --- |")
    for c, m, s, b, note in rows:
        if s is None:
            continue
        for key, name in CLASSES:
            k = b[key]
            if k["columns"] == 0:
                continue
            st = "-" if not k["stops"] else ", ".join(f"{w} {n}" for w, n in sorted(k["stops"].items()))
            print(f"| {c} | {m} | {name} | {k['columns']} | {100 * k['full_fraction']:.1f} % "
                  f"| {first_heights(k['first_height_over_requested'])} | {skews(k['column_skew_deg'])} "
                  f"| {first_vs_bound(k)} | {excess(k)} | {st} |")

    def gap_row(c, m, s):
        if "gap_wedge_deg" not in s:
            return None
        w, t = s["gap_wedge_deg"], s["gap_tet_max_dihedral_deg"]
        if w["count"] == 0 and t["count"] == 0:
            return None
        return f"| {c} | {m} | {w['count']} | {skews(w)} | {t['count']} | {skews(t)} |"

    def volume_row(c, m, s):
        if "volume_tets" not in s:
            return None
        return (f"| {c} | {m} | {s['volume_tets']} | {g(s['volume_mean_ratio_before'])} / {g(s['volume_mean_ratio_min'])} "
                f"| {s['volume_min_dihedral_deg']:.2f} | {s['volume_below_before']} / {s['volume_below_after']} "
                f"| {s['inverted_corner_elements']} |")

    optional_table(rows, gap_row,
                   "Open-ridge gaps, first layer: the angle at the ridge vertex between consecutive columns of a gap"
                   " (the wedge a gap element opens) and the largest dihedral angle of the gap tets:",
                   "| case | mode | gap wedges | wedge deg (median / 95 % / max) | gap tets | max dihedral deg (median / 95 % / max) |",
                   "| --- | --- | ---: | --- | ---: | --- |")
    optional_table(rows, volume_row,
                   "The volume outside the layers (tets outside K, before / after the improvement that follows the"
                   " last layer, below mean ratio 0.2) and layer elements with an inverted corner (written as tets):",
                   "| case | mode | tets outside K | worst mean ratio before / after | min dihedral after (deg) | below 0.2 before / after | prisms, pyramids, hexahedra with an inverted corner |",
                   "| --- | --- | ---: | --- | ---: | --- | ---: |")

    print("\nTargets of issue 5:\n")
    print("| case | mode | coverage (cube, step >= 99 %, m6 >= 97 %) | first height within 5 % (all columns: min-max) | skew <= 45 deg at ridges / corners | skew <= 10 deg smooth | every element valid | restated skew: <= max(45 / 10, least possible + 1) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for c, m, s, b, note in rows:
        if s is None:
            print(f"| {c} | {m} | {note} | | | | | |")
            continue
        print(f"| {c} | {m} | " + " | ".join(targets(c, s, b)) + " |")


if __name__ == "__main__":
    main()
