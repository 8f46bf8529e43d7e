// Vertex fields of a solver between a DMPlex's Vecs and Mesh-ordered arrays
// (see plex.hpp): gathered onto rank 0 in global vertex order, and laid on
// a new serial DM and distributed with it.
#include <mpi.h>

#include <functional>
#include <vector>

#include "plex/local.hpp"
#include "plex/plex.hpp"

namespace lamina::plex {

namespace {

// The number of dofs every vertex of the field's DM has, with none on other
// points; an error naming the point otherwise.
PetscErrorCode vertex_layout(DM dm, Vec field, DM* fdm, PetscInt* components) {
  PetscSection section;
  PetscInt pStart, pEnd, vStart, vEnd, fvStart, fvEnd;
  PetscFunctionBeginUser;
  PetscCall(VecGetDM(field, fdm));
  PetscCheck(*fdm, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "vertex field: the Vec has no DM (use DMCreateGlobalVector)");
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(DMPlexGetDepthStratum(*fdm, 0, &fvStart, &fvEnd));
  PetscCheck(vStart == fvStart && vEnd == fvEnd, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "vertex field: its DM's vertices [%" PetscInt_FMT ", %" PetscInt_FMT ") are not the mesh's [%" PetscInt_FMT
             ", %" PetscInt_FMT ")", fvStart, fvEnd, vStart, vEnd);
  PetscCall(DMGetLocalSection(*fdm, &section));
  PetscCheck(section, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "vertex field: its DM has no local section");
  PetscCall(PetscSectionGetChart(section, &pStart, &pEnd));
  *components = -1;
  for (PetscInt p = pStart; p < pEnd; ++p) {
    PetscInt dof;
    PetscCall(PetscSectionGetDof(section, p, &dof));
    const bool vertex = p >= vStart && p < vEnd;
    if (vertex && *components < 0) *components = dof;
    PetscCheck(vertex ? dof == *components : dof == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
               "vertex field: point %" PetscInt_FMT " has %" PetscInt_FMT " dofs; a vertex field has the same number on "
               "every vertex and none elsewhere", p, dof);
  }
  if (*components < 0) *components = 0;  // no local vertex: the others say
  PetscFunctionReturn(0);
}

// This rank's owned vertices: stride 1 + components, the global number
// then the values.
PetscErrorCode owned_values(DM dm, DM fdm, Vec field, PetscInt components, std::vector<double>* packed) {
  PetscSection global;
  IS numbering;
  const PetscInt* gnum;
  const PetscScalar* x;
  PetscInt vStart, vEnd, rstart;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(DMGetGlobalSection(fdm, &global));
  PetscCall(DMPlexGetVertexNumbering(dm, &numbering));
  PetscCall(ISGetIndices(numbering, &gnum));
  PetscCall(VecGetOwnershipRange(field, &rstart, nullptr));
  PetscCall(VecGetArrayRead(field, &x));
  for (PetscInt v = vStart; v < vEnd; ++v) {
    if (gnum[v - vStart] < 0) continue;  // another rank owns it
    PetscInt off;
    PetscCall(PetscSectionGetOffset(global, v, &off));
    PetscCallCXX(packed->push_back(static_cast<double>(gnum[v - vStart])));
    for (PetscInt c = 0; c < components; ++c) PetscCallCXX(packed->push_back(PetscRealPart(x[off - rstart + c])));
  }
  PetscCall(VecRestoreArrayRead(field, &x));
  PetscCall(ISRestoreIndices(numbering, &gnum));
  PetscFunctionReturn(0);
}

// A clone of dm whose local section has `components` dofs on every vertex.
PetscErrorCode vertex_field_dm(DM dm, PetscInt components, DM* fdm) {
  PetscSection section;
  PetscInt pStart, pEnd, vStart, vEnd;
  PetscFunctionBeginUser;
  PetscCall(DMClone(dm, fdm));
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(PetscSectionCreate(PetscObjectComm((PetscObject)dm), &section));
  PetscCall(PetscSectionSetChart(section, pStart, pEnd));
  for (PetscInt v = vStart; v < vEnd; ++v) PetscCall(PetscSectionSetDof(section, v, components));
  PetscCall(PetscSectionSetUp(section));
  PetscCall(DMSetLocalSection(*fdm, section));
  PetscCall(PetscSectionDestroy(&section));
  PetscFunctionReturn(0);
}

// A clone of dm with `components` dofs on every vertex and a local Vec of
// the values (vertex i of the DM is point vStart + i), rank 0's.
PetscErrorCode field_on(DM dm, const std::vector<double>& values, PetscInt components, DM* fdm, Vec* local) {
  PetscInt n;
  PetscScalar* x;
  PetscFunctionBeginUser;
  PetscCall(vertex_field_dm(dm, components, fdm));
  PetscCall(DMCreateLocalVector(*fdm, local));
  PetscCall(VecGetLocalSize(*local, &n));
  PetscCheck(n == static_cast<PetscInt>(values.size()), PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "vertex field: %" PetscInt_FMT " values for %" PetscInt_FMT " dofs", static_cast<PetscInt>(values.size()), n);
  PetscCall(VecGetArray(*local, &x));
  for (PetscInt i = 0; i < n; ++i) x[i] = values[i];  // vertices are contiguous, in order
  PetscCall(VecRestoreArray(*local, &x));
  PetscFunctionReturn(0);
}

// The global Vec of fdm with the local values.
PetscErrorCode to_global(DM fdm, Vec local, Vec* global) {
  PetscFunctionBeginUser;
  PetscCall(DMCreateGlobalVector(fdm, global));
  PetscCall(DMLocalToGlobal(fdm, local, INSERT_VALUES, *global));
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode create_vertex_field(DM dm, PetscInt components,
                                   const std::function<void(const PetscReal* x, PetscScalar* u)>& f, Vec* field) {
  DM fdm;
  Vec local, coords;
  PetscSection section, csection;
  PetscInt vStart, vEnd;
  const PetscScalar* x;
  PetscScalar* u;
  PetscFunctionBeginUser;
  PetscCheck(components > 0, PetscObjectComm((PetscObject)dm), PETSC_ERR_ARG_OUTOFRANGE,
             "create_vertex_field: %" PetscInt_FMT " components", components);
  PetscCall(vertex_field_dm(dm, components, &fdm));
  PetscCall(DMGetLocalSection(fdm, &section));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(DMCreateLocalVector(fdm, &local));
  PetscCall(DMGetCoordinatesLocal(dm, &coords));
  PetscCall(DMGetCoordinateSection(dm, &csection));
  PetscCall(VecGetArrayRead(coords, &x));
  PetscCall(VecGetArray(local, &u));
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt cu, cx;
    PetscCall(PetscSectionGetOffset(section, v, &cu));
    PetscCall(PetscSectionGetOffset(csection, v, &cx));
    PetscReal p[3] = {PetscRealPart(x[cx]), PetscRealPart(x[cx + 1]), PetscRealPart(x[cx + 2])};
    PetscCallCXX(f(p, &u[cu]));
  }
  PetscCall(VecRestoreArray(local, &u));
  PetscCall(VecRestoreArrayRead(coords, &x));
  PetscCall(to_global(fdm, local, field));
  PetscCall(VecDestroy(&local));
  PetscCall(DMDestroy(&fdm));
  PetscFunctionReturn(0);
}

PetscErrorCode gather_vertex_field(DM dm, Vec field, PetscInt* components, std::vector<double>* values) {
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  DM fdm = nullptr;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallCXX(values->clear());
  PetscErrorCode ierr = vertex_layout(dm, field, &fdm, components);
  PetscCall(detail::agree(comm, ierr));
  // Every rank with vertices must have the same count.
  PetscInt lo = *components > 0 ? *components : PETSC_MAX_INT, hi = *components;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &lo, 1, MPIU_INT, MPI_MIN, comm));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &hi, 1, MPIU_INT, MPI_MAX, comm));
  PetscCheck(hi > 0 && lo == hi, comm, PETSC_ERR_ARG_WRONG,
             "vertex field: the ranks' vertices have between %" PetscInt_FMT " and %" PetscInt_FMT " dofs (need one count > 0)",
             lo == PETSC_MAX_INT ? 0 : lo, hi);
  *components = hi;
  std::vector<double> mine, all;
  PetscCall(detail::agree(comm, owned_values(dm, fdm, field, *components, &mine)));
  PetscCall(detail::gather_to_root(comm, mine, &all));
  if (rank == 0) {
    const std::size_t stride = static_cast<std::size_t>(*components) + 1, nv = all.size() / stride;
    PetscCallCXX(values->assign(nv * static_cast<std::size_t>(*components), 0.0));
    for (std::size_t k = 0; k < nv; ++k) {
      const std::size_t g = static_cast<std::size_t>(all[k * stride]);
      PetscCheck(g < nv, PETSC_COMM_SELF, PETSC_ERR_PLIB, "vertex field: global vertex %zu of %zu", g, nv);
      for (PetscInt c = 0; c < *components; ++c) (*values)[g * *components + c] = all[k * stride + 1 + c];
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode distribute_with_fields(DM serial, const std::vector<std::vector<double>>& fields,
                                      const std::vector<PetscInt>& components, DM* out, std::vector<Vec>* out_fields) {
  MPI_Comm comm = PetscObjectComm((PetscObject)serial);
  PetscMPIInt size;
  PetscSF sf = nullptr;
  DM dist = nullptr;
  PetscFunctionBeginUser;
  *out = nullptr;
  PetscCallCXX(out_fields->clear());
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCheck(fields.size() == components.size(), comm, PETSC_ERR_ARG_SIZ, "distribute_with_fields: %zu fields, %zu counts",
             fields.size(), components.size());
  if (size > 1) PetscCall(DMPlexDistribute(serial, 0, &sf, &dist));
  for (std::size_t k = 0; k < fields.size(); ++k) {
    DM fdm, dfdm;
    Vec local, global;
    PetscCall(field_on(serial, fields[k], components[k], &fdm, &local));
    if (!dist) {
      PetscCall(to_global(fdm, local, &global));
    } else {
      PetscSection section, moved;
      Vec dlocal;
      PetscCall(DMGetLocalSection(fdm, &section));
      PetscCall(PetscSectionCreate(comm, &moved));
      PetscCall(VecCreate(PETSC_COMM_SELF, &dlocal));
      PetscCall(DMPlexDistributeField(serial, sf, section, local, moved, dlocal));
      PetscCall(DMClone(dist, &dfdm));
      PetscCall(DMSetLocalSection(dfdm, moved));
      PetscCall(PetscSectionDestroy(&moved));
      PetscCall(to_global(dfdm, dlocal, &global));
      PetscCall(VecDestroy(&dlocal));
      PetscCall(DMDestroy(&dfdm));  // the Vec keeps its DM
    }
    PetscCall(VecDestroy(&local));
    PetscCall(DMDestroy(&fdm));
    PetscCallCXX(out_fields->push_back(global));
  }
  PetscCall(PetscSFDestroy(&sf));
  if (dist) {
    *out = dist;
  } else {
    PetscCall(PetscObjectReference((PetscObject)serial));
    *out = serial;
  }
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
