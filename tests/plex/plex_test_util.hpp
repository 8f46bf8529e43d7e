// Helpers shared by the DMPlex bridge tests: canonical mesh comparison
// (independent of vertex, tet and triangle order) and label counting.
#pragma once

#include <gtest/gtest.h>
#include <petscdmplex.h>

#include <algorithm>
#include <functional>
#include <array>
#include <map>
#include <set>
#include <utility>
#include <string>
#include <tuple>
#include <vector>

#include "mesh/generate.hpp"
#include "mesh/mesh.hpp"
#include "plex/plex.hpp"

namespace lamina::plex::test {

// Canonical form: vertices sorted by coordinates; elements as sorted tuples of
// canonical vertex ids plus tag, sorted.
struct Canonical {
  std::vector<Vec3> points;
  std::vector<std::array<Index, 5>> tets;  // 4 sorted ids + tag
  std::vector<std::array<Index, 4>> tris;  // 3 sorted ids + tag
  std::vector<std::array<Index, 3>> edges; // 2 sorted ids + tag
  std::vector<Index> refs;                 // vertex references in canonical order
};

inline Canonical canonical(const Mesh& m) {
  Canonical c;
  const Index nv = m.num_verts();
  std::vector<Index> order(nv);
  for (Index v = 0; v < nv; ++v) order[v] = v;
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return m.point(a) < m.point(b); });
  std::vector<Index> rank(nv);
  for (Index k = 0; k < nv; ++k) {
    rank[order[k]] = k;
    c.points.push_back(m.point(order[k]));
    c.refs.push_back(m.vert2ref.empty() ? 0 : m.vert2ref[order[k]]);
  }
  for (Index k = 0; k < m.num_edges(); ++k) {
    std::array<Index, 3> e{rank[m.edge2verts[2 * k]], rank[m.edge2verts[2 * k + 1]], m.edge2tag[k]};
    std::sort(e.begin(), e.begin() + 2);
    c.edges.push_back(e);
  }
  std::sort(c.edges.begin(), c.edges.end());
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    std::array<Index, 5> e{rank[m.tet(t)[0]], rank[m.tet(t)[1]], rank[m.tet(t)[2]], rank[m.tet(t)[3]], m.tet2tag[t]};
    std::sort(e.begin(), e.begin() + 4);
    c.tets.push_back(e);
  }
  for (Index k = 0; k < m.num_tris(); ++k) {
    std::array<Index, 4> e{rank[m.tri(k)[0]], rank[m.tri(k)[1]], rank[m.tri(k)[2]], m.tri2tag[k]};
    std::sort(e.begin(), e.begin() + 3);
    c.tris.push_back(e);
  }
  std::sort(c.tets.begin(), c.tets.end());
  std::sort(c.tris.begin(), c.tris.end());
  return c;
}

// "" when a and b have the same canonical content, else the first difference.
inline std::string canonical_difference(const Mesh& a, const Mesh& b) {
  const Canonical ca = canonical(a), cb = canonical(b);
  if (ca.points.size() != cb.points.size())
    return "vertex counts " + std::to_string(ca.points.size()) + " vs " + std::to_string(cb.points.size());
  if (ca.points != cb.points) return "vertex coordinates differ";
  if (ca.tets.size() != cb.tets.size()) return "tet counts " + std::to_string(ca.tets.size()) + " vs " + std::to_string(cb.tets.size());
  if (ca.tets != cb.tets) return "tets (vertex sets or tags) differ";
  if (ca.tris.size() != cb.tris.size()) return "triangle counts " + std::to_string(ca.tris.size()) + " vs " + std::to_string(cb.tris.size());
  if (ca.tris != cb.tris) return "triangles (vertex sets or tags) differ";
  if (ca.edges != cb.edges) return "edges differ (" + std::to_string(ca.edges.size()) + " vs " + std::to_string(cb.edges.size()) + ")";
  if (ca.refs != cb.refs) return "vertex references differ";
  return "";
}

// generate_box(n) over the unit cube plus vertex references (1 on x = 0,
// 2 on x = 1) and the 12 box edges as feature edges (tag = 1 + index of the
// axis they run along), each edge stored lower vertex first.
inline Mesh decorated_box(int n) {
  Mesh m = generate_box(n);
  auto planes = [&](Index v) {
    const Vec3 p = m.point(v);
    int mask = 0;
    for (int d = 0; d < 3; ++d) mask |= (p[d] == 0.0 ? 1 : 0) << (2 * d) | (p[d] == 1.0 ? 1 : 0) << (2 * d + 1);
    return mask;
  };
  for (Index v = 0; v < m.num_verts(); ++v) {
    const Vec3 p = m.point(v);
    m.vert2ref[v] = p[0] == 0.0 ? 1 : (p[0] == 1.0 ? 2 : 0);
  }
  std::set<std::pair<Index, Index>> edges;
  for (Index k = 0; k < m.num_tris(); ++k)
    for (int j = 0; j < 3; ++j) {
      const Index a = m.tri(k)[j], b = m.tri(k)[(j + 1) % 3];
      const int common = planes(a) & planes(b);
      if (__builtin_popcount(common) == 2) edges.insert({std::min(a, b), std::max(a, b)});
    }
  for (const auto& [a, b] : edges) {
    int axis = 0;
    for (int d = 0; d < 3; ++d)
      if (m.point(a)[d] != m.point(b)[d]) axis = d;
    m.add_edge(a, b, 1 + axis);
  }
  return m;
}

// Splits live tet t at its centroid into 4 positively oriented tets (same
// tag); returns the new vertex. Adjacency is not rebuilt.
inline Index split_tet(Mesh& m, Index t) {
  const Index* v = m.tet(t);
  const Index a = v[0], b = v[1], c = v[2], d = v[3];
  const Index tag = m.tet2tag[t];
  Vec3 g{0, 0, 0};
  for (Index w : {a, b, c, d})
    for (int k = 0; k < 3; ++k) g[k] += 0.25 * m.point(w)[k];
  m.remove_tet(t);
  const Index p = m.add_vertex(g);
  // Outward faces (b,c,d), (a,d,c), (a,b,d), (a,c,b) reversed, apex p inside.
  m.add_tet(c, b, d, p, tag);
  m.add_tet(d, a, c, p, tag);
  m.add_tet(b, a, d, p, tag);
  m.add_tet(c, a, b, p, tag);
  return p;
}

// Triangle count per tag of a mesh.
inline std::map<Index, Index> tri_tag_counts(const Mesh& m) {
  std::map<Index, Index> counts;
  for (Index k = 0; k < m.num_tris(); ++k) ++counts[m.tri2tag[k]];
  return counts;
}

// Stratum sizes of a label, summed over the ranks of the DM (collective;
// the value set is the union over ranks).
inline std::map<PetscInt, PetscInt> global_stratum_sizes(DM dm, const char* name) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  std::map<PetscInt, PetscInt> out;
  DMLabel label = nullptr;
  DMGetLabel(dm, name, &label);
  std::vector<PetscInt> values;
  if (label) {
    IS is;
    DMLabelGetValueIS(label, &is);
    PetscInt n;
    const PetscInt* v;
    ISGetLocalSize(is, &n);
    ISGetIndices(is, &v);
    values.assign(v, v + n);
    ISRestoreIndices(is, &v);
    ISDestroy(&is);
  }
  // Union of values: every rank contributes up to 64 values (enough for tests).
  int size;
  MPI_Comm_size(comm, &size);
  std::vector<PetscInt> mine(64, -1), all(64 * size);
  std::copy(values.begin(), values.begin() + std::min<std::size_t>(values.size(), 64), mine.begin());
  MPI_Allgather(mine.data(), 64, MPIU_INT, all.data(), 64, MPIU_INT, comm);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  for (PetscInt value : all) {
    if (value < 0) continue;
    PetscInt local = 0, total = 0;
    if (label) DMLabelGetStratumSize(label, value, &local);
    MPI_Allreduce(&local, &total, 1, MPIU_INT, MPI_SUM, comm);
    out[value] = total;
  }
  return out;
}

inline int comm_rank() {
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  return rank;
}

// m read on rank 0 (the others pass nothing) and distributed with overlap 0.
inline DM distributed_from_root(const Mesh& m) {
  DM serial = nullptr, dist = nullptr;
  const Mesh empty;
  EXPECT_EQ(mesh_to_dmplex(PETSC_COMM_WORLD, comm_rank() == 0 ? m : empty, &serial), 0);
  EXPECT_EQ(DMPlexDistribute(serial, 0, nullptr, &dist), 0);
  EXPECT_NE(dist, nullptr);
  DMDestroy(&serial);
  return dist;
}

// All of PETSc's consistency checks on dm; 0 when every one passes.
inline PetscErrorCode check_dm(DM dm) {
  PetscErrorCode ierr = PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  if (!ierr) ierr = DMPlexCheckSymmetry(dm);
  if (!ierr) ierr = DMPlexCheckSkeleton(dm, 0);
  if (!ierr) ierr = DMPlexCheckFaces(dm, 0);
  if (!ierr) ierr = DMPlexCheckGeometry(dm);
  PetscSF sf;
  if (!ierr) ierr = DMGetPointSF(dm, &sf);
  if (!ierr) ierr = DMPlexCheckPointSF(dm, sf, PETSC_FALSE);
  PetscPopErrorHandler();
  return ierr;
}

// A vertex field set from the coordinates by f (plex::create_vertex_field).
inline Vec vertex_field(DM dm, PetscInt components, const std::function<void(const double*, double*)>& f) {
  Vec v = nullptr;
  EXPECT_EQ(create_vertex_field(dm, components, f, &v), 0);
  return v;
}

}  // namespace lamina::plex::test
