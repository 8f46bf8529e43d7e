// Mesh <-> DMPlex: serial build on rank 0, gather of a (distributed) DM.
#include <algorithm>
#include <utility>
#include <vector>

#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

// This rank's contribution in global vertex numbers.
struct Contribution {
  std::vector<PetscInt> vert_gids;   // owned vertices
  std::vector<double> vert_coords;   // stride 3
  std::vector<PetscInt> vert_refs;   // "Vertex Sets" of the owned vertices
  std::vector<PetscInt> edges;       // stride 3: 2 gids (lower first) + tag, owned edges
  std::vector<PetscInt> tets;        // stride 6: 4 gids + tag + layer (-1: none)
  std::vector<PetscInt> tris;        // stride 4: 3 gids + tag
};

PetscErrorCode contribution(DM dm, Contribution* out) {
  detail::LocalView view;
  IS numbering;
  const PetscInt* gnum;
  PetscFunctionBeginUser;
  PetscCall(detail::agree(PetscObjectComm((PetscObject)dm), detail::read_local_view(dm, &view)));
  PetscCall(DMPlexGetVertexNumbering(dm, &numbering));
  PetscCall(ISGetIndices(numbering, &gnum));
  const PetscInt nv = view.vEnd - view.vStart;
  std::vector<PetscInt> gid(nv);
  for (PetscInt v = 0; v < nv; ++v) {
    gid[v] = gnum[v] >= 0 ? gnum[v] : -(gnum[v] + 1);
    if (gnum[v] < 0) continue;
    out->vert_gids.push_back(gnum[v]);
    for (int d = 0; d < 3; ++d) out->vert_coords.push_back(view.vert2coords[3 * v + d]);
    out->vert_refs.push_back(view.vert2ref[v]);
  }
  PetscCall(ISRestoreIndices(numbering, &gnum));
  for (std::size_t t = 0; t < view.tet2tag.size(); ++t) {
    for (int k = 0; k < 4; ++k) out->tets.push_back(gid[view.tet2verts[4 * t + k]]);
    out->tets.push_back(view.tet2tag[t]);
    out->tets.push_back(view.tet2layer[t]);
  }
  for (std::size_t k = 0; k < view.tri2tag.size(); ++k) {
    for (int j = 0; j < 3; ++j) out->tris.push_back(gid[view.tri2verts[3 * k + j]]);
    out->tris.push_back(view.tri2tag[k]);
  }
  for (std::size_t k = 0; k < view.edge2tag.size(); ++k) {
    if (!view.edge2owned[k]) continue;
    const PetscInt a = gid[view.edge2verts[2 * k]], b = gid[view.edge2verts[2 * k + 1]];
    out->edges.insert(out->edges.end(), {std::min(a, b), std::max(a, b), view.edge2tag[k]});
  }
  PetscFunctionReturn(0);
}

PetscErrorCode assemble_on_root(const Contribution& all, Mesh* m, std::vector<int>* tet2layer) {
  PetscFunctionBeginUser;
  const std::size_t nv = all.vert_gids.size();
  std::vector<double> coords(3 * nv, 0.0);
  std::vector<Index> refs(nv, 0);
  std::vector<char> seen(nv, 0);
  for (std::size_t k = 0; k < nv; ++k) {
    const PetscInt g = all.vert_gids[k];
    PetscCheck(g >= 0 && g < (PetscInt)nv && !seen[g], PETSC_COMM_SELF, PETSC_ERR_PLIB, "global vertex number %" PetscInt_FMT " out of range or owned twice", g);
    seen[g] = 1;
    for (int d = 0; d < 3; ++d) coords[3 * g + d] = all.vert_coords[3 * k + d];
    refs[g] = all.vert_refs[k];
  }
  for (std::size_t g = 0; g < nv; ++g) PetscCallCXX(m->add_vertex({coords[3 * g], coords[3 * g + 1], coords[3 * g + 2]}, refs[g]));
  bool layers = false;
  for (std::size_t t = 0; t < all.tets.size() / 6; ++t) {
    const PetscInt* e = &all.tets[6 * t];
    PetscCallCXX(m->add_tet(e[0], e[1], e[2], e[3], e[4]));
    layers = layers || e[5] >= 0;
  }
  if (tet2layer && layers) {
    PetscCallCXX(tet2layer->resize(all.tets.size() / 6));
    for (std::size_t t = 0; t < tet2layer->size(); ++t) (*tet2layer)[t] = static_cast<int>(all.tets[6 * t + 5]);
  }
  for (std::size_t k = 0; k < all.tris.size() / 4; ++k) {
    const PetscInt* e = &all.tris[4 * k];
    PetscCallCXX(m->add_tri(e[0], e[1], e[2], e[3]));
  }
  for (std::size_t k = 0; k < all.edges.size() / 3; ++k) PetscCallCXX(m->add_edge(all.edges[3 * k], all.edges[3 * k + 1], all.edges[3 * k + 2]));
  PetscCallCXX(m->build_adjacency());
  PetscFunctionReturn(0);
}

// Rank 0's labels of m on the serial dm: Face Sets, Vertex Sets, Edge Sets.
PetscErrorCode label_root_mesh(DM dm, const Mesh& m) {
  PetscInt vStart, vEnd;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  for (Index k = 0; k < m.num_tris(); ++k) {
    const Index* v = m.tri(k);
    const PetscInt pts[3] = {vStart + v[0], vStart + v[1], vStart + v[2]};
    PetscCall(detail::label_join(dm, "Face Sets", 3, pts, m.tri2tag.empty() ? 0 : m.tri2tag[k]));
  }
  for (Index k = 0; k < m.num_edges(); ++k) {
    const PetscInt pts[2] = {vStart + m.edge2verts[2 * k], vStart + m.edge2verts[2 * k + 1]};
    PetscCall(detail::label_join(dm, "Edge Sets", 2, pts, m.edge2tag.empty() ? 0 : m.edge2tag[k]));
  }
  for (Index v = 0; v < static_cast<Index>(m.vert2ref.size()) && v < m.num_verts(); ++v)
    if (m.vert2ref[v] != 0) PetscCall(DMSetLabelValue(dm, "Vertex Sets", vStart + v, m.vert2ref[v]));
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode mesh_to_dmplex(MPI_Comm comm, const Mesh& m, DM* dm, const std::vector<int>* tet2layer) {
  PetscMPIInt rank;
  std::vector<PetscInt> cells, tags, layers;
  std::vector<PetscReal> coords;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscInt nv = 0;
  if (rank == 0) {
    nv = m.num_verts();
    PetscCallCXX(coords.assign(m.vert2coords.begin(), m.vert2coords.end()));
    for (Index t = 0; t < m.num_tet_slots(); ++t) {
      if (!m.tet_alive(t)) continue;
      const Index* v = m.tet(t);
      // Swap the first two vertices: DMPlex wants the opposite orientation.
      PetscCallCXX(cells.insert(cells.end(), {v[1], v[0], v[2], v[3]}));
      PetscCallCXX(tags.push_back(m.tet2tag.empty() ? 0 : m.tet2tag[t]));
      if (tet2layer && !tet2layer->empty())
        PetscCallCXX(layers.push_back(t < static_cast<Index>(tet2layer->size()) ? (*tet2layer)[t] : -1));
    }
  }
  // Rank 0 decides whether the DM gets the layer label.
  int with_layers = layers.empty() ? 0 : 1;
  PetscCallMPI(MPI_Bcast(&with_layers, 1, MPI_INT, 0, comm));
  const PetscInt nc = static_cast<PetscInt>(tags.size());
  // Interpolated by our own face and edge numbering (the same DM as
  // DMPlexCreateFromCellListPetsc with interpolation, 5x faster).
  PetscCall(DMCreate(comm, dm));
  PetscCall(DMSetType(*dm, DMPLEX));
  PetscCall(DMSetDimension(*dm, 3));
  PetscCall(detail::build_interpolated_tets(*dm, nc, nv, cells.data()));
  PetscCall(DMPlexBuildCoordinatesFromCellList(*dm, 3, coords.data()));
  PetscCall(PetscObjectSetName((PetscObject)*dm, "lamina"));
  PetscCall(DMCreateLabel(*dm, "Cell Sets"));
  PetscCall(DMCreateLabel(*dm, "Face Sets"));
  PetscCall(DMCreateLabel(*dm, "Edge Sets"));
  PetscCall(DMCreateLabel(*dm, "Vertex Sets"));
  PetscInt cStart, cEnd;
  PetscCall(DMPlexGetHeightStratum(*dm, 0, &cStart, &cEnd));
  for (PetscInt c = 0; c < nc; ++c) PetscCall(DMSetLabelValue(*dm, "Cell Sets", cStart + c, tags[c]));
  if (with_layers) {
    PetscCall(DMCreateLabel(*dm, detail::kLayerLabel));
    for (PetscInt c = 0; c < static_cast<PetscInt>(layers.size()); ++c)
      if (layers[c] >= 0) PetscCall(DMSetLabelValue(*dm, detail::kLayerLabel, cStart + c, layers[c]));
  }
  const PetscErrorCode ierr = rank == 0 ? label_root_mesh(*dm, m) : 0;
  PetscCall(detail::agree(comm, ierr));
  PetscFunctionReturn(0);
}

PetscErrorCode dmplex_to_mesh(DM dm, Mesh* m, std::vector<int>* tet2layer) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscMPIInt rank;
  Contribution mine, all;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(contribution(dm, &mine));
  PetscCall(detail::gather_to_root(comm, mine.vert_gids, &all.vert_gids));
  PetscCall(detail::gather_to_root(comm, mine.vert_coords, &all.vert_coords));
  PetscCall(detail::gather_to_root(comm, mine.tets, &all.tets));
  PetscCall(detail::gather_to_root(comm, mine.tris, &all.tris));
  PetscCall(detail::gather_to_root(comm, mine.vert_refs, &all.vert_refs));
  PetscCall(detail::gather_to_root(comm, mine.edges, &all.edges));
  PetscCallCXX(*m = Mesh());
  if (tet2layer) tet2layer->clear();
  const PetscErrorCode ierr = rank == 0 ? assemble_on_root(all, m, tet2layer) : 0;
  PetscCall(detail::agree(comm, ierr));
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
