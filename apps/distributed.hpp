// info/check on a distributed mesh (mpiexec -n P): rank 0 reads, the mesh
// goes to DMPlex and is distributed, each rank checks its partition interior
// (faces on the partition interface are allowed open) and the report is
// reduced onto rank 0.
#pragma once

#include <string>

#include "cli.hpp"
#include "report.hpp"

namespace lamina::cli {

// Collective on PETSC_COMM_WORLD. Fills info on rank 0 (counts, tags,
// bounding box, validity, quality of the whole mesh, reduced over ranks).
// want_quality=false skips the quality summary. Throws Error on every rank
// (the same message on rank 0) when the file cannot be read or PETSc fails.
MeshInfo distributed_info(const Context& ctx, const std::string& path, bool want_quality);

}  // namespace lamina::cli
