// Rebuilding one distributed DMPlex from every rank's (changed) partition.
//
// Numbering: every rank keeps the vertices it owns (old owned vertices still
// in use or requested by another rank, plus its new vertices) and numbers
// them contiguously after the blocks of lower ranks (MPI_Exscan). That is the
// ownership layout DMPlexCreateFromCellListParallelPetsc expects, so no
// coordinates move; ranks only ask the owners of their ghost vertices for the
// new numbers (two MPI_Alltoallv exchanges).
#include <algorithm>
#include <unordered_map>
#include <vector>

#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

struct Renumbering {
  std::vector<char> owned;          // per local vertex
  std::vector<char> used;           // referenced by a live local tet
  std::vector<PetscInt> new_gid;    // per local vertex, -1 when dropped
  std::vector<PetscReal> owned_coords;  // in new-gid order
  PetscInt num_owned = 0, num_global = 0;
};

// Ghost requests: old global numbers sent to their owners.
struct Requests {
  std::vector<int> send_counts, recv_counts, send_displs, recv_displs;
  std::vector<PetscInt> send, recv;  // old gids
  std::vector<Index> send_vert;      // local vertex of each sent request
};

PetscErrorCode exchange_requests(MPI_Comm comm, const PartitionInterior& part, const Renumbering& rn, Requests* rq) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  const Index nv = part.mesh.num_verts();
  std::vector<std::vector<Index>> by_rank(size);
  Index bad = kInvalid;
  for (Index v = 0; v < nv; ++v) {
    if (rn.owned[v] || !rn.used[v]) continue;
    const int o = part.vert2owner[v];
    if (o < 0 || o >= size) bad = v;
    else PetscCallCXX(by_rank[o].push_back(v));
  }
  auto owner_error = [&]() -> PetscErrorCode {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "local vertex %d has invalid owner rank %d", (int)bad, part.vert2owner[bad]);
  };
  PetscCall(detail::agree(comm, bad == kInvalid ? 0 : owner_error()));
  rq->send_counts.assign(size, 0);
  rq->send_displs.assign(size, 0);
  rq->recv_counts.assign(size, 0);
  rq->recv_displs.assign(size, 0);
  for (int r = 0; r < size; ++r) {
    rq->send_counts[r] = static_cast<int>(by_rank[r].size());
    for (Index v : by_rank[r]) {
      rq->send_vert.push_back(v);
      rq->send.push_back(part.vert2global[v]);
    }
  }
  PetscCallMPI(MPI_Alltoall(rq->send_counts.data(), 1, MPI_INT, rq->recv_counts.data(), 1, MPI_INT, comm));
  int ns = 0, nr = 0;
  for (int r = 0; r < size; ++r) {
    rq->send_displs[r] = ns;
    rq->recv_displs[r] = nr;
    ns += rq->send_counts[r];
    nr += rq->recv_counts[r];
  }
  PetscCallCXX(rq->recv.assign(nr, -1));
  PetscCallMPI(MPI_Alltoallv(rq->send.data(), rq->send_counts.data(), rq->send_displs.data(), MPIU_INT, rq->recv.data(),
                             rq->recv_counts.data(), rq->recv_displs.data(), MPIU_INT, comm));
  PetscFunctionReturn(0);
}

// Numbers the kept owned vertices and answers the ghost requests.
PetscErrorCode number_owned(MPI_Comm comm, const PartitionInterior& part, Renumbering* rn, Requests* rq) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  const Index nv = part.mesh.num_verts();
  std::unordered_map<PetscInt, Index> old2local;
  for (Index v = 0; v < nv; ++v)
    if (rn->owned[v] && v < (Index)part.vert2global.size() && part.vert2global[v] >= 0) old2local[part.vert2global[v]] = v;
  std::vector<char> keep(rn->used);
  PetscInt missing = -1;
  for (std::size_t k = 0; k < rq->recv.size(); ++k) {
    auto it = old2local.find(rq->recv[k]);
    if (it == old2local.end()) missing = rq->recv[k];
    else keep[it->second] = 1;
  }
  auto missing_error = [&]() -> PetscErrorCode {
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "rank %d: global vertex %" PetscInt_FMT " is requested by another rank but not owned here", rank, missing);
  };
  PetscCall(detail::agree(comm, missing < 0 ? 0 : missing_error()));
  PetscInt count = 0, offset = 0;
  for (Index v = 0; v < nv; ++v) count += (rn->owned[v] && keep[v]) ? 1 : 0;
  PetscCallMPI(MPI_Exscan(&count, &offset, 1, MPIU_INT, MPI_SUM, comm));
  if (rank == 0) offset = 0;
  PetscCallMPI(MPI_Allreduce(&count, &rn->num_global, 1, MPIU_INT, MPI_SUM, comm));
  rn->num_owned = count;
  rn->new_gid.assign(nv, -1);
  PetscInt next = offset;
  for (Index v = 0; v < nv; ++v) {
    if (!rn->owned[v] || !keep[v]) continue;
    rn->new_gid[v] = next++;
    const Vec3 p = part.mesh.point(v);
    PetscCallCXX(rn->owned_coords.insert(rn->owned_coords.end(), p.begin(), p.end()));
  }
  for (auto& g : rq->recv) g = rn->new_gid[old2local[g]];
  PetscFunctionReturn(0);
}

PetscErrorCode answer_requests(MPI_Comm comm, Requests* rq, Renumbering* rn) {
  std::vector<PetscInt> answers(rq->send.size(), -1);
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Alltoallv(rq->recv.data(), rq->recv_counts.data(), rq->recv_displs.data(), MPIU_INT, answers.data(),
                             rq->send_counts.data(), rq->send_displs.data(), MPIU_INT, comm));
  for (std::size_t k = 0; k < answers.size(); ++k) rn->new_gid[rq->send_vert[k]] = answers[k];
  PetscFunctionReturn(0);
}

PetscErrorCode renumber(MPI_Comm comm, const PartitionInterior& part, Renumbering* rn) {
  PetscMPIInt rank;
  Requests rq;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  const Mesh& m = part.mesh;
  const Index nv = m.num_verts();
  rn->owned.assign(nv, 0);
  rn->used.assign(nv, 0);
  for (Index v = 0; v < nv; ++v) {
    const bool fresh = v >= (Index)part.vert2global.size() || part.vert2global[v] < 0;
    const bool mine = v >= (Index)part.vert2owner.size() || part.vert2owner[v] == rank;
    rn->owned[v] = (fresh || mine) ? 1 : 0;
  }
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t))
      for (int k = 0; k < 4; ++k) rn->used[m.tet(t)[k]] = 1;
  PetscCall(exchange_requests(comm, part, *rn, &rq));
  PetscCall(number_owned(comm, part, rn, &rq));
  PetscCall(answer_requests(comm, &rq, rn));
  PetscFunctionReturn(0);
}

// "Cell Sets" on cells (in input order) and "Face Sets" on boundary faces.
PetscErrorCode rebuild_labels(DM dm, const Mesh& m, const std::vector<PetscInt>& live_tets, const std::vector<PetscInt>& sorted_gids,
                              const Renumbering& rn, const std::vector<int>* tet2layer) {
  PetscInt cStart, cEnd, vStart, vEnd;
  PetscFunctionBeginUser;
  PetscCall(DMCreateLabel(dm, "Cell Sets"));
  PetscCall(DMCreateLabel(dm, "Face Sets"));
  PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCheck(cEnd - cStart == (PetscInt)live_tets.size() && vEnd - vStart == (PetscInt)sorted_gids.size(), PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "rebuilt DM has %" PetscInt_FMT " cells and %" PetscInt_FMT " vertices, expected %d and %d", cEnd - cStart, vEnd - vStart,
             (int)live_tets.size(), (int)sorted_gids.size());
  for (std::size_t c = 0; c < live_tets.size(); ++c)
    PetscCall(DMSetLabelValue(dm, "Cell Sets", cStart + (PetscInt)c, m.tet2tag.empty() ? 0 : m.tet2tag[live_tets[c]]));
  if (tet2layer) {
    PetscCall(DMCreateLabel(dm, detail::kLayerLabel));
    for (std::size_t c = 0; c < live_tets.size(); ++c) {
      const PetscInt t = live_tets[c];
      const int layer = t < static_cast<PetscInt>(tet2layer->size()) ? (*tet2layer)[t] : -1;
      if (layer >= 0) PetscCall(DMSetLabelValue(dm, detail::kLayerLabel, cStart + (PetscInt)c, layer));
    }
  }
  auto point_of = [&](Index v) {
    return vStart + static_cast<PetscInt>(std::lower_bound(sorted_gids.begin(), sorted_gids.end(), rn.new_gid[v]) - sorted_gids.begin());
  };
  for (Index k = 0; k < m.num_tris(); ++k) {
    const Index* v = m.tri(k);
    const PetscInt pts[3] = {point_of(v[0]), point_of(v[1]), point_of(v[2])};
    PetscCall(detail::label_join(dm, "Face Sets", 3, pts, m.tri2tag[k]));
  }
  for (Index k = 0; k < m.num_edges(); ++k) {
    const PetscInt pts[2] = {point_of(m.edge2verts[2 * k]), point_of(m.edge2verts[2 * k + 1])};
    PetscCall(detail::label_join(dm, "Edge Sets", 2, pts, m.edge2tag[k]));
  }
  for (Index v = 0; v < m.num_verts() && v < (Index)m.vert2ref.size(); ++v)
    if (m.vert2ref[v] != 0 && rn.new_gid[v] >= 0 && std::binary_search(sorted_gids.begin(), sorted_gids.end(), rn.new_gid[v]))
      PetscCall(DMSetLabelValue(dm, "Vertex Sets", point_of(v), m.vert2ref[v]));
  PetscFunctionReturn(0);
}

// Checks that the rebuilt DM's local vertex i is the vertex with the i-th
// smallest global number (PETSc sorts the cells' global ids).
PetscErrorCode check_vertex_order(DM dm, const Mesh& m, const std::vector<PetscInt>& sorted_gids, const Renumbering& rn) {
  PetscFunctionBeginUser;
  std::unordered_map<PetscInt, Index> gid2local;
  for (Index v = 0; v < m.num_verts(); ++v)
    if (rn.new_gid[v] >= 0) gid2local[rn.new_gid[v]] = v;
  PetscInt vStart, vEnd;
  Vec coords;
  PetscSection section;
  const PetscScalar* x;
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(DMGetCoordinatesLocal(dm, &coords));
  PetscCall(DMGetCoordinateSection(dm, &section));
  PetscCall(VecGetArrayRead(coords, &x));
  for (PetscInt i = 0; i < vEnd - vStart; ++i) {
    PetscInt off;
    PetscCall(PetscSectionGetOffset(section, vStart + i, &off));
    const Vec3 p = m.point(gid2local[sorted_gids[i]]);
    PetscCheck(x[off] == p[0] && x[off + 1] == p[1] && x[off + 2] == p[2], PETSC_COMM_SELF, PETSC_ERR_PLIB,
               "rebuilt vertex %" PetscInt_FMT " (global %" PetscInt_FMT ") has unexpected coordinates", i, sorted_gids[i]);
  }
  PetscCall(VecRestoreArrayRead(coords, &x));
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode rebuild_distributed(MPI_Comm comm, const PartitionInterior& part, DM* dm) {
  Renumbering rn;
  std::vector<PetscInt> cells, live, sorted_gids;
  PetscSF vertexSF = nullptr;
  PetscFunctionBeginUser;
  *dm = nullptr;
  PetscCall(renumber(comm, part, &rn));
  const Mesh& m = part.mesh;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const Index* v = m.tet(t);
    PetscCallCXX(live.push_back(t));
    // Swap the first two vertices: DMPlex wants the opposite orientation.
    PetscCallCXX(cells.insert(cells.end(), {rn.new_gid[v[1]], rn.new_gid[v[0]], rn.new_gid[v[2]], rn.new_gid[v[3]]}));
  }
  const bool numbered = std::all_of(cells.begin(), cells.end(), [](PetscInt g) { return g >= 0; });
  auto numbering_error = []() -> PetscErrorCode { SETERRQ(PETSC_COMM_SELF, PETSC_ERR_PLIB, "a live tet references a vertex without a global number"); };
  PetscCall(detail::agree(comm, numbered ? 0 : numbering_error()));
  PetscCallCXX(sorted_gids = cells);
  std::sort(sorted_gids.begin(), sorted_gids.end());
  sorted_gids.erase(std::unique(sorted_gids.begin(), sorted_gids.end()), sorted_gids.end());
  PetscCall(DMPlexCreateFromCellListParallelPetsc(comm, 3, (PetscInt)live.size(), rn.num_owned, rn.num_global, 4, PETSC_TRUE, cells.data(), 3,
                                                  rn.owned_coords.data(), &vertexSF, nullptr, dm));
  PetscCall(PetscSFDestroy(&vertexSF));
  PetscCall(PetscObjectSetName((PetscObject)*dm, "lamina"));
  // The layer label on every rank when any rank carries an index.
  int mine = part.tet2layer.empty() ? 0 : 1, layers = 0;
  PetscCallMPI(MPI_Allreduce(&mine, &layers, 1, MPI_INT, MPI_MAX, comm));
  PetscErrorCode ierr = check_vertex_order(*dm, m, sorted_gids, rn);
  if (!ierr) ierr = rebuild_labels(*dm, m, live, sorted_gids, rn, layers ? &part.tet2layer : nullptr);
  int failed = ierr != 0 ? 1 : 0, any = 0;
  PetscCallMPI(MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, comm));
  // No half-labelled DM on any rank; a failing destroy must not skip the
  // agreement below, where the other ranks wait.
  if (any) {
    const PetscErrorCode destroyed = DMDestroy(dm);
    if (!ierr) ierr = destroyed;
  }
  PetscCall(detail::agree(comm, ierr));
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
