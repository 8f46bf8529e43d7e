// Local operators over a distributed DMPlex: extract the partition
// interiors, run the pass, rebuild, move the interface, repeat.
#include <mpi.h>

#include <chrono>
#include <exception>
#include <string>

#include "base/log.hpp"
#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

// The pass on this rank's interior; an exception becomes an error code and
// its message goes to report->failure (and the log, naming the rank).
PetscErrorCode run_pass(const LocalPass& pass, PartitionInterior& part, int round, PassResult* result,
                        PartitionRounds* report) {
  PetscFunctionBeginUser;
  *result = PassResult();
  try {
    *result = pass(part, round);
  } catch (const std::exception& e) {
    int rank = 0;
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    report->failure = e.what();
    log::error("rank ", rank, ", round ", round, ": ", e.what());
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "the local pass failed");
  }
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
  *report = PartitionRounds();
  PetscCall(PetscObjectReference((PetscObject)dm));
  DM cur = dm;
  using Clock = std::chrono::steady_clock;
  auto since = [](Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); };
  for (int round = 0; round < max_rounds; ++round) {
    const Clock::time_point start = Clock::now();
    PartitionInterior part;
    PetscErrorCode ierr = extract_partition_interior(cur, &part);
    PassResult result;
    double seconds[2] = {0, 0};  // pass, DM work
    const Clock::time_point pass_start = Clock::now();
    if (!ierr) ierr = run_pass(pass, part, round, &result, report);
    seconds[0] = since(pass_start);
    ierr = detail::agree(comm, ierr);
    if (ierr) PetscCall(DMDestroy(&cur));
    PetscCall(ierr);
    std::int64_t counts[3] = {result.changes, result.left, count_frozen(part)};
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, counts, 3, MPI_INT64_T, MPI_SUM, comm));
    PetscCallCXX(report->changes.push_back(counts[0]));
    PetscCallCXX(report->left.push_back(counts[1]));
    PetscCallCXX(report->frozen.push_back(counts[2]));
    if (counts[0] > 0) {  // the mesh changed: rebuild it
      DM rebuilt = nullptr;
      ierr = rebuild_distributed(comm, part, &rebuilt);
      PetscCall(DMDestroy(&cur));
      PetscCall(ierr);
      cur = rebuilt;
    }
    const bool stalled = round > 0 && counts[0] == 0 && report->changes[round - 1] == 0;
    const bool last = round + 1 == max_rounds || (round + 1 >= min_rounds && (counts[1] == 0 || stalled));
    if (!last) {
      DM moved = nullptr;
      ierr = repartition_shift(cur, round % 2 == 0 ? PETSC_TRUE : PETSC_FALSE, &moved, kInterfaceShifts);
      PetscCall(DMDestroy(&cur));
      PetscCall(ierr);
      cur = moved;
    }
    seconds[1] = since(start) - seconds[0];
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, seconds, 2, MPI_DOUBLE, MPI_MAX, comm));
    PetscCallCXX(report->pass_seconds.push_back(seconds[0]));
    PetscCallCXX(report->dm_seconds.push_back(seconds[1]));
    if (last) break;
  }
  *out = cur;
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
