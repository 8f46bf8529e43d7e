// The adaptation cycle for a PETSc solver: its mesh a DMPlex (serial or
// distributed), its solution vertex fields as global Vecs. The mesh and the
// fields are gathered onto rank 0 (plex::dmplex_to_mesh,
// plex::gather_vertex_field), the cycle runs there (run_cycle: metric, old
// layers off, adaptation onto the model, reprojection, layers, transfer),
// and the new mesh goes back as a DMPlex distributed over the same ranks
// with its fields (plex::distribute_with_fields). The boundary-layer index
// travels in the DM's "lamina_layer" label, so the next cycle finds the old
// layers.
//
// Gathering is what makes this simple and what limits it: rank 0 holds the
// whole mesh while the cycle runs (the cycle's operators are serial).
#pragma once

#include <petscdmplex.h>

#include <vector>

#include "coupling/cycle.hpp"

namespace lamina::coupling {

// Collective on dm's communicator. fields[k] as for plex::gather_vertex_field;
// the sensor driving the metric is component `sensor_component` of field
// `sensor_field`. options.geometry is used on rank 0 (other ranks may pass
// null). On success *new_dm and new_fields (one per field, the same
// number of components per vertex, on clones of *new_dm) are new objects the
// caller destroys; the inputs are unchanged; *report is rank 0's. A failure
// anywhere (a bad layout, an index out of range, an Error in the cycle,
// whose message goes to the log) is an error on every rank with nothing
// created.
PetscErrorCode run_cycle_plex(DM dm, const std::vector<Vec>& fields, PetscInt sensor_field, PetscInt sensor_component,
                              const CycleOptions& options, DM* new_dm, std::vector<Vec>* new_fields,
                              CycleReport* report);

}  // namespace lamina::coupling
