// Local operators over a distributed DMPlex: extract the partition
// interiors, run the pass, rebuild, move the interface, repeat.
#include <mpi.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <exception>
#include <string>
#include <vector>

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

// What a pass must leave for the DM's topology and labels to stay right:
// the live tets (sorted vertices, tag, layer), the triangles and feature
// edges (sorted vertices, tag), and the vertices (live, reference).
struct Topology {
  std::vector<std::array<Index, 6>> tets;
  std::vector<std::array<Index, 4>> tris;
  std::vector<std::array<Index, 3>> edges;
  std::vector<Index> verts;  // per vertex: reference, or kInvalid when dead
  bool operator==(const Topology& o) const {
    return tets == o.tets && tris == o.tris && edges == o.edges && verts == o.verts;
  }
};

template <std::size_t N>
void sort_first(std::array<Index, N>& a, std::size_t n) {
  std::sort(a.begin(), a.begin() + n);
}

Topology topology_of(const PartitionInterior& part) {
  const Mesh& m = part.mesh;
  Topology t;
  for (Index k = 0; k < m.num_tet_slots(); ++k) {
    if (!m.tet_alive(k)) continue;
    const Index* v = m.tet(k);
    const Index layer = k < static_cast<Index>(part.tet2layer.size()) ? part.tet2layer[k] : -1;
    std::array<Index, 6> e{v[0], v[1], v[2], v[3], m.tet2tag.empty() ? 0 : m.tet2tag[k], layer};
    sort_first(e, 4);
    t.tets.push_back(e);
  }
  for (Index k = 0; k < m.num_tris(); ++k) {
    std::array<Index, 4> e{m.tri(k)[0], m.tri(k)[1], m.tri(k)[2], m.tri2tag[k]};
    sort_first(e, 3);
    t.tris.push_back(e);
  }
  for (Index k = 0; k < m.num_edges(); ++k) {
    std::array<Index, 3> e{m.edge2verts[2 * k], m.edge2verts[2 * k + 1], m.edge2tag[k]};
    sort_first(e, 2);
    t.edges.push_back(e);
  }
  std::sort(t.tets.begin(), t.tets.end());
  std::sort(t.tris.begin(), t.tris.end());
  std::sort(t.edges.begin(), t.edges.end());
  for (Index v = 0; v < m.num_verts(); ++v)
    t.verts.push_back(m.vert_alive(v) ? (m.vert2ref.empty() ? 0 : m.vert2ref[v]) : kInvalid);
  return t;
}

// A clone of dm (the same topology and labels) whose local vertex i sits at
// m's vertex i: for a pass that only moved vertices.
PetscErrorCode with_coordinates(DM dm, const Mesh& m, DM* moved) {
  Vec coords, copy;
  PetscSection section;
  PetscScalar* x;
  PetscInt vStart, vEnd;
  PetscFunctionBeginUser;
  PetscCall(DMClone(dm, moved));
  PetscCall(DMGetCoordinatesLocal(dm, &coords));
  PetscCall(DMGetCoordinateSection(dm, &section));
  PetscCall(VecDuplicate(coords, &copy));
  PetscCall(VecCopy(coords, copy));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(VecGetArray(copy, &x));
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt off;
    PetscCall(PetscSectionGetOffset(section, v, &off));
    const Vec3 p = m.point(static_cast<Index>(v - vStart));
    for (int d = 0; d < 3; ++d) x[off + d] = p[d];
  }
  PetscCall(VecRestoreArray(copy, &x));
  PetscCall(DMSetCoordinatesLocal(*moved, copy));
  PetscCall(VecDestroy(&copy));
  PetscFunctionReturn(0);
}

// *cur is replaced by next (made with error ierr): destroyed either way.
PetscErrorCode replace(DM* cur, PetscErrorCode ierr, DM next) {
  PetscFunctionBeginUser;
  PetscCall(DMDestroy(cur));
  PetscCall(ierr);
  *cur = next;
  PetscFunctionReturn(0);
}

std::int64_t count_frozen(const PartitionInterior& part) {
  std::int64_t n = 0;
  // New tet slots (past the end of tet2frozen) are not frozen.
  const Index frozen_slots = std::min(part.mesh.num_tet_slots(), static_cast<Index>(part.tet2frozen.size()));
  for (Index t = 0; t < frozen_slots; ++t) n += part.mesh.tet_alive(t) && part.tet2frozen[t];
  return n;
}

// Collective. Whether dm has fewer than kGatherCellsPerRank cells per rank.
PetscErrorCode coarse(DM dm, bool* is_coarse) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscInt cStart, cEnd;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
  PetscInt cells = cEnd - cStart;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &cells, 1, MPIU_INT, MPI_SUM, comm));
  *is_coarse = cells < kGatherCellsPerRank * size;
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode run_partition_rounds(DM dm, const LocalPass& pass, int min_rounds, int max_rounds, DM* out,
                                    PartitionRounds* report, const CellWork& work) {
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
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  auto balanced = [&](int round) { return work && size > 1 && round < kBalancedRounds; };
  // Every cell is free in one of rounds 1 to kBalancedRounds (see plex.hpp).
  if (balanced(0)) min_rounds = std::min(max_rounds, std::max(min_rounds, kBalancedRounds + 1));
  for (int round = 0; round < max_rounds; ++round) {
    const Clock::time_point start = Clock::now();
    bool gathered = false;
    if (balanced(round)) {  // the previous round did not shift the interface
      if (round == 0) PetscCall(coarse(cur, &gathered));
      DM moved = nullptr;
      PetscErrorCode ierr = 0;
      if (gathered) {
        PetscInt cStart, cEnd;
        PetscCall(DMPlexGetHeightStratum(cur, 0, &cStart, &cEnd));
        ierr = detail::migrate(cur, std::vector<PetscInt>(cEnd - cStart, 0), &moved);
      } else {
        ierr = repartition_balanced(cur, work, round, &moved);
      }
      PetscCall(replace(&cur, ierr, moved));
    }
    PetscCallCXX(report->balanced.push_back(gathered ? 2 : balanced(round) ? 1 : 0));
    PartitionInterior part;
    PetscErrorCode ierr = extract_partition_interior(cur, &part);
    part.gathered = gathered;
    Topology before;
    if (!ierr) PetscCallCXX(before = topology_of(part));
    PassResult result;
    double seconds[2] = {0, 0};  // pass, DM work
    const Clock::time_point pass_start = Clock::now();
    if (!ierr) ierr = run_pass(pass, part, round, &result, report);
    seconds[0] = since(pass_start);
    ierr = detail::agree(comm, ierr);
    if (ierr) PetscCall(DMDestroy(&cur));
    PetscCall(ierr);
    bool moved_only = false;
    if (result.changes > 0) PetscCallCXX(moved_only = topology_of(part) == before);
    std::int64_t counts[4] = {result.changes, result.left, count_frozen(part), moved_only || !result.changes ? 0 : 1};
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, counts, 4, MPI_INT64_T, MPI_SUM, comm));
    PetscCallCXX(report->changes.push_back(counts[0]));
    PetscCallCXX(report->left.push_back(counts[1]));
    PetscCallCXX(report->frozen.push_back(counts[2]));
    PetscCallCXX(report->rebuilt.push_back(counts[3] > 0 ? 1 : 0));
    if (counts[0] > 0) {  // the mesh changed: rebuild it, or only move its vertices
      DM next = nullptr;
      ierr = counts[3] > 0 ? rebuild_distributed(comm, part, &next) : with_coordinates(cur, part.mesh, &next);
      PetscCall(replace(&cur, ierr, next));
    }
    const bool stalled = round > 0 && counts[0] == 0 && report->changes[round - 1] == 0;
    // Two shifts ago the interface had the same side: left no lower since
    // then is work its pass declines whenever it is free.
    const int first_shift = work && size > 1 ? kBalancedRounds : 0;
    const bool stuck = round - 2 >= first_shift && counts[1] >= report->left[round - 2];
    const bool last = round + 1 == max_rounds || (round + 1 >= min_rounds && (counts[1] == 0 || stalled || stuck));
    if (last)
      report->end = counts[1] == 0 ? RoundsEnd::NothingLeft
                    : stalled      ? RoundsEnd::NoChange
                    : stuck        ? RoundsEnd::NoProgress
                                   : RoundsEnd::MaxRounds;
    if (!last && !balanced(round + 1)) {
      DM moved = nullptr;
      ierr = repartition_shift(cur, round % 2 == 0 ? PETSC_TRUE : PETSC_FALSE, &moved, kInterfaceShifts);
      PetscCall(replace(&cur, ierr, moved));
    }
    seconds[1] = since(start) - seconds[0];
    double mean = seconds[0] / size;
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &mean, 1, MPI_DOUBLE, MPI_SUM, comm));
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, seconds, 2, MPI_DOUBLE, MPI_MAX, comm));
    PetscCallCXX(report->pass_seconds_mean.push_back(mean));
    PetscCallCXX(report->pass_seconds.push_back(seconds[0]));
    PetscCallCXX(report->dm_seconds.push_back(seconds[1]));
    if (last) break;
  }
  *out = cur;
  PetscFunctionReturn(0);
}

const char* to_string(RoundsEnd e) {
  switch (e) {
    case RoundsEnd::NothingLeft: return "nothing left";
    case RoundsEnd::NoChange: return "two rounds without a change";
    case RoundsEnd::NoProgress: return "what is left did not go down in two rounds";
    case RoundsEnd::MaxRounds: return "the last round allowed";
  }
  return "?";
}

}  // namespace lamina::plex
