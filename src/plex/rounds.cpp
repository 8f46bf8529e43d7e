// Local operators over a distributed DMPlex: extract the partition
// interiors, run the pass, rebuild, move the interface, repeat.
#include <mpi.h>

#include <exception>
#include <string>

#include "base/log.hpp"
#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

// The pass on this rank's interior; an exception becomes an error code and
// its message goes to report->failure (and the log, naming the rank).
PetscErrorCode run_pass(const LocalPass& pass, PartitionInterior& part, int round, std::int64_t* changes,
                        PartitionRounds* report) {
  PetscFunctionBeginUser;
  *changes = 0;
  try {
    *changes = pass(part, round);
  } catch (const std::exception& e) {
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    report->failure = e.what();
    log::error("rank ", rank, ", round ", round, ": ", e.what());
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "the local pass failed");
  }
  PetscFunctionReturn(0);
}

// kInterfaceShifts interface shifts of dm into *moved (a new reference).
PetscErrorCode move_interface(DM dm, PetscBool towards_higher, DM* moved) {
  PetscFunctionBeginUser;
  PetscCall(PetscObjectReference((PetscObject)dm));
  DM cur = dm;
  for (int k = 0; k < kInterfaceShifts; ++k) {
    DM next = nullptr;
    const PetscErrorCode ierr = repartition_shift(cur, towards_higher, &next);
    PetscCall(DMDestroy(&cur));
    PetscCall(ierr);
    cur = next;
  }
  *moved = cur;
  PetscFunctionReturn(0);
}

std::int64_t count_frozen(const PartitionInterior& part) {
  std::int64_t n = 0;
  for (Index t = 0; t < part.mesh.num_tet_slots(); ++t) n += part.mesh.tet_alive(t) && part.tet2frozen[t];
  return n;
}

}  // namespace

PetscErrorCode run_partition_rounds(DM dm, const LocalPass& pass, int min_rounds, int max_rounds, DM* out,
                                    PartitionRounds* report) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscFunctionBeginUser;
  *out = nullptr;
  PetscCheck(min_rounds >= 1 && max_rounds >= min_rounds, comm, PETSC_ERR_ARG_OUTOFRANGE,
             "rounds: need 1 <= min_rounds <= max_rounds, got %d and %d", min_rounds, max_rounds);
  report->changes.clear();
  report->frozen.clear();
  report->failure.clear();
  PetscCall(PetscObjectReference((PetscObject)dm));
  DM cur = dm;
  for (int round = 0; round < max_rounds; ++round) {
    PartitionInterior part;
    PetscErrorCode ierr = extract_partition_interior(cur, &part);
    std::int64_t counts[2] = {0, 0};
    if (!ierr) {
      counts[1] = count_frozen(part);
      ierr = run_pass(pass, part, round, &counts[0], report);
    }
    ierr = detail::agree(comm, ierr);
    DM rebuilt = nullptr;
    if (!ierr) ierr = rebuild_distributed(comm, part, &rebuilt);
    PetscCall(DMDestroy(&cur));
    PetscCall(ierr);
    cur = rebuilt;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, counts, 2, MPI_INT64_T, MPI_SUM, comm));
    PetscCallCXX(report->changes.push_back(counts[0]));
    PetscCallCXX(report->frozen.push_back(counts[1]));
    if (round + 1 >= min_rounds && counts[0] == 0) break;
    if (round + 1 == max_rounds) break;
    DM moved = nullptr;
    ierr = move_interface(cur, round % 2 == 0 ? PETSC_TRUE : PETSC_FALSE, &moved);
    PetscCall(DMDestroy(&cur));
    PetscCall(ierr);
    cur = moved;
  }
  *out = cur;
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
