"""Measures of a peer's layer mesh, as sharp_cases_bench measures Lamina's
(benchmarks/sharp_peers.sh; run with Debian's /usr/bin/python3, numpy).

measure(X, wall, tets, prisms, pyramids, h0, N) -> dict
  X: node coordinates (n x 3, row = node id), wall: wall triangles (m x 3)
  oriented with their normal into the fluid, tets / prisms / pyramids:
  connectivity in Gmsh order (prism: triangle 0-2, triangle 3-5, i - i+3
  lateral edges).
Columns are followed from each wall node along prism lateral edges. Per
column: layers reached, first height = min over the incident wall faces of
(Q1 - P) . n, over h0. A column is a ridge/corner column when two of its
incident face normals are more than 30 deg apart (the feature angle of
detect_features). Skew: angle of each prism lateral edge to the normal of
the prism triangle it leaves, by the class of its column. Validity: tets
with signed volume <= 0, prisms and pyramids whose corner tets do not all
have one sign.
"""
import numpy as np

FEATURE_COS = np.cos(np.radians(30.0))


def unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def inward_wall(X, tris, tets):
    """Orients wall triangles so that their normal points into the fluid (to the
    fourth vertex of the tet on the face)."""
    opp = {}
    for t in tets:
        for i in range(4):
            f = tuple(sorted((t[(i + 1) % 4], t[(i + 2) % 4], t[(i + 3) % 4])))
            opp[f] = t[i]
    out = []
    for t in tris:
        o = opp.get(tuple(sorted(t)))
        if o is None:
            out.append(t)
            continue
        n = np.cross(X[t[1]] - X[t[0]], X[t[2]] - X[t[0]])
        out.append(t if np.dot(n, X[o] - X[t[0]]) > 0 else (t[0], t[2], t[1]))
    return np.asarray(out, dtype=np.int64)


def dist(v):
    v = np.asarray(v, dtype=float)
    if v.size == 0:
        return None
    q = np.percentile(v, [0, 5, 25, 50, 75, 95, 100])
    return {"count": int(v.size), "min": float(q[0]), "q5": float(q[1]), "median": float(q[3]),
            "q95": float(q[5]), "max": float(q[6])}


def vol6(a, b, c, d):
    return np.einsum("ij,ij->i", b - a, np.cross(c - a, d - a))


def invalid_counts(X, tets, prisms, pyramids):
    bad_tets = 0
    if len(tets):
        T = np.asarray(tets)
        bad_tets = int((vol6(X[T[:, 0]], X[T[:, 1]], X[T[:, 2]], X[T[:, 3]]) <= 0).sum())
    bad_prisms = 0
    if len(prisms):
        P = np.asarray(prisms)
        s = []
        for i in range(3):
            b0, b1, b2, t0 = P[:, i], P[:, (i + 1) % 3], P[:, (i + 2) % 3], P[:, i + 3]
            s.append(vol6(X[b0], X[b1], X[b2], X[t0]))
            t0, t1, t2, b = P[:, i + 3], P[:, (i + 2) % 3 + 3], P[:, (i + 1) % 3 + 3], P[:, i]
            s.append(vol6(X[t0], X[t1], X[t2], X[b]))
        s = np.stack(s, axis=1)
        bad_prisms = int((~((s > 0).all(axis=1) | (s < 0).all(axis=1))).sum())
    bad_pyr = 0
    if len(pyramids):
        Y = np.asarray(pyramids)
        s = np.stack([vol6(X[Y[:, i]], X[Y[:, (i + 1) % 4]], X[Y[:, (i + 2) % 4]], X[Y[:, 4]]) for i in range(4)], axis=1)
        bad_pyr = int((~((s > 0).all(axis=1) | (s < 0).all(axis=1))).sum())
    return bad_tets, bad_prisms, bad_pyr


def measure(X, wall, tets, prisms, pyramids, h0, N):
    X = np.asarray(X, dtype=float)
    wall = np.asarray(wall, dtype=np.int64)
    P = np.asarray(prisms, dtype=np.int64).reshape(-1, 6)
    # lateral edges, undirected
    nbr = {}
    for i in range(3):
        for a, b in zip(P[:, i], P[:, i + 3]):
            nbr.setdefault(int(a), set()).add(int(b))
            nbr.setdefault(int(b), set()).add(int(a))
    fn = unit(np.cross(X[wall[:, 1]] - X[wall[:, 0]], X[wall[:, 2]] - X[wall[:, 0]]))
    v2n = {}
    for t, n in zip(wall, fn):
        for v in t:
            v2n.setdefault(int(v), []).append(n)
    col_of, cls, layers, first = {}, {}, {}, {}
    for w, ns in v2n.items():
        ns = np.asarray(ns)
        ridge = bool((ns @ ns.T).min() < FEATURE_COS)
        cls[w] = ridge
        chain, prev, cur = [w], None, w
        while True:
            nxt = [u for u in nbr.get(cur, ()) if u != prev and u not in chain]
            if len(nxt) != 1:
                break
            prev, cur = cur, nxt[0]
            chain.append(cur)
            if len(chain) > N + 5:
                break
        layers[w] = len(chain) - 1
        for v in chain:
            col_of[v] = w
        if len(chain) > 1:
            first[w] = float((ns @ (X[chain[1]] - X[w])).min() / h0)
    # skew of lateral edges by column class
    sk = {True: [], False: []}
    if len(P):
        for i in range(3):
            a, b = P[:, i], P[:, i + 3]
            n = unit(np.cross(X[P[:, 1]] - X[P[:, 0]], X[P[:, 2]] - X[P[:, 0]]))
            e = unit(X[b] - X[a])
            ang = np.degrees(np.arccos(np.clip(np.abs(np.einsum("ij,ij->i", n, e)), -1, 1)))
            for aa, bb, g in zip(a, b, ang):
                w = col_of.get(int(aa), col_of.get(int(bb)))
                if w is not None:
                    sk[cls[w]].append(g)
    full_faces = sum(1 for t in wall if min(layers[int(v)] for v in t) >= N)
    bt, bp, by = invalid_counts(X, tets, P, pyramids)
    smooth = [w for w in v2n if not cls[w]]
    ridge = [w for w in v2n if cls[w]]
    return {
        "wall_faces": int(len(wall)), "columns": len(v2n), "ridge_columns": len(ridge),
        "full_faces_fraction": full_faces / max(len(wall), 1),
        "mean_layers": float(np.mean([layers[w] for w in v2n])) if v2n else 0.0,
        "columns_without_layer": sum(1 for w in v2n if layers[w] == 0),
        "first_smooth": dist([first[w] for w in smooth if w in first]),
        "first_ridge": dist([first[w] for w in ridge if w in first]),
        "first_all": dist(list(first.values())),
        "skew_smooth": dist(sk[False]), "skew_ridge": dist(sk[True]),
        "tets": int(len(tets)), "prisms": int(len(P)), "pyramids": int(len(pyramids)),
        "bad_tets": bt, "bad_prisms": bp, "bad_pyramids": by,
    }


def bad_jacobians(gmsh):
    """Prisms and pyramids of the current gmsh model whose Jacobian
    determinant is <= 0 at one of their vertices (gmsh's own test)."""
    ref = {6: [0, 0, -1, 1, 0, -1, 0, 1, -1, 0, 0, 1, 1, 0, 1, 0, 1, 1],
           7: [-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0, 0, 0, 1]}
    out = {}
    for t, lc in ref.items():
        tags, _ = gmsh.model.mesh.getElementsByType(t)
        if len(tags) == 0:
            out[t] = 0
            continue
        _, det, _ = gmsh.model.mesh.getJacobians(t, lc)
        det = np.asarray(det).reshape(len(tags), -1)
        out[t] = int((det <= 0).any(axis=1).sum())
    return {"prisms_nonpositive_jacobian": out[6], "pyramids_nonpositive_jacobian": out[7]}


def read_gmsh(gmsh, wall_tag):
    """Nodes (row = tag), wall triangles of physical tag wall_tag, tets,
    prisms, pyramids of the current gmsh model."""
    tags, xyz, _ = gmsh.model.mesh.getNodes()
    X = np.zeros((int(tags.max()) + 1, 3))
    X[tags.astype(np.int64)] = xyz.reshape(-1, 3)
    wall = []
    for ent in gmsh.model.getEntitiesForPhysicalGroup(2, wall_tag):
        ets, _, ens = gmsh.model.mesh.getElements(2, ent)
        for t, en in zip(ets, ens):
            if t == 2:
                wall.append(en.reshape(-1, 3))
    by_type = {}
    ets, _, ens = gmsh.model.mesh.getElements(3)
    for t, en in zip(ets, ens):
        k = {4: 4, 6: 6, 7: 5}.get(int(t))
        if k:
            by_type[int(t)] = en.astype(np.int64).reshape(-1, k)
    empty = lambda k: np.zeros((0, k), dtype=np.int64)
    wall = np.vstack(wall).astype(np.int64) if wall else empty(3)
    return X, wall, by_type.get(4, empty(4)), by_type.get(6, empty(6)), by_type.get(7, empty(5))


def main():
    """peer_measure.py OUT.msh IN.msh --wall 1 --h0 H --layers N: measures a
    peer's output mesh (any format gmsh reads) whose nodes keep the ids of
    the input mesh IN.msh (netgen_bl.py does: points 1..n in input order);
    the wall is oriented from the input's tets. Prints "RESULT {json}"."""
    import argparse, json, gmsh
    a = argparse.ArgumentParser()
    a.add_argument("out"); a.add_argument("inp")
    a.add_argument("--wall", type=int, default=1)
    a.add_argument("--h0", type=float, required=True)
    a.add_argument("--layers", type=int, default=20)
    o = a.parse_args()
    gmsh.initialize(["-noenv"], readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.open(o.inp)
    X0, w0, t0, _, _ = read_gmsh(gmsh, o.wall)
    w0 = inward_wall(X0, [tuple(map(int, t)) for t in w0], t0.tolist())
    gmsh.clear()
    gmsh.open(o.out)
    X, w, tets, prisms, pyr = read_gmsh(gmsh, o.wall)
    jac = bad_jacobians(gmsh)
    gmsh.finalize()
    same = {tuple(sorted(t)) for t in w.tolist()} == {tuple(sorted(t)) for t in w0.tolist()}
    if not same:  # the peer renumbered the wall (Netgen re-attaches it to new points): orient by position
        key = lambda p: tuple(np.round(p, 10))
        pos2in = {key(X0[v]): v for v in np.unique(w0)}
        inward = {tuple(sorted(t)): t for t in w0.tolist()}
        out, unmatched = [], 0
        for t in w.tolist():
            m = [pos2in.get(key(X[v])) for v in t]
            ref = inward.get(tuple(sorted(m))) if None not in m else None
            if ref is None:
                unmatched += 1
                out.append(t)
                continue
            n0 = np.cross(X0[ref[1]] - X0[ref[0]], X0[ref[2]] - X0[ref[0]])
            n = np.cross(X[t[1]] - X[t[0]], X[t[2]] - X[t[0]])
            out.append(t if np.dot(n, n0) > 0 else [t[0], t[2], t[1]])
        w = np.asarray(out, dtype=np.int64)
    r = measure(X, w0 if same else w, tets, prisms, pyr, o.h0, o.layers)
    r.update(jac)
    r["wall_ids_kept"] = same
    r["wall_faces_not_found_in_input"] = 0 if same else unmatched
    print("RESULT " + json.dumps(r), flush=True)


if __name__ == "__main__":
    main()
