// Surface reprojection through the reinsertion operator: every boundary
// vertex goes onto the geometry of its tag (ridge vertices onto their curve
// when the geometry has one) in one local move, so that thin boundary-layer
// cells over the wall never invert: the cavity swallows what is in the way.
//
// Steps: classify (mesh/classify.hpp) -> per-vertex constraints
// (adapt/constraints.hpp) -> passes over the vertices still to move, each
// one Reinserter::move to its projection; a declined move is retried in k
// sub-steps, then in the next pass (neighbours may have moved). Stops when a
// pass applies nothing. The mesh stays valid: the operator either applies a
// valid change or declines leaving the mesh untouched.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "geometry/geometry.hpp"
#include "mesh/classify.hpp"
#include "mesh/mesh.hpp"
#include "operators/frozen.hpp"
#include "operators/reinsert.hpp"
#include "operators/status.hpp"

namespace lamina {

struct ReprojectOptions {
  bool classify = true;           // false: use the mesh's vert2class as it is
  ClassifyOptions classify_options;
  ReinsertOptions reinsert;
  int max_passes = 5;
  int substeps = 4;               // a declined direct move is tried in this many steps (<= 1: off)
  bool move_ridges = true;        // project ridge vertices onto curves (when the geometry has them)
  // Ridge and corner vertices made by the feature angle inside ONE tag (no
  // feature edge, no curve) go onto that tag's surface: a model's face is
  // smooth inside, the crease is the coarse mesh's. They keep their class,
  // so no cavity removes them.
  bool smooth_within_tag = true;
  // Vertices this close to their target are left (absolute); < 0: the
  // geometry's tolerance() ("on the model"). A zero-length move is not free:
  // the operator re-checks the vertex's fan, and an existing sliver triangle
  // (e.g. at a sharp trailing edge) fails its angle bound.
  double skip_distance = -1;
  // Last fallback for a declined move: the same move with this smaller
  // bound on the angles of the new boundary triangles (<= 0: off). Thin
  // surface strips (sharp trailing edges) have triangles below the default.
  double relaxed_min_angle_deg = 0.05;
  // Curve of the ridge between surface tags (a, b), a <= b, when the mesh
  // has no feature edge there (a DiscreteGeometry is asked by itself).
  std::map<std::pair<Index, Index>, Index> ridge_curves;
  // Tets no move may take (a partition interface, boundary-layer tets). A
  // candidate in a frozen tet is not tried: its cavity would start with it.
  const FrozenSet* frozen = nullptr;
};

struct ReprojectReport {
  geom::DistanceReport before, after;
  Index candidates = 0;        // Surface and Ridge vertices considered
  Index moved = 0;             // vertices whose move applied
  Index already_on = 0;        // within skip_distance of their target
  Index no_entity = 0;         // tag/curve absent from the geometry, or projection failed
  Index ridges_left = 0;       // ridge vertices with no curve to project on
  Index within_tag = 0;        // in-tag feature-angle ridges/corners projected onto their surface
  Index swallowed = 0;         // candidates that disappeared in another vertex's cavity
  Index frozen = 0;            // candidates off the model in a frozen tet: not tried (a later pass may free them)
  Index by_substeps = 0;       // moves that needed sub-steps
  Index by_relaxed_angle = 0;  // moves that needed the relaxed angle bound
  StatusCounts final_status;   // per candidate: Applied or the last reason it was declined
  StatusCounts calls;          // every Reinserter::move call
  std::int64_t removed_vertices = 0;  // vertices swallowed by cavities (all moves)
  std::int64_t steiner_points = 0;
  std::vector<Index> declined_vertices;  // candidates still off the model at the end (their last status: final_status)
  int passes = 0;
  double seconds = 0;
  std::string summary() const;  // a few lines for the CLI
};

ReprojectReport reproject_surface(Mesh& m, const geom::Geometry& g, const ReprojectOptions& options = {});

}  // namespace lamina
