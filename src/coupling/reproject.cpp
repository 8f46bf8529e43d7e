// CAD reprojection of a distributed mesh (see reproject.hpp).
#include "coupling/reproject.hpp"

#include <mpi.h>

#include <sstream>

#include "layers/remove.hpp"
#include "operators/frozen.hpp"

namespace lamina::coupling {
namespace {

// Adds this round's report of one rank to the running totals.
void accumulate(const ReprojectReport& r, ReprojectReport& t) {
  t.moved += r.moved;
  t.by_substeps += r.by_substeps;
  t.by_relaxed_angle += r.by_relaxed_angle;
  t.swallowed += r.swallowed;
  t.removed_vertices += r.removed_vertices;
  t.steiner_points += r.steiner_points;
  for (int s = 0; s < kNumStatus; ++s) t.calls.counts[s] += r.calls.counts[s];
  t.passes += r.passes;
  t.seconds += r.seconds;
  // The last round's per-vertex figures replace the earlier ones.
  t.candidates = r.candidates;
  t.already_on = r.already_on;
  t.no_entity = r.no_entity;
  t.ridges_left = r.ridges_left;
  t.within_tag = r.within_tag;
  t.frozen = r.frozen;
  t.final_status = r.final_status;
}

PetscErrorCode sum_over_ranks(MPI_Comm comm, ReprojectReport& t) {
  std::int64_t v[] = {t.moved,        t.by_substeps, t.by_relaxed_angle, t.swallowed,   t.removed_vertices,
                      t.steiner_points, t.candidates, t.already_on,      t.no_entity,   t.ridges_left,
                      t.within_tag,   t.frozen,      t.passes};
  constexpr int n = sizeof(v) / sizeof(v[0]);
  std::int64_t counts[2 * kNumStatus];
  PetscFunctionBeginUser;
  for (int s = 0; s < kNumStatus; ++s) {
    counts[s] = t.calls.counts[s];
    counts[kNumStatus + s] = t.final_status.counts[s];
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_INT64_T, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, counts, 2 * kNumStatus, MPI_INT64_T, MPI_SUM, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &t.seconds, 1, MPI_DOUBLE, MPI_MAX, comm));
  t.moved = v[0], t.by_substeps = v[1], t.by_relaxed_angle = v[2], t.swallowed = v[3];
  t.removed_vertices = v[4], t.steiner_points = v[5], t.candidates = v[6], t.already_on = v[7];
  t.no_entity = v[8], t.ridges_left = v[9], t.within_tag = v[10], t.frozen = v[11];
  t.passes = static_cast<int>(v[12]);
  for (int s = 0; s < kNumStatus; ++s) {
    t.calls.counts[s] = counts[s];
    t.final_status.counts[s] = counts[kNumStatus + s];
  }
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode reproject_distributed(DM dm, const geom::Geometry& g, const ReprojectOptions& options, DM* out,
                                     DistributedReprojectReport* report) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscFunctionBeginUser;
  PetscCheck(!options.frozen, comm, PETSC_ERR_ARG_WRONG, "reproject_distributed: options.frozen must be null");
  *report = DistributedReprojectReport();
  ReprojectReport& totals = report->totals;
  double before = 0, after = 0;
  auto pass = [&](plex::PartitionInterior& part, int round) {
    const FrozenSet frozen(part.tet2frozen);
    ReprojectOptions local = options;
    local.frozen = &frozen;
    const LayerIndexByVertices layers(part.mesh, part.tet2layer);
    const ReprojectReport r = reproject_surface(part.mesh, g, local);
    if (!layers.empty()) part.tet2layer = layers.after(part.mesh);
    if (round == 0) before = r.before.max;
    after = r.after.max;
    accumulate(r, totals);
    return plex::PassResult{r.moved, r.frozen + r.final_status.declined()};
  };
  PetscCall(plex::run_partition_rounds(dm, pass, 1, options.max_passes + 1, out, &report->rounds));
  PetscCall(sum_over_ranks(comm, totals));
  PetscCallMPI(MPI_Allreduce(&before, &report->before_max, 1, MPI_DOUBLE, MPI_MAX, comm));
  PetscCallMPI(MPI_Allreduce(&after, &report->after_max, 1, MPI_DOUBLE, MPI_MAX, comm));
  PetscFunctionReturn(0);
}

std::string DistributedReprojectReport::summary() const {
  std::ostringstream os;
  os << "rounds: " << rounds.changes.size() << ", vertices moved per round:";
  for (std::int64_t c : rounds.changes) os << " " << c;
  os << "; left for a later round (frozen or declined):";
  for (std::int64_t c : rounds.left) os << " " << c;
  os << " (the rounds ended: " << to_string(rounds.end) << ")";
  os << "; DM rebuilt:";
  for (char c : rounds.rebuilt) os << (c ? " yes" : " no (vertices moved)");
  os << "\nseconds per round, projection / DMPlex (extract, rebuild, move the interface):";
  for (std::size_t r = 0; r < rounds.pass_seconds.size(); ++r)
    os << " " << rounds.pass_seconds[r] << " / " << rounds.dm_seconds[r];
  os << "\nlargest distance to the model: before " << before_max << ", after " << after_max << "\n";
  os << "vertices moved " << totals.moved << " (" << totals.by_substeps << " in sub-steps, " << totals.by_relaxed_angle
     << " with the relaxed angle bound), swallowed " << totals.swallowed << ", removed vertices "
     << totals.removed_vertices << ", Steiner points " << totals.steiner_points << "\n";
  os << "last round, summed over the ranks' interiors: " << totals.candidates << " candidates, " << totals.already_on << " already on, "
     << totals.frozen << " in frozen tets, " << totals.no_entity << " without entity, " << totals.ridges_left
     << " ridge vertices without curve; declined " << totals.final_status.declined() << " ("
     << totals.final_status.summary() << ")\n";
  return os.str();
}

}  // namespace lamina::coupling
