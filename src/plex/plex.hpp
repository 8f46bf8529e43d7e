// The DMPlex bridge: the only place that converts between Mesh and PETSc.
//
// PETSc conventions at this seam: every function returns PetscErrorCode,
// wraps PETSc calls in PetscCall and C++ that may throw in PetscCallCXX, and
// says whether it is collective. Orientation: DMPlex wants tets with
// det[v1-v0, v2-v0, v3-v0] < 0, the opposite of Mesh; conversion swaps two
// vertices each way. Labels: "Face Sets" (boundary triangle tags), "Cell
// Sets" (region tags), as the Gmsh reader and PETSc adaptors use.
#pragma once

#include <petscdmplex.h>

#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina::plex {

// Collective. Builds an interpolated serial DMPlex on comm from m, which is
// read on rank 0 only (other ranks may pass an empty mesh); distribute after.
// Hybrid records are not carried (the DM holds tets).
PetscErrorCode mesh_to_dmplex(MPI_Comm comm, const Mesh& m, DM* dm);

// Collective. Gathers dm (serial or distributed) onto rank 0 as a Mesh with
// the same vertices, tets, boundary triangles and tags; other ranks get an
// empty mesh. Adjacency is built. Vertex order: by global vertex number.
PetscErrorCode dmplex_to_mesh(DM dm, Mesh* m);

// A rank's share of a distributed mesh, handed to the local operators.
struct PartitionInterior {
  Mesh mesh;                       // the rank's cells (overlap 0), adjacency built
  std::vector<char> tet2frozen;    // 1: touches the partition interface, operators must not touch it
  std::vector<PetscInt> vert2global; // global vertex number of each local vertex
  std::vector<int> vert2owner;     // owner rank of each local vertex
  std::vector<char> face2interface;  // per 4*t+i: 1 when the face lies on the partition interface
};

// Collective. Extracts this rank's cells of a distributed (overlap 0) dm.
PetscErrorCode extract_partition_interior(DM dm, PartitionInterior* part);

// Collective. Rebuilds one distributed DMPlex from every rank's (possibly
// changed) partition: cells keep their rank, vertices keep their global
// number where they had one and new vertices get fresh numbers; labels
// "Face Sets" and "Cell Sets" are rebuilt.
PetscErrorCode rebuild_distributed(MPI_Comm comm, const PartitionInterior& part, DM* dm);

// Collective. Repartitions a distributed dm (DMPlexDistribute on it) so that
// former partition-interface cells become interior on some rank.
PetscErrorCode repartition(DM dm, DM* moved);

// Collective. HDF5 through PETSc's DMPlex viewer plus an XDMF file beside it
// (path with .xmf) for ParaView. Written atomically (temporary, renamed).
PetscErrorCode write_dmplex_h5(DM dm, const std::string& path);
// Collective. Loads on rank 0 (PETSc 3.18 DMLoad), interpolated, labels kept.
PetscErrorCode read_dmplex_h5(MPI_Comm comm, const std::string& path, DM* dm);

// Convenience for the CLI and tests (PETSc must be initialised): file <-> Mesh
// through DMPlex on PETSC_COMM_SELF. Throw lamina::Error on failure.
void write_mesh_h5(const Mesh& m, const std::string& path);
Mesh read_mesh_h5(const std::string& path);

}  // namespace lamina::plex
