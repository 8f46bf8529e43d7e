// Metric-based adaptation of a distributed mesh: adapt/metric_adapt.hpp run
// on every rank's partition interior (the interface frozen) in rounds with
// the interface moved in between (plex::run_partition_rounds), so the edges
// at the interface are adapted in a later round. The metric must be a
// function of the position (an analytic metric, or the solver's own): it is
// evaluated where the vertices are, on every rank.
//
// The first rounds start from a partition balanced by each cell's work
// (1 + the unit tets the metric puts in it, metric_tet_count), cut along x,
// y, then z (plex::run_partition_rounds' `work`): refining a coarse input
// would otherwise give one rank nearly all of it.
//
// Each round grades the metric away from the frozen tets
// (adapt/gradation.hpp, options.frozen_gradation, kDistributedGradation
// when 0): refining up to coarse frozen tets would leave needles along their
// edges that the next round cannot mend.
#pragma once

#include <petscdmplex.h>

#include <string>
#include <vector>

#include "adapt/metric_adapt.hpp"
#include "plex/plex.hpp"

namespace lamina::coupling {

// The gradation ratio per element away from the frozen interface: 2 gave
// the best worst quality on the UGAWG linear case (benchmarks/README.md).
inline constexpr double kDistributedGradation = 2.0;

struct DistributedAdaptReport {
  // changes: splits, collapses, swaps and moves per round; left: edges at
  // the interface far out of range (MetricAdaptReport::left).
  plex::PartitionRounds rounds;
  // Per round, summed over the ranks: splits, collapses, swaps, moves.
  std::vector<std::int64_t> splits, collapses, swaps, moves;
  std::string summary() const;
};

// Collective. options.metric_function is required; options.frozen must be
// null (the interface is the frozen set) and options.compact is ignored.
// rounds: at least 2 (the interface is adapted in the second), at most
// max_rounds. *out gets the adapted DM; dm is not changed.
PetscErrorCode adapt_distributed(DM dm, const MetricAdaptOptions& options, int max_rounds, DM* out,
                                 DistributedAdaptReport* report);

}  // namespace lamina::coupling
