// Metric-based adaptation of a distributed mesh: adapt/metric_adapt.hpp run
// on every rank's partition interior (the interface frozen) in rounds with
// the interface moved in between (plex::run_partition_rounds), so the edges
// at the interface are adapted in a later round. The metric must be a
// function of the position (an analytic metric, or the solver's own): it is
// evaluated where the vertices are, on every rank.
#pragma once

#include <petscdmplex.h>

#include <string>
#include <vector>

#include "adapt/metric_adapt.hpp"
#include "plex/plex.hpp"

namespace lamina::coupling {

struct DistributedAdaptReport {
  plex::PartitionRounds rounds;  // changes: splits + collapses per round; left: out-of-range edges at the interface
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
