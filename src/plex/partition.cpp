// A rank's share of a distributed DMPlex as a local Mesh for the operators.
#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

// A tet is frozen when any of its vertices is shared with another rank
// (on an interface face, or touching another partition at an edge/vertex).
void mark_frozen(const detail::LocalView& view, std::vector<char>* tet2frozen) {
  const std::size_t nt = view.tet2tag.size();
  tet2frozen->assign(nt, 0);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k)
      if (view.vert2shared[view.tet2verts[4 * t + k]]) (*tet2frozen)[t] = 1;
}

PetscErrorCode build_local_mesh(const detail::LocalView& view, Mesh* m) {
  PetscFunctionBeginUser;
  PetscCallCXX(*m = Mesh());
  const PetscInt nv = view.vEnd - view.vStart;
  for (PetscInt v = 0; v < nv; ++v) {
    const double* x = &view.vert2coords[3 * v];
    PetscCallCXX(m->add_vertex({x[0], x[1], x[2]}, view.vert2ref[v]));
  }
  for (std::size_t t = 0; t < view.tet2tag.size(); ++t) {
    const PetscInt* e = &view.tet2verts[4 * t];
    PetscCallCXX(m->add_tet(e[0], e[1], e[2], e[3], view.tet2tag[t]));
  }
  for (std::size_t k = 0; k < view.tri2tag.size(); ++k) {
    const PetscInt* e = &view.tri2verts[3 * k];
    PetscCallCXX(m->add_tri(e[0], e[1], e[2], view.tri2tag[k]));
  }
  for (std::size_t k = 0; k < view.edge2tag.size(); ++k)
    PetscCallCXX(m->add_edge(view.edge2verts[2 * k], view.edge2verts[2 * k + 1], view.edge2tag[k]));
  PetscCallCXX(m->build_adjacency());
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode extract_partition_interior(DM dm, PartitionInterior* part) {
  detail::LocalView view;
  IS numbering;
  const PetscInt* gnum;
  PetscFunctionBeginUser;
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscCall(detail::agree(comm, detail::read_local_view(dm, &view)));
  PetscCall(detail::agree(comm, build_local_mesh(view, &part->mesh)));
  PetscCallCXX(mark_frozen(view, &part->tet2frozen));
  PetscCallCXX(part->face2interface = view.face2interface);
  PetscCallCXX(part->vert2owner = view.vert2owner);
  PetscBool layers = PETSC_FALSE;
  PetscCall(DMHasLabel(dm, detail::kLayerLabel, &layers));
  if (layers) PetscCallCXX(part->tet2layer = view.tet2layer);
  else part->tet2layer.clear();
  PetscCall(DMPlexGetVertexNumbering(dm, &numbering));
  PetscCall(ISGetIndices(numbering, &gnum));
  const PetscInt nv = view.vEnd - view.vStart;
  PetscCallCXX(part->vert2global.assign(nv, -1));
  for (PetscInt v = 0; v < nv; ++v) part->vert2global[v] = gnum[v] >= 0 ? gnum[v] : -(gnum[v] + 1);
  PetscCall(ISRestoreIndices(numbering, &gnum));
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
