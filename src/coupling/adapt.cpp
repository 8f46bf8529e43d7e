// Metric-based adaptation of a distributed mesh (see adapt.hpp).
#include "coupling/adapt.hpp"

#include <mpi.h>

#include <sstream>

#include "operators/frozen.hpp"

namespace lamina::coupling {

PetscErrorCode adapt_distributed(DM dm, const MetricAdaptOptions& options, int max_rounds, DM* out,
                                 DistributedAdaptReport* report) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscFunctionBeginUser;
  PetscCheck(options.metric_function, comm, PETSC_ERR_ARG_WRONG, "adapt_distributed: a metric function is required");
  PetscCheck(!options.frozen, comm, PETSC_ERR_ARG_WRONG, "adapt_distributed: options.frozen must be null");
  PetscCheck(max_rounds >= 2 && max_rounds <= 100, comm, PETSC_ERR_ARG_OUTOFRANGE,
             "adapt_distributed: max_rounds %d is not in [2, 100]", max_rounds);
  *report = DistributedAdaptReport();
  auto pass = [&](plex::PartitionInterior& part, int round) {
    const FrozenSet frozen(part.tet2frozen);
    MetricAdaptOptions local = options;
    local.frozen = &frozen;
    local.compact = false;  // local vertex ids carry global numbers
    if (local.frozen_gradation == 0) local.frozen_gradation = kDistributedGradation;
    local.on_pass = nullptr;
    std::vector<double> metric(6 * static_cast<std::size_t>(part.mesh.num_verts()));
    for (Index v = 0; v < part.mesh.num_verts(); ++v) set_metric(metric, v, options.metric_function(part.mesh.point(v)));
    const MetricAdaptReport r = adapt_to_metric(part.mesh, metric, local, "metric");
    part.tet2layer.clear();  // the adaptation re-meshes everything it reaches
    // This rank's counts (summed over the ranks after the rounds: no
    // collective call here, where another rank's pass may have thrown).
    for (auto* v : {&report->splits, &report->collapses, &report->swaps, &report->moves}) v->resize(round + 1, 0);
    for (const MetricAdaptPass& p : r.passes) {
      report->splits[round] += p.splits;
      report->collapses[round] += p.collapses;
      report->swaps[round] += p.swaps;
      report->moves[round] += p.moves;
    }
    std::int64_t changes = 0;
    for (const MetricAdaptPass& p : r.passes) changes += p.splits + p.collapses + p.swaps + p.moves;
    return plex::PassResult{changes, r.left};
  };
  PetscCall(plex::run_partition_rounds(dm, pass, 2, max_rounds, out, &report->rounds));
  const int n = static_cast<int>(report->rounds.changes.size());
  for (auto* v : {&report->splits, &report->collapses, &report->swaps, &report->moves}) {
    v->resize(n, 0);
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, v->data(), n, MPI_INT64_T, MPI_SUM, comm));
  }
  PetscFunctionReturn(0);
}

std::string DistributedAdaptReport::summary() const {
  std::ostringstream os;
  os << "rounds: " << rounds.changes.size() << "; per round, over the ranks: splits";
  for (auto c : splits) os << " " << c;
  os << ", collapses";
  for (auto c : collapses) os << " " << c;
  os << ", swaps";
  for (auto c : swaps) os << " " << c;
  os << ", moves";
  for (auto c : moves) os << " " << c;
  os << "; edges far out of range left at the interface:";
  for (auto c : rounds.left) os << " " << c;
  os << "\nseconds per round, adaptation / DMPlex (extract, rebuild, move the interface):";
  for (std::size_t r = 0; r < rounds.pass_seconds.size(); ++r)
    os << " " << rounds.pass_seconds[r] << " / " << rounds.dm_seconds[r];
  os << "\n";
  return os.str();
}

}  // namespace lamina::coupling
