// info/check on a distributed mesh (mpiexec -n P): rank 0 reads, the mesh
// goes to DMPlex and is distributed, each rank checks its partition interior
// (faces on the partition interface are allowed open) and the report is
// reduced onto rank 0.
#pragma once

#include <petscdmplex.h>

#include <functional>
#include <string>
#include <vector>

#include "cli.hpp"
#include "report.hpp"

namespace lamina::cli {

// Collective on PETSC_COMM_WORLD. Fills info on rank 0 (counts, tags,
// bounding box, validity, quality of the whole mesh, reduced over ranks).
// want_quality=false skips the quality summary. Throws Error on every rank
// (the same message on rank 0) when the file cannot be read or PETSc fails.
MeshInfo distributed_info(const Context& ctx, const std::string& path, bool want_quality);

// Collective. Rank 0's v on every rank.
void bcast_indices(std::vector<Index>& v);
// Collective. Every rank learns whether `message` (this rank's error, empty
// when none) is empty everywhere; if not, every rank throws Error with the
// message of the lowest rank that failed.
void agree_or_throw(const std::string& message);
// Collective. Runs fn on rank 0; an Error it throws is thrown on every rank
// (any other exception too, as an Error saying it is internal).
void on_root(const Context& ctx, const std::function<void()>& fn);
// Collective. Runs fn (which returns an exit status) on rank 0, as on_root
// does, and returns rank 0's status on every rank.
int status_from_root(const Context& ctx, const std::function<int()>& fn);
// Collective. Throws Error on every rank when ierr is non-zero on any.
void petsc_check(PetscErrorCode ierr, const char* what);
// Collective. m (rank 0; the others pass an empty mesh) as a DMPlex
// distributed with overlap 0; tet2layer (rank 0, may be empty) becomes the
// layer label.
DM distribute_mesh(const Mesh& m, const std::vector<int>& tet2layer);

}  // namespace lamina::cli
