// Moving partition interfaces: frozen cells change rank so that they become
// interior somewhere, through DMPlexDistribute with a shell partition.
#include <petscpartitioner.h>

#include <algorithm>
#include <vector>

#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

// Makes every shared point's value the highest (lowest) over the ranks
// holding a copy of it.
PetscErrorCode sync_extreme(DM dm, bool highest, std::vector<PetscInt>* point2value) {
  PetscSF sf;
  PetscInt pStart, pEnd, nroots, nleaves;
  const PetscInt* ilocal;
  const PetscSFNode* iremote;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCall(DMGetPointSF(dm, &sf));
  PetscCall(PetscSFGetGraph(sf, &nroots, &nleaves, &ilocal, &iremote));
  if (nroots < 0) PetscFunctionReturn(0);
  std::vector<PetscInt> roots(*point2value), leaves(*point2value);
  const MPI_Op op = highest ? MPI_MAX : MPI_MIN;
  PetscCall(PetscSFReduceBegin(sf, MPIU_INT, leaves.data(), roots.data(), op));
  PetscCall(PetscSFReduceEnd(sf, MPIU_INT, leaves.data(), roots.data(), op));
  PetscCall(PetscSFBcastBegin(sf, MPIU_INT, roots.data(), leaves.data(), MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sf, MPIU_INT, roots.data(), leaves.data(), MPI_REPLACE));
  *point2value = roots;
  for (PetscInt i = 0; i < nleaves; ++i) {
    const PetscInt p = ilocal ? ilocal[i] : i;
    (*point2value)[p - pStart] = leaves[p - pStart];
  }
  PetscFunctionReturn(0);
}

// Target rank of every local cell for an interface shift by `layers`
// layers of cells. Layer 1: a cell with a vertex also held by a higher
// (lower) rank moves to the highest (lowest) such rank. Each further layer
// takes the cells touching a vertex of a cell already moving, as a second
// shift of the moved mesh would; the shared vertices' values are agreed
// between ranks after each layer, so one DMPlexDistribute does it all.
PetscErrorCode shift_targets(DM dm, bool towards_higher, PetscInt layers, std::vector<PetscInt>* cell2target) {
  std::vector<PetscInt> vert2value, verts;
  PetscInt cStart, cEnd, pStart, pEnd;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)dm), &rank));
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
  PetscCallCXX(vert2value.assign(pEnd - pStart, rank));
  PetscCall(sync_extreme(dm, towards_higher, &vert2value));  // the extreme holder of each point
  PetscCallCXX(cell2target->assign(cEnd - cStart, rank));
  auto extreme = [&](PetscInt a, PetscInt b) { return towards_higher ? std::max(a, b) : std::min(a, b); };
  for (PetscInt layer = 0; layer < layers; ++layer) {
    for (PetscInt c = cStart; c < cEnd; ++c) {
      PetscCall(detail::closure_vertices(dm, c, &verts));
      PetscInt target = (*cell2target)[c - cStart];
      for (PetscInt v : verts) target = extreme(target, vert2value[v - pStart]);
      (*cell2target)[c - cStart] = target;
    }
    if (layer + 1 == layers) break;
    for (PetscInt c = cStart; c < cEnd; ++c) {
      PetscCall(detail::closure_vertices(dm, c, &verts));
      for (PetscInt v : verts) vert2value[v - pStart] = extreme(vert2value[v - pStart], (*cell2target)[c - cStart]);
    }
    PetscCall(sync_extreme(dm, towards_higher, &vert2value));
  }
  PetscFunctionReturn(0);
}

}  // namespace

namespace detail {

PetscErrorCode migrate(DM dm, const std::vector<PetscInt>& cell2target, DM* moved) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscMPIInt size;
  PetscPartitioner shell, saved;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  *moved = nullptr;
  std::vector<PetscInt> sizes(size, 0), points;
  for (PetscInt t : cell2target) ++sizes[t];
  for (PetscMPIInt r = 0; r < size; ++r)
    for (std::size_t c = 0; c < cell2target.size(); ++c)
      if (cell2target[c] == r) PetscCallCXX(points.push_back(static_cast<PetscInt>(c)));
  PetscCall(PetscPartitionerCreate(comm, &shell));
  PetscCall(PetscPartitionerSetType(shell, PETSCPARTITIONERSHELL));
  PetscCall(PetscPartitionerShellSetPartition(shell, size, sizes.data(), points.data()));
  PetscCall(DMPlexGetPartitioner(dm, &saved));
  PetscCall(PetscObjectReference((PetscObject)saved));
  PetscCall(DMPlexSetPartitioner(dm, shell));
  const PetscErrorCode ierr = DMPlexDistribute(dm, 0, nullptr, moved);
  PetscCall(DMPlexSetPartitioner(dm, saved));
  PetscCall(PetscObjectDereference((PetscObject)saved));
  PetscCall(PetscPartitionerDestroy(&shell));
  PetscCall(ierr);
  if (!*moved) {  // one rank: nothing to move
    PetscCall(PetscObjectReference((PetscObject)dm));
    *moved = dm;
  } else {
    PetscCall(PetscObjectSetName((PetscObject)*moved, "lamina"));
  }
  PetscFunctionReturn(0);
}

}  // namespace detail

PetscErrorCode repartition_shift(DM dm, PetscBool towards_higher, DM* moved, PetscInt layers) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  std::vector<PetscInt> target;
  PetscFunctionBeginUser;
  *moved = nullptr;
  PetscCheck(layers >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "repartition_shift: layers must be >= 1, got %" PetscInt_FMT, layers);
  PetscCall(shift_targets(dm, towards_higher == PETSC_TRUE, layers, &target));
  PetscCall(detail::migrate(dm, target, moved));
  PetscFunctionReturn(0);
}

PetscErrorCode repartition(DM dm, DM* moved) {
  PetscFunctionBeginUser;
  PetscCall(repartition_shift(dm, PETSC_TRUE, moved));
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
