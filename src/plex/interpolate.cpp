// An interpolated tet DMPlex built straight from cell-vertex lists: faces and
// edges found by sorting, not by PETSc's hashing (DMPlexInterpolate took
// 5 s for 584k tets here; this takes a fraction of it). Points and cones
// follow DMPlexInterpolate's arrangement, which the tests check against
// DMPlexInterpolate itself: cells, then vertices, faces and edges; a tet's
// faces and a triangle's edges in PETSc's order; each face and edge oriented
// as its first cell (face) sees it, the others through
// DMPolytopeGetVertexOrientation.
#include <algorithm>
#include <array>
#include <vector>

#include "plex/local.hpp"

namespace lamina::plex::detail {

namespace {

// Positions in a DMPlex tet's vertex cone of the vertices of each of its
// faces, in cone order; and a triangle's edges.
constexpr int kTetFaces[4][3] = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {2, 1, 3}};
constexpr int kTriEdges[3][2] = {{0, 1}, {1, 2}, {2, 0}};

// A sub-entity (face or edge) seen from one parent: sorted vertex key, the
// parent slot that sees it (parent * width + local).
template <int N>
struct Seen {
  std::array<PetscInt, N> key;
  PetscInt slot;
  bool operator<(const Seen& o) const { return key < o.key || (key == o.key && slot < o.slot); }
};

// Numbers the distinct sub-entities of parent2verts (per parent slot: N
// vertices in the parent's order) by their first slot: slot2id per slot,
// id2slot the creating slot of each.
template <int N>
void number(const std::vector<PetscInt>& slot2verts, std::vector<PetscInt>* slot2id, std::vector<PetscInt>* id2slot) {
  const PetscInt nslots = static_cast<PetscInt>(slot2verts.size() / N);
  std::vector<Seen<N>> seen(nslots);
  for (PetscInt s = 0; s < nslots; ++s) {
    for (int i = 0; i < N; ++i) seen[s].key[i] = slot2verts[N * s + i];
    std::sort(seen[s].key.begin(), seen[s].key.end());
    seen[s].slot = s;
  }
  std::sort(seen.begin(), seen.end());
  id2slot->clear();
  for (PetscInt k = 0; k < nslots; ++k)
    if (k == 0 || seen[k].key != seen[k - 1].key) id2slot->push_back(seen[k].slot);
  std::sort(id2slot->begin(), id2slot->end());  // ids in creation order, for locality
  // Each run's creator is its first slot; map the run's slots to the creator's id.
  slot2id->assign(nslots, -1);
  for (PetscInt id = 0; id < static_cast<PetscInt>(id2slot->size()); ++id) (*slot2id)[(*id2slot)[id]] = id;
  PetscInt creator = -1;
  for (PetscInt k = 0; k < nslots; ++k) {
    if (k == 0 || seen[k].key != seen[k - 1].key) creator = seen[k].slot;
    (*slot2id)[seen[k].slot] = (*slot2id)[creator];
  }
}

}  // namespace

PetscErrorCode build_interpolated_tets(DM dm, PetscInt nc, PetscInt nv, const PetscInt cells[]) {
  std::vector<PetscInt> slot2verts, cell2face, face2slot, edge_slots, face2edge, edge2slot;
  PetscFunctionBeginUser;
  // Faces: 4 slots a cell, vertices in the cell's order for that face.
  PetscCallCXX(slot2verts.resize(12 * static_cast<std::size_t>(nc)));
  for (PetscInt c = 0; c < nc; ++c)
    for (int k = 0; k < 4; ++k)
      for (int i = 0; i < 3; ++i) slot2verts[12 * c + 3 * k + i] = cells[4 * c + kTetFaces[k][i]];
  PetscCallCXX(number<3>(slot2verts, &cell2face, &face2slot));
  const PetscInt nf = static_cast<PetscInt>(face2slot.size());
  // Edges: 3 slots a face, vertices in the face's own (creator's) order.
  PetscCallCXX(edge_slots.resize(6 * static_cast<std::size_t>(nf)));
  for (PetscInt f = 0; f < nf; ++f)
    for (int e = 0; e < 3; ++e)
      for (int i = 0; i < 2; ++i) edge_slots[6 * f + 2 * e + i] = slot2verts[3 * face2slot[f] + kTriEdges[e][i]];
  PetscCallCXX(number<2>(edge_slots, &face2edge, &edge2slot));
  const PetscInt ne = static_cast<PetscInt>(edge2slot.size());

  const PetscInt vStart = nc, fStart = nc + nv, eStart = nc + nv + nf;
  PetscCall(DMPlexSetChart(dm, 0, eStart + ne));
  for (PetscInt c = 0; c < nc; ++c) PetscCall(DMPlexSetConeSize(dm, c, 4));
  for (PetscInt f = 0; f < nf; ++f) PetscCall(DMPlexSetConeSize(dm, fStart + f, 3));
  for (PetscInt e = 0; e < ne; ++e) PetscCall(DMPlexSetConeSize(dm, eStart + e, 2));
  PetscCall(DMSetUp(dm));
  PetscSection section;
  PetscInt *cones, *ornts, off;
  PetscCall(DMPlexGetConeSection(dm, &section));
  PetscCall(DMPlexGetCones(dm, &cones));
  PetscCall(DMPlexGetConeOrientations(dm, &ornts));
  for (PetscInt c = 0; c < nc; ++c) {
    PetscCall(PetscSectionGetOffset(section, c, &off));
    for (int k = 0; k < 4; ++k) {
      const PetscInt f = cell2face[4 * c + k];
      const PetscInt* own = &slot2verts[3 * face2slot[f]];
      const PetscInt* seen = &slot2verts[12 * c + 3 * k];
      cones[off + k] = fStart + f;
      ornts[off + k] = 0;
      if (own[0] != seen[0] || own[1] != seen[1] || own[2] != seen[2])
        PetscCall(DMPolytopeGetVertexOrientation(DM_POLYTOPE_TRIANGLE, own, seen, &ornts[off + k]));
    }
  }
  for (PetscInt f = 0; f < nf; ++f) {
    PetscCall(PetscSectionGetOffset(section, fStart + f, &off));
    for (int e = 0; e < 3; ++e) {
      const PetscInt id = face2edge[3 * f + e];
      const PetscInt* own = &edge_slots[2 * edge2slot[id]];
      const PetscInt* seen = &edge_slots[6 * f + 2 * e];
      cones[off + e] = eStart + id;
      ornts[off + e] = own[0] == seen[0] ? 0 : -1;  // a segment seen reversed
    }
  }
  for (PetscInt e = 0; e < ne; ++e) {
    PetscCall(PetscSectionGetOffset(section, eStart + e, &off));
    const PetscInt* own = &edge_slots[2 * edge2slot[e]];
    cones[off] = vStart + own[0];
    cones[off + 1] = vStart + own[1];
    ornts[off] = ornts[off + 1] = 0;
  }
  PetscCall(DMPlexSymmetrize(dm));
  PetscCall(DMPlexStratify(dm));
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex::detail
