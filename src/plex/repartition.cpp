// Moving partition interfaces: frozen cells change rank so that they become
// interior somewhere, through DMPlexDistribute with a shell partition.
#include <petscpartitioner.h>

#include <algorithm>
#include <vector>

#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

// Per local point: the highest (or lowest) rank holding a copy of it.
PetscErrorCode extreme_holder(DM dm, bool highest, std::vector<PetscInt>* point2rank) {
  PetscSF sf;
  PetscInt pStart, pEnd, nroots, nleaves;
  const PetscInt* ilocal;
  const PetscSFNode* iremote;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)dm), &rank));
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCallCXX(point2rank->assign(pEnd - pStart, rank));
  PetscCall(DMGetPointSF(dm, &sf));
  PetscCall(PetscSFGetGraph(sf, &nroots, &nleaves, &ilocal, &iremote));
  if (nroots < 0) PetscFunctionReturn(0);
  std::vector<PetscInt> roots(pEnd - pStart, rank), leaves(pEnd - pStart, rank);
  const MPI_Op op = highest ? MPI_MAX : MPI_MIN;
  PetscCall(PetscSFReduceBegin(sf, MPIU_INT, leaves.data(), roots.data(), op));
  PetscCall(PetscSFReduceEnd(sf, MPIU_INT, leaves.data(), roots.data(), op));
  PetscCall(PetscSFBcastBegin(sf, MPIU_INT, roots.data(), leaves.data(), MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sf, MPIU_INT, roots.data(), leaves.data(), MPI_REPLACE));
  *point2rank = roots;
  for (PetscInt i = 0; i < nleaves; ++i) {
    const PetscInt p = ilocal ? ilocal[i] : i;
    (*point2rank)[p - pStart] = leaves[p - pStart];
  }
  PetscFunctionReturn(0);
}

// Target rank of every local cell: a cell with a vertex also held by a
// higher (lower) rank moves to the highest (lowest) such rank.
PetscErrorCode shift_targets(DM dm, bool towards_higher, std::vector<PetscInt>* cell2target) {
  std::vector<PetscInt> holder, verts;
  PetscInt cStart, cEnd, pStart, pEnd;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)dm), &rank));
  PetscCall(extreme_holder(dm, towards_higher, &holder));
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
  PetscCallCXX(cell2target->assign(cEnd - cStart, rank));
  for (PetscInt c = cStart; c < cEnd; ++c) {
    PetscCall(detail::closure_vertices(dm, c, &verts));
    PetscInt target = rank;
    for (PetscInt v : verts) target = towards_higher ? std::max(target, holder[v - pStart]) : std::min(target, holder[v - pStart]);
    (*cell2target)[c - cStart] = target;
  }
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode repartition_shift(DM dm, PetscBool towards_higher, DM* moved) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscMPIInt size;
  std::vector<PetscInt> target;
  PetscPartitioner shell, saved;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  *moved = nullptr;
  PetscCall(shift_targets(dm, towards_higher == PETSC_TRUE, &target));
  std::vector<PetscInt> sizes(size, 0), points;
  for (PetscInt t : target) ++sizes[t];
  for (PetscMPIInt r = 0; r < size; ++r)
    for (std::size_t c = 0; c < target.size(); ++c)
      if (target[c] == r) PetscCallCXX(points.push_back(static_cast<PetscInt>(c)));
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

PetscErrorCode repartition(DM dm, DM* moved) {
  PetscFunctionBeginUser;
  PetscCall(repartition_shift(dm, PETSC_TRUE, moved));
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
