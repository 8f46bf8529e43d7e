// Edge collapse: a vertex v disappears into its neighbour u.
//
// The tets of the shell of edge u-v are removed and v is replaced by u in the
// rest of its ball; boundary triangles follow (those on u-v are removed, the
// others of v turn into u's). Applied only when
//  - every new tet is positive (exact predicates): u then sees every face of
//    v's link that it is not on, so the new tets tile the old ball exactly;
//  - a boundary vertex v collapses along a boundary edge u-v carrying every
//    surface tag of v, each moved boundary triangle turns at most
//    max_surface_turn_deg, and no face of a removed tet ends up with a
//    boundary triangle on both sides;
//  - no frozen tet and no feature edge is in the way.
// Otherwise the call declines with a Status and the mesh is bit-identical.
// Hybrid records that contain v are dropped.
#pragma once

#include "mesh/mesh.hpp"
#include "operators/frozen.hpp"
#include "operators/status.hpp"

namespace lamina {

struct CollapseOptions {
  double max_surface_turn_deg = 1.0;  // a moved boundary triangle may turn this much
};

Status collapse_vertex(Mesh& m, Index v, Index u, const FrozenSet* frozen = nullptr,
                       const CollapseOptions& options = {});

}  // namespace lamina
