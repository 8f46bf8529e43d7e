// CAD reprojection of a distributed mesh: adapt/reproject.hpp's operator
// run on every rank's partition interior (the interface frozen), in rounds
// with the interface moved in between (plex::run_partition_rounds), so the
// vertices near the interface are moved in a later round.
#pragma once

#include <petscdmplex.h>

#include <cstdint>
#include <string>
#include <vector>

#include "adapt/reproject.hpp"
#include "geometry/geometry.hpp"
#include "plex/plex.hpp"

namespace lamina::coupling {

struct DistributedReprojectReport {
  plex::PartitionRounds rounds;  // changes: vertices moved per round, over the ranks
  // Summed over the ranks and rounds: moved, by_substeps, by_relaxed_angle,
  // swallowed, removed_vertices, steiner_points, calls. The per-vertex
  // figures of the last round: candidates, already_on, no_entity,
  // ridges_left, frozen, final_status.
  ReprojectReport totals;
  double before_max = 0;  // largest distance to the model, round 0, over the ranks
  double after_max = 0;   // the same after the last round (the final mesh)
  std::string summary() const;  // a few lines for the CLI
};

// Collective. dm: a distributed (overlap 0) tet DMPlex with "Face Sets"
// (and "Edge Sets" for ridge curves); every rank passes the same geometry
// and options (options.frozen must be null: the interface is the frozen
// set). Rounds go on while vertices off the model are left in frozen tets
// or declined (at most options.max_passes + 1 rounds). The layer label
// goes on for the tets the moves keep. *out: the projected DM (new).
PetscErrorCode reproject_distributed(DM dm, const geom::Geometry& g, const ReprojectOptions& options, DM* out,
                                     DistributedReprojectReport* report);

}  // namespace lamina::coupling
