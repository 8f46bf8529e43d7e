// Metric-based adaptation of a distributed mesh (see adapt.hpp).
#include "coupling/adapt.hpp"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

#include "operators/frozen.hpp"

namespace lamina::coupling {

namespace {

// The size scale of a coarse input's first round, on rank 0 alone: the
// metric's unit edges s times as long, so that the round makes about
// kCoarseStageCellsPerRank cells per rank (the metric's cells over s^3), at
// most kCoarseStageCells; 1 (the metric itself) when it asks for fewer.
constexpr double kCoarseStageCellsPerRank = 5000, kCoarseStageCells = 50000;
double coarse_stage_scale(const Mesh& m, const std::function<Metric(const Vec3&)>& f, int ranks) {
  const double cells = metric_mesh_count(m, f);
  const double target = std::min(kCoarseStageCellsPerRank * ranks, kCoarseStageCells);
  return cells > target ? std::cbrt(cells / target) : 1.0;
}

}  // namespace

PetscErrorCode adapt_distributed(DM dm, const MetricAdaptOptions& options, int max_rounds, DM* out,
                                 DistributedAdaptReport* report) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscFunctionBeginUser;
  PetscCheck(options.metric_function, comm, PETSC_ERR_ARG_WRONG, "adapt_distributed: a metric function is required");
  PetscCheck(!options.frozen, comm, PETSC_ERR_ARG_WRONG, "adapt_distributed: options.frozen must be null");
  PetscCheck(max_rounds >= 2 && max_rounds <= 100, comm, PETSC_ERR_ARG_OUTOFRANGE,
             "adapt_distributed: max_rounds %d is not in [2, 100]", max_rounds);
  *report = DistributedAdaptReport();
  PetscMPIInt size;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  auto pass = [&](plex::PartitionInterior& part, int round) {
    const FrozenSet frozen(part.tet2frozen);
    MetricAdaptOptions local = options;
    // Also when gathered (nothing frozen): the coarse round is a stage
    // itself, and a stage within it cost 4 points in range at h0 = 0.04.
    local.frozen = &frozen;
    local.compact = false;  // local vertex ids carry global numbers
    if (local.frozen_gradation == 0) local.frozen_gradation = kDistributedGradation;
    local.on_pass = nullptr;
    if (part.gathered) {  // a coarse input's first round: part of the way (coarse_stage_scale)
      const double scale = coarse_stage_scale(part.mesh, options.metric_function, size);
      local.metric_function = [&options, scale](const Vec3& x) { return scale_metric(options.metric_function(x), scale); };
    }
    std::vector<double> metric = sample_metric(part.mesh, local.metric_function);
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
  // A cell's work: what it is now plus what the metric makes of it.
  auto work = [&](const std::array<Vec3, 4>& corners) {
    return 1.0 + metric_tet_count(corners, options.metric_function);
  };
  PetscCall(plex::run_partition_rounds(dm, pass, 2, max_rounds, out, &report->rounds, work));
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
  os << " (the rounds ended: " << to_string(rounds.end) << ")";
  os << "\nseconds per round, adaptation on the slowest rank (its mean over the ranks) / DMPlex (balance or move"
        " the interface, extract, rebuild, wait):";
  for (std::size_t r = 0; r < rounds.pass_seconds.size(); ++r)
    os << " " << rounds.pass_seconds[r] << " (" << rounds.pass_seconds_mean[r] << ") / " << rounds.dm_seconds[r];
  os << "\n";
  return os.str();
}

}  // namespace lamina::coupling
