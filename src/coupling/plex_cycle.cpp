// The cycle on a solver's DMPlex and Vecs (see plex_cycle.hpp).
#include "coupling/plex_cycle.hpp"

#include <mpi.h>

#include <exception>

#include "base/log.hpp"
#include "layers/run.hpp"
#include "mesh/canonical.hpp"
#include "plex/plex.hpp"

namespace lamina::coupling {

namespace {

// The mesh, its layer index and its fields in canonical order, dead slots
// dropped. The gathered order follows the partition, which PT-Scotch does
// not repeat from run to run: the cycle would not either.
void to_canonical_order(CycleState& state) {
  CanonicalOrder c = canonical_order(state.mesh);
  if (!state.tet2layer.empty()) state.tet2layer = compacted_layers(state.tet2layer, c.old2new_tets, c.mesh.num_tet_slots());
  for (std::size_t k = 0; k < state.fields.size(); ++k)
    state.fields[k] = renumbered_slots(state.fields[k], state.components[k], c.old2new_verts, c.mesh.num_verts());
  state.mesh = std::move(c.mesh);
}

// The gathered state on rank 0 (empty elsewhere).
PetscErrorCode gather_state(DM dm, const std::vector<Vec>& fields, CycleState* state) {
  PetscFunctionBeginUser;
  PetscCall(plex::dmplex_to_mesh(dm, &state->mesh, &state->tet2layer));
  for (Vec f : fields) {
    PetscInt components = 0;
    std::vector<double> values;
    PetscCall(plex::gather_vertex_field(dm, f, &components, &values));
    PetscCallCXX(state->fields.push_back(std::move(values)));
    PetscCallCXX(state->components.push_back(static_cast<int>(components)));
  }
  PetscFunctionReturn(0);
}

// The cycle on rank 0; an Error becomes an error code (its message logged).
PetscErrorCode cycle_on_root(CycleState& state, PetscInt sensor_field, PetscInt sensor_component,
                             const CycleOptions& options, CycleReport* report) {
  PetscFunctionBeginUser;
  try {
    to_canonical_order(state);
    const std::vector<double>& f = state.fields[sensor_field];
    const std::size_t stride = static_cast<std::size_t>(state.components[sensor_field]);
    std::vector<double> sensor(state.mesh.num_verts());
    for (std::size_t v = 0; v < sensor.size(); ++v) sensor[v] = f[v * stride + sensor_component];
    *report = run_cycle(state, sensor, options);
    // The DM takes every vertex and tet slot: compact, and in canonical order too.
    to_canonical_order(state);
  } catch (const std::exception& e) {
    log::error("cycle: ", e.what());
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "the cycle failed: %s", e.what());
  }
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode run_cycle_plex(DM dm, const std::vector<Vec>& fields, PetscInt sensor_field, PetscInt sensor_component,
                              const CycleOptions& options, DM* new_dm, std::vector<Vec>* new_fields,
                              CycleReport* report) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  *new_dm = nullptr;
  PetscCallCXX(new_fields->clear());
  PetscCallCXX(*report = CycleReport());
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCheck(sensor_field >= 0 && sensor_field < static_cast<PetscInt>(fields.size()), comm, PETSC_ERR_ARG_OUTOFRANGE,
             "run_cycle_plex: sensor field %" PetscInt_FMT " of %zu fields", sensor_field, fields.size());
  CycleState state;
  PetscCall(gather_state(dm, fields, &state));
  PetscCheck(sensor_component >= 0 && sensor_component < state.components[sensor_field], comm, PETSC_ERR_ARG_OUTOFRANGE,
             "run_cycle_plex: sensor component %" PetscInt_FMT " of a field of %d", sensor_component,
             state.components[sensor_field]);
  PetscCall(plex::agree(comm, rank == 0 ? cycle_on_root(state, sensor_field, sensor_component, options, report) : 0));
  DM serial = nullptr;
  PetscCall(plex::mesh_to_dmplex(comm, state.mesh, &serial, state.tet2layer.empty() ? nullptr : &state.tet2layer));
  std::vector<PetscInt> components(state.components.begin(), state.components.end());
  const PetscErrorCode ierr = plex::distribute_with_fields(serial, state.fields, components, new_dm, new_fields);
  PetscCall(DMDestroy(&serial));
  if (ierr) {
    for (Vec& v : *new_fields) PetscCall(VecDestroy(&v));
    new_fields->clear();
  }
  PetscCall(ierr);
  PetscFunctionReturn(0);
}

}  // namespace lamina::coupling
