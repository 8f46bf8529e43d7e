// Rank 0's mesh and fields copied to every rank: a background that each
// rank's local operators query (a metric field to interpolate).
#include <mpi.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

template <typename T>
PetscErrorCode bcast_vector(MPI_Comm comm, std::vector<T>* v) {
  PetscFunctionBeginUser;
  std::int64_t n = static_cast<std::int64_t>(v->size());
  PetscCallMPI(MPI_Bcast(&n, 1, MPI_INT64_T, 0, comm));
  PetscCallCXX(v->resize(static_cast<std::size_t>(n)));
  // MPI counts are int: send in chunks.
  constexpr std::int64_t kChunk = std::int64_t{1} << 30;
  for (std::int64_t at = 0; at < n; at += kChunk) {
    const int count = static_cast<int>(std::min(kChunk, n - at));
    PetscCallMPI(MPI_Bcast(v->data() + at, count, detail::mpi_type<T>(), 0, comm));
  }
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode broadcast_field(MPI_Comm comm, std::vector<double>* values) {
  PetscFunctionBeginUser;
  PetscCall(bcast_vector(comm, values));
  PetscFunctionReturn(0);
}

PetscErrorCode broadcast_mesh(MPI_Comm comm, Mesh* m) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::vector<double> coords;
  std::vector<Index> refs, tets, tet_tags, tris, tri_tags, edges, edge_tags;
  if (rank == 0) {
    PetscCallCXX(coords = m->vert2coords);
    PetscCallCXX(refs = m->vert2ref);
    for (Index t = 0; t < m->num_tet_slots(); ++t) {
      if (!m->tet_alive(t)) continue;
      PetscCallCXX(tets.insert(tets.end(), m->tet(t), m->tet(t) + 4));
      PetscCallCXX(tet_tags.push_back(m->tet2tag.empty() ? 0 : m->tet2tag[t]));
    }
    PetscCallCXX(tris = m->tri2verts);
    PetscCallCXX(tri_tags = m->tri2tag);
    PetscCallCXX(edges = m->edge2verts);
    PetscCallCXX(edge_tags = m->edge2tag);
  }
  PetscCall(bcast_vector(comm, &coords));
  for (auto* v : {&refs, &tets, &tet_tags, &tris, &tri_tags, &edges, &edge_tags}) PetscCall(bcast_vector(comm, v));
  if (rank == 0) PetscFunctionReturn(0);
  PetscCallCXX(*m = Mesh());
  const std::size_t nv = coords.size() / 3;
  for (std::size_t v = 0; v < nv; ++v)
    PetscCallCXX(m->add_vertex({coords[3 * v], coords[3 * v + 1], coords[3 * v + 2]}, refs.empty() ? 0 : refs[v]));
  for (std::size_t t = 0; t < tet_tags.size(); ++t)
    PetscCallCXX(m->add_tet(tets[4 * t], tets[4 * t + 1], tets[4 * t + 2], tets[4 * t + 3], tet_tags[t]));
  for (std::size_t k = 0; k < tri_tags.size(); ++k)
    PetscCallCXX(m->add_tri(tris[3 * k], tris[3 * k + 1], tris[3 * k + 2], tri_tags[k]));
  for (std::size_t k = 0; k < edge_tags.size(); ++k) PetscCallCXX(m->add_edge(edges[2 * k], edges[2 * k + 1], edge_tags[k]));
  PetscCallCXX(m->build_adjacency());
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
