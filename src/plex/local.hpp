// Internal to src/plex: a rank's local view of an interpolated tet DMPlex,
// in Mesh conventions (positively oriented tets, outward triangles), and the
// small PETSc helpers shared by the bridge's files.
#pragma once

#include <petscdmplex.h>
#include <petscsf.h>

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "mesh/mesh.hpp"
#include "plex/plex.hpp"

namespace lamina::plex::detail {

// The local cells of a DM, vertices numbered p - vStart (all local vertices).
struct LocalView {
  PetscInt vStart = 0, vEnd = 0;          // vertex stratum
  PetscInt cStart = 0, cEnd = 0;          // cell stratum
  std::vector<double> vert2coords;        // stride 3, local vertices
  std::vector<char> vert2shared;          // 1: in the point SF (leaf or root with degree > 0)
  std::vector<int> vert2owner;            // owner rank of each local vertex
  std::vector<Index> vert2ref;            // "Vertex Sets" value, 0 when none
  std::vector<PetscInt> tet2verts;        // stride 4, local vertex ids, Mesh orientation
  std::vector<Index> tet2tag;             // "Cell Sets" value, 0 when none
  std::vector<int> tet2layer;             // "lamina_layer" value, -1 when none
  std::vector<PetscInt> tri2verts;        // stride 3: true boundary faces, outward
  std::vector<Index> tri2tag;             // "Face Sets" value, 0 when none
  std::vector<PetscInt> tri2face;         // DM face point of each triangle
  std::vector<char> face2interface;       // per 4*t+i: face is shared with another rank
  std::vector<PetscInt> edge2verts;       // stride 2: edges with an "Edge Sets" value
  std::vector<Index> edge2tag;            // their "Edge Sets" value
  std::vector<char> edge2owned;           // 1: this rank owns the edge point
};

// Not collective (but the point SF degree computation is: call on all ranks).
// dm must be an interpolated 3D tet DMPlex (overlap 0 when distributed).
PetscErrorCode read_local_view(DM dm, LocalView* view);

// Marks points of [pStart, pEnd) that are shared through the point SF
// (leaves and roots of degree > 0); point2owner gets the owner rank
// (this rank for roots). Collective.
PetscErrorCode shared_points(DM dm, std::vector<char>* point2shared, std::vector<int>* point2owner);

// Vertex points (in [vStart, vEnd)) of a point's closure, in closure order.
PetscErrorCode closure_vertices(DM dm, PetscInt point, std::vector<PetscInt>* verts);

// Labels the join of n vertex points (an edge for 2, a face for 3) with
// value in label name; errors naming the vertices when they span no point.
PetscErrorCode label_join(DM dm, const char* name, PetscInt n, const PetscInt pts[], PetscInt value);

using plex::agree;  // plex.hpp

// Not collective. Gives dm (a fresh DMPLEX of dimension 3) the interpolated
// topology of nc tets on nv vertices: cells[4c..4c+3] are vertex numbers in
// DMPlex orientation. Points: cells [0, nc), vertices [nc, nc + nv), then
// faces, then edges, numbered, arranged and oriented as DMPlexInterpolate
// does (interpolate.cpp). No coordinates.
PetscErrorCode build_interpolated_tets(DM dm, PetscInt nc, PetscInt nv, const PetscInt cells[]);

// Collective. Moves every local cell c to rank cell2target[c] (one
// DMPlexDistribute with a shell partition); on one rank *moved is dm with a
// new reference. repartition.cpp.
PetscErrorCode migrate(DM dm, const std::vector<PetscInt>& cell2target, DM* moved);

// The cell label of the boundary-layer index (values >= 0; -1: none).
constexpr const char* kLayerLabel = "lamina_layer";

// Label value or fallback when the label or value is absent.
PetscErrorCode label_value(DM dm, const char* name, PetscInt point, PetscInt fallback, PetscInt* value);

// Pushes an error handler that records the first PETSc error message
// (without printing) for the lifetime of the object.
class ErrorCapture {
 public:
  ErrorCapture();
  ~ErrorCapture();
  ErrorCapture(const ErrorCapture&) = delete;
  ErrorCapture& operator=(const ErrorCapture&) = delete;
  // "function: message" of the first error since construction, "" if none.
  const std::string& message() const { return message_; }

 private:
  static PetscErrorCode handler(MPI_Comm comm, int line, const char* func, const char* file, PetscErrorCode n,
                                PetscErrorType p, const char* mess, void* ctx);
  std::string message_;
};

// Throws lamina::Error "<what>: <PETSc message>" when ierr != 0.
void throw_on_petsc_error(PetscErrorCode ierr, const ErrorCapture& capture, const std::string& what);

// The MPI type of double and the fixed-width integers (PetscInt, Index).
template <typename T>
MPI_Datatype mpi_type() {
  static_assert(std::is_same_v<T, double> || std::is_same_v<T, std::int32_t> || std::is_same_v<T, std::int64_t>);
  if constexpr (std::is_same_v<T, double>) return MPI_DOUBLE;
  else if constexpr (std::is_same_v<T, std::int32_t>) return MPI_INT32_T;
  else return MPI_INT64_T;
}

// Gathers every rank's vector onto rank 0 (concatenated in rank order).
template <typename T>
PetscErrorCode gather_to_root(MPI_Comm comm, const std::vector<T>& local, std::vector<T>* all) {
  PetscMPIInt rank, size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  const int n = static_cast<int>(local.size());
  std::vector<int> counts(rank == 0 ? size : 0), displs(rank == 0 ? size : 0);
  PetscCallMPI(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm));
  int total = 0;
  for (int r = 0; r < static_cast<int>(counts.size()); ++r) {
    displs[r] = total;
    total += counts[r];
  }
  PetscCallCXX(all->assign(total, T()));
  PetscCallMPI(MPI_Gatherv(local.data(), n, mpi_type<T>(), all->data(), counts.data(), displs.data(), mpi_type<T>(), 0, comm));
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex::detail
