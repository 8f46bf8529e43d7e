// A rank's local view of an interpolated tet DMPlex in Mesh conventions.
#include "plex/local.hpp"

#include <algorithm>
#include <utility>

#include "base/error.hpp"
#include "mesh/predicates.hpp"

namespace lamina::plex::detail {

PetscErrorCode label_value(DM dm, const char* name, PetscInt point, PetscInt fallback, PetscInt* value) {
  DMLabel label = nullptr;
  PetscFunctionBeginUser;
  *value = fallback;
  PetscCall(DMGetLabel(dm, name, &label));
  if (!label) PetscFunctionReturn(0);
  PetscInt v = -1;
  PetscCall(DMLabelGetValue(label, point, &v));
  if (v != -1) *value = v;
  PetscFunctionReturn(0);
}

namespace {

// The edge point between vertex points a and b (-1: none), from a's support.
PetscErrorCode edge_between(DM dm, PetscInt a, PetscInt b, PetscInt* edge) {
  PetscInt n;
  const PetscInt* support;
  PetscFunctionBeginUser;
  *edge = -1;
  PetscCall(DMPlexGetSupportSize(dm, a, &n));
  PetscCall(DMPlexGetSupport(dm, a, &support));
  for (PetscInt k = 0; k < n && *edge < 0; ++k) {
    const PetscInt* cone;
    PetscCall(DMPlexGetCone(dm, support[k], &cone));
    if (cone[0] == b || cone[1] == b) *edge = support[k];
  }
  PetscFunctionReturn(0);
}

// The face point with vertex points a, b, c (-1: none): a face on edge ab
// one of whose edges has c.
PetscErrorCode face_of(DM dm, PetscInt a, PetscInt b, PetscInt c, PetscInt* face) {
  PetscInt e, n;
  const PetscInt* support;
  PetscFunctionBeginUser;
  *face = -1;
  PetscCall(edge_between(dm, a, b, &e));
  if (e < 0) PetscFunctionReturn(0);
  PetscCall(DMPlexGetSupportSize(dm, e, &n));
  PetscCall(DMPlexGetSupport(dm, e, &support));
  for (PetscInt k = 0; k < n && *face < 0; ++k) {
    PetscInt m;
    const PetscInt* edges;
    PetscCall(DMPlexGetConeSize(dm, support[k], &m));
    PetscCall(DMPlexGetCone(dm, support[k], &edges));
    for (PetscInt j = 0; j < m && *face < 0; ++j) {
      const PetscInt* ends;
      PetscCall(DMPlexGetCone(dm, edges[j], &ends));
      if (ends[0] == c || ends[1] == c) *face = support[k];
    }
  }
  PetscFunctionReturn(0);
}

}  // namespace

// Not DMPlexGetFullJoin: its work arrays grow as the largest support size to
// the depth, which a vertex of a few hundred edges (an anisotropic mesh)
// makes too large to allocate.
PetscErrorCode label_join(DM dm, const char* name, PetscInt n, const PetscInt pts[], PetscInt value) {
  PetscInt point = -1;
  PetscFunctionBeginUser;
  if (n == 2) PetscCall(edge_between(dm, pts[0], pts[1], &point));
  else if (n == 3) PetscCall(face_of(dm, pts[0], pts[1], pts[2], &point));
  PetscCheck(point >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: vertex points %" PetscInt_FMT " %" PetscInt_FMT " %" PetscInt_FMT " span no %s of the mesh",
             name, pts[0], pts[1], n > 2 ? pts[2] : -1, n == 2 ? "edge" : "face");
  PetscCall(DMSetLabelValue(dm, name, point, value));
  PetscFunctionReturn(0);
}

PetscErrorCode closure_vertices(DM dm, PetscInt point, std::vector<PetscInt>* verts) {
  PetscInt vStart, vEnd, n = 0, *pts = nullptr;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(DMPlexGetTransitiveClosure(dm, point, PETSC_TRUE, &n, &pts));
  verts->clear();
  for (PetscInt k = 0; k < n; ++k)
    if (pts[2 * k] >= vStart && pts[2 * k] < vEnd) verts->push_back(pts[2 * k]);
  PetscCall(DMPlexRestoreTransitiveClosure(dm, point, PETSC_TRUE, &n, &pts));
  PetscFunctionReturn(0);
}

PetscErrorCode shared_points(DM dm, std::vector<char>* point2shared, std::vector<int>* point2owner) {
  PetscSF sf;
  PetscInt pStart, pEnd, nroots, nleaves;
  const PetscInt* ilocal = nullptr;
  const PetscSFNode* iremote = nullptr;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)dm), &rank));
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCallCXX(point2shared->assign(pEnd - pStart, 0));
  PetscCallCXX(point2owner->assign(pEnd - pStart, rank));
  PetscCall(DMGetPointSF(dm, &sf));
  PetscCall(PetscSFGetGraph(sf, &nroots, &nleaves, &ilocal, &iremote));
  if (nroots < 0) PetscFunctionReturn(0);  // serial: graph never set
  for (PetscInt i = 0; i < nleaves; ++i) {
    const PetscInt p = ilocal ? ilocal[i] : i;
    (*point2shared)[p - pStart] = 1;
    (*point2owner)[p - pStart] = static_cast<int>(iremote[i].rank);
  }
  const PetscInt* degree = nullptr;
  PetscCall(PetscSFComputeDegreeBegin(sf, &degree));
  PetscCall(PetscSFComputeDegreeEnd(sf, &degree));
  for (PetscInt p = 0; p < nroots && p < pEnd - pStart; ++p)
    if (degree[p] > 0) (*point2shared)[p] = 1;
  PetscFunctionReturn(0);
}

namespace {

PetscErrorCode read_coordinates(DM dm, LocalView* view) {
  Vec coords;
  PetscSection section;
  const PetscScalar* array;
  PetscFunctionBeginUser;
  PetscCall(DMGetCoordinatesLocal(dm, &coords));
  PetscCall(DMGetCoordinateSection(dm, &section));
  PetscCall(VecGetArrayRead(coords, &array));
  PetscCallCXX(view->vert2coords.assign(3 * (view->vEnd - view->vStart), 0.0));
  for (PetscInt v = view->vStart; v < view->vEnd; ++v) {
    PetscInt off, dof;
    PetscCall(PetscSectionGetDof(section, v, &dof));
    PetscCall(PetscSectionGetOffset(section, v, &off));
    PetscCheck(dof == 3, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "vertex point %" PetscInt_FMT " has %" PetscInt_FMT " coordinates, expected 3", v, dof);
    for (int d = 0; d < 3; ++d) view->vert2coords[3 * (v - view->vStart) + d] = PetscRealPart(array[off + d]);
  }
  PetscCall(VecRestoreArrayRead(coords, &array));
  PetscFunctionReturn(0);
}

// Positively oriented (Mesh convention) local vertex ids of cell c.
PetscErrorCode oriented_cell(DM dm, const LocalView& view, PetscInt c, std::vector<PetscInt>& scratch, PetscInt out[4]) {
  PetscFunctionBeginUser;
  PetscCall(closure_vertices(dm, c, &scratch));
  PetscCheck(scratch.size() == 4, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "cell %" PetscInt_FMT " has %d vertices; only tetrahedra are supported", c, (int)scratch.size());
  for (int k = 0; k < 4; ++k) out[k] = scratch[k] - view.vStart;
  // The exact sign: a thin tet (an anisotropic mesh's) can have a floating
  // determinant of the wrong sign, and would come out inverted.
  const double* x = view.vert2coords.data();
  auto point = [x](PetscInt v) { return Vec3{x[3 * v], x[3 * v + 1], x[3 * v + 2]}; };
  if (orient3d_sign(point(out[0]), point(out[1]), point(out[2]), point(out[3])) < 0) std::swap(out[0], out[1]);
  PetscFunctionReturn(0);
}

// Adds the faces of cell number t (point c) to the view: boundary triangles
// (support size 1, not shared) outward, and interface flags.
PetscErrorCode add_cell_faces(DM dm, LocalView* view, const std::vector<char>& shared, PetscInt pStart, PetscInt c, Index t,
                              std::vector<PetscInt>& scratch) {
  const PetscInt* cone;
  PetscInt coneSize;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetConeSize(dm, c, &coneSize));
  PetscCall(DMPlexGetCone(dm, c, &cone));
  PetscCheck(coneSize == 4, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "cell %" PetscInt_FMT " has %" PetscInt_FMT " faces; need an interpolated tet mesh", c, coneSize);
  const PetscInt* tv = &view->tet2verts[4 * t];
  for (PetscInt k = 0; k < 4; ++k) {
    const PetscInt f = cone[k];
    PetscInt support;
    PetscCall(DMPlexGetSupportSize(dm, f, &support));
    if (support != 1) continue;
    PetscCall(closure_vertices(dm, f, &scratch));
    int opposite = -1;
    for (int i = 0; i < 4; ++i)
      if (std::find(scratch.begin(), scratch.end(), tv[i] + view->vStart) == scratch.end()) opposite = i;
    PetscCheck(scratch.size() == 3 && opposite >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "face %" PetscInt_FMT " of cell %" PetscInt_FMT " is not a triangle of it", f, c);
    if (shared[f - pStart]) {
      view->face2interface[4 * t + opposite] = 1;
      continue;
    }
    PetscInt tag;
    PetscCall(label_value(dm, "Face Sets", f, 0, &tag));
    for (int j = 0; j < 3; ++j) view->tri2verts.push_back(tv[kFaceVerts[opposite][j]]);
    view->tri2tag.push_back(static_cast<Index>(tag));
    view->tri2face.push_back(f);
  }
  PetscFunctionReturn(0);
}

// Vertex Sets values and labelled edges.
PetscErrorCode read_vertex_and_edge_sets(DM dm, LocalView* view, const std::vector<int>& owner, PetscInt pStart) {
  PetscMPIInt rank;
  PetscInt eStart, eEnd;
  std::vector<PetscInt> verts;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)dm), &rank));
  PetscCallCXX(view->vert2ref.assign(view->vEnd - view->vStart, 0));
  for (PetscInt v = view->vStart; v < view->vEnd; ++v) {
    PetscInt ref;
    PetscCall(label_value(dm, "Vertex Sets", v, 0, &ref));
    view->vert2ref[v - view->vStart] = static_cast<Index>(ref);
  }
  view->edge2verts.clear();
  view->edge2tag.clear();
  view->edge2owned.clear();
  DMLabel label;
  PetscCall(DMGetLabel(dm, "Edge Sets", &label));
  if (!label) PetscFunctionReturn(0);
  PetscCall(DMPlexGetDepthStratum(dm, 1, &eStart, &eEnd));
  for (PetscInt e = eStart; e < eEnd; ++e) {
    PetscInt tag;
    PetscCall(DMLabelGetValue(label, e, &tag));
    if (tag == -1) continue;
    PetscCall(closure_vertices(dm, e, &verts));
    PetscCheck(verts.size() == 2, PETSC_COMM_SELF, PETSC_ERR_PLIB, "edge %" PetscInt_FMT " has %d vertices", e, (int)verts.size());
    PetscCallCXX(view->edge2verts.insert(view->edge2verts.end(), {verts[0] - view->vStart, verts[1] - view->vStart}));
    PetscCallCXX(view->edge2tag.push_back(static_cast<Index>(tag)));
    PetscCallCXX(view->edge2owned.push_back(owner[e - pStart] == rank ? 1 : 0));
  }
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode read_local_view(DM dm, LocalView* view) {
  PetscInt dim, depth, pStart, pEnd;
  std::vector<char> shared;
  std::vector<int> owner;
  std::vector<PetscInt> scratch;
  PetscFunctionBeginUser;
  PetscCall(DMGetDimension(dm, &dim));
  PetscCall(DMPlexGetDepth(dm, &depth));
  PetscCheck(dim == 3, PetscObjectComm((PetscObject)dm), PETSC_ERR_ARG_WRONG, "DM has dimension %" PetscInt_FMT ", expected 3", dim);
  PetscCall(shared_points(dm, &shared, &owner));
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &view->vStart, &view->vEnd));
  PetscCall(DMPlexGetHeightStratum(dm, 0, &view->cStart, &view->cEnd));
  const PetscInt ncells = view->cEnd - view->cStart;
  PetscCheck(depth == 3 || ncells == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "DM has depth %" PetscInt_FMT "; an interpolated DM (depth 3) is needed", depth);
  PetscCall(read_coordinates(dm, view));
  PetscCallCXX(view->vert2shared.assign(shared.begin() + (view->vStart - pStart), shared.begin() + (view->vEnd - pStart)));
  PetscCallCXX(view->vert2owner.assign(owner.begin() + (view->vStart - pStart), owner.begin() + (view->vEnd - pStart)));
  PetscCallCXX(view->tet2verts.assign(4 * ncells, 0));
  PetscCallCXX(view->tet2tag.assign(ncells, 0));
  PetscCallCXX(view->tet2layer.assign(ncells, -1));
  PetscCallCXX(view->face2interface.assign(4 * ncells, 0));
  view->tri2verts.clear();
  view->tri2tag.clear();
  view->tri2face.clear();
  DMLabel layer_label = nullptr;  // looked up once: it is read for every cell
  PetscCall(DMGetLabel(dm, kLayerLabel, &layer_label));
  for (PetscInt c = view->cStart; c < view->cEnd; ++c) {
    PetscCheck(!shared[c - pStart], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "cell %" PetscInt_FMT " is shared with another rank: the DM must be distributed with overlap 0", c);
    const Index t = static_cast<Index>(c - view->cStart);
    PetscInt tag;
    PetscCall(oriented_cell(dm, *view, c, scratch, &view->tet2verts[4 * t]));
    PetscCall(label_value(dm, "Cell Sets", c, 0, &tag));
    view->tet2tag[t] = static_cast<Index>(tag);
    PetscInt layer = -1;
    if (layer_label) PetscCall(DMLabelGetValue(layer_label, c, &layer));
    view->tet2layer[t] = static_cast<int>(layer);
    PetscCall(add_cell_faces(dm, view, shared, pStart, c, t, scratch));
  }
  PetscCall(read_vertex_and_edge_sets(dm, view, owner, pStart));
  PetscFunctionReturn(0);
}

ErrorCapture::ErrorCapture() { PetscPushErrorHandler(&ErrorCapture::handler, this); }
ErrorCapture::~ErrorCapture() { PetscPopErrorHandler(); }

PetscErrorCode ErrorCapture::handler(MPI_Comm, int line, const char* func, const char* file, PetscErrorCode n,
                                     PetscErrorType p, const char* mess, void* ctx) {
  auto* self = static_cast<ErrorCapture*>(ctx);
  if (self->message_.empty()) {
    const char* text = nullptr;
    PetscErrorMessage(n, &text, nullptr);
    self->message_ = std::string(func ? func : "?") + ": " + (mess && *mess ? mess : (text ? text : "PETSc error"));
  }
  return n;
}

void throw_on_petsc_error(PetscErrorCode ierr, const ErrorCapture& capture, const std::string& what) {
  if (ierr == 0) return;
  throw_error(what, ": ", capture.message().empty() ? std::string("PETSc error ") + std::to_string(ierr) : capture.message());
}

}  // namespace lamina::plex::detail

namespace lamina::plex {

PetscErrorCode agree(MPI_Comm comm, PetscErrorCode ierr) {
  int mine = ierr != 0 ? 1 : 0, any = 0;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm));
  PetscCall(ierr);
  PetscCheck(!any, PETSC_COMM_SELF, PETSC_ERR_LIB, "the operation failed on another rank");
  PetscFunctionReturn(0);
}

}  // namespace lamina::plex
