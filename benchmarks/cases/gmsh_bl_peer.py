#!/usr/bin/python3
"""gmsh peer of benchmarks/sharp_cases.sh: gmsh 4.8's boundary-layer
extrusion of the same wall mesh with the same heights, then gmsh's tet
meshing of the rest of the domain (benchmarks/sharp_peers.sh).

  gmsh_bl_peer.py IN.msh OUT_PREFIX --wall 1 --h0 H --layers 20 --growth 1.2

IN.msh is the tet mesh Lamina starts from (the same wall triangles). The
wall becomes one discrete surface (triangles turned to face the fluid),
gmsh.model.geo.extrudeBoundaryLayer extrudes N layers of one element each
along the mesh normals (cumulative heights h0 (r^k - 1) / (r - 1)),
Recombine (prisms). Two runs:
  layers: the extrusion alone (generate(3) meshes only the layer volumes)
  volume: the extrusion + a tet mesh between the layers' top and the far
          field, rebuilt as a built-in box from the far-field triangles'
          bounding box and mean edge length. Only for a closed wall whose far
          field is a box (cube, fins, saddle); a wall that ends on symmetry
          planes (step, m6) would need the symmetry planes remeshed around
          the layers' lateral faces, which is not done: "not attempted".
Prints one line "RESULT {json}" per run (times, counts, peer_measure).
"""
import argparse, json, sys, time

import numpy as np
import gmsh

sys.path.insert(0, __import__("os").path.dirname(__file__))
import peer_measure as pm  # noqa: E402


def load_case(path, wall_tag):
    gmsh.open(path)
    X, wall, tets, _, _ = pm.read_gmsh(gmsh, wall_tag)
    far = []
    for dim, tag in gmsh.model.getPhysicalGroups(2):
        if tag == wall_tag:
            continue
        for ent in gmsh.model.getEntitiesForPhysicalGroup(dim, tag):
            ets, _, ens = gmsh.model.mesh.getElements(2, ent)
            far += [en.reshape(-1, 3) for t, en in zip(ets, ens) if t == 2]
    far = np.vstack(far).astype(np.int64)
    wall = pm.inward_wall(X, [tuple(map(int, t)) for t in wall], tets.tolist())
    return X, wall, far


def closed(tris):
    from collections import Counter
    c = Counter()
    for t in tris:
        for i in range(3):
            a, b = int(t[i]), int(t[(i + 1) % 3])
            c[(min(a, b), max(a, b))] += 1
    return all(v == 2 for v in c.values())


def far_box(X, far):
    P = X[np.unique(far)]
    lo, hi = P.min(axis=0), P.max(axis=0)
    e = [np.linalg.norm(X[far[:, i]] - X[far[:, (i + 1) % 3]], axis=1) for i in range(3)]
    return lo, hi, float(np.mean(np.concatenate(e)))


def add_box(lo, hi, h):
    g = gmsh.model.geo
    P = [g.addPoint(x, y, z, h) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    edges = {}
    for a in range(8):
        for b in range(a + 1, 8):
            if (a ^ b) in (1, 2, 4):
                edges[(a, b)] = g.addLine(P[a], P[b])
    E = lambda a, b: edges[(a, b)] if (a, b) in edges else -edges[(b, a)]
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return [g.addPlaneSurface([g.addCurveLoop([E(f[i], f[(i + 1) % 4]) for i in range(4)])]) for f in faces]


def run(X, wall, far, o, with_volume):
    gmsh.model.add("peer_volume" if with_volume else "peer_layers")
    s = gmsh.model.addDiscreteEntity(2)
    used = np.unique(wall)
    gmsh.model.mesh.addNodes(2, s, used.tolist(), X[used].ravel().tolist())
    gmsh.model.mesh.addElementsByType(s, 2, [], wall.ravel().tolist())
    gmsh.model.mesh.createTopology()
    T = [o.h0 * (o.growth ** k - 1) / (o.growth - 1) for k in range(1, o.layers + 1)]
    gmsh.option.setNumber("Geometry.ExtrudeReturnLateralEntities", 0)
    walls = gmsh.model.getEntities(2)
    ext = gmsh.model.geo.extrudeBoundaryLayer(walls, [1] * o.layers, T, True)
    gmsh.model.geo.synchronize()
    top = [e[1] for e in ext if e[0] == 2]
    lay = [e[1] for e in ext if e[0] == 3]
    vols = list(lay)
    if with_volume:
        lo, hi, h = far_box(X, far)
        box = add_box(lo, hi, h)
        v = gmsh.model.geo.addVolume([gmsh.model.geo.addSurfaceLoop(box), gmsh.model.geo.addSurfaceLoop(top)])
        gmsh.model.geo.synchronize()
        vols.append(v)
    gmsh.model.addPhysicalGroup(2, [w[1] for w in walls], o.wall)
    gmsh.model.addPhysicalGroup(3, vols, 1)
    c0, t0 = time.process_time(), time.perf_counter()
    err = None
    try:
        gmsh.model.mesh.generate(3)
    except Exception as e:  # gmsh raises on a meshing error
        err = str(e)
    cpu, wall_s = time.process_time() - c0, time.perf_counter() - t0
    Xo, wo, tets, prisms, pyr = pm.read_gmsh(gmsh, o.wall)
    # gmsh renumbers nodes when meshing: take the wall back from the model.
    # Its triangles keep the orientation given (into the fluid); with tets,
    # orient them again from the tets as for the other meshes.
    if len(tets):
        wo = pm.inward_wall(Xo, [tuple(map(int, t)) for t in wo], tets.tolist())
    r = {"run": "volume" if with_volume else "layers", "error": err, "cpu_seconds": cpu, "seconds": wall_s}
    r.update(pm.measure(Xo, wo, tets, prisms, pyr, o.h0, o.layers))
    r.update(pm.bad_jacobians(gmsh))
    r["prisms_per_cpu_second"] = r["prisms"] / cpu if cpu > 0 else 0
    return r


def main():
    a = argparse.ArgumentParser()
    a.add_argument("inp"); a.add_argument("out")
    a.add_argument("--wall", type=int, default=1)
    a.add_argument("--h0", type=float, required=True)
    a.add_argument("--layers", type=int, default=20)
    a.add_argument("--growth", type=float, default=1.2)
    o = a.parse_args()
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.NumThreads", 1)
    X, wall, far = load_case(o.inp, o.wall)
    is_closed = closed(wall)
    for with_volume in (False, True):
        if with_volume and not is_closed:
            print("RESULT " + json.dumps({"run": "volume", "error": "not attempted: the wall is open (ends on "
                                          "symmetry planes)"}), flush=True)
            continue
        r = run(X, wall, far, o, with_volume)
        gmsh.write(f"{o.out}.{r['run']}.msh")
        print("RESULT " + json.dumps(r), flush=True)
    gmsh.finalize()


if __name__ == "__main__":
    sys.exit(main())
