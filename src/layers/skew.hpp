// Column skew against its geometric bound.
//
// The skew of a prism lateral edge is its angle to the normal of the prism's
// base. One edge is shared by every prism around its column, so where those
// bases turn (ridges, corners, curved walls), no direction of the edge gives
// all of them zero skew: the least possible skew is the best direction's
// worst angle, acos of the most-normal visibility (normals.hpp); for a
// column that slides on a plane, the best direction within that plane; on
// two planes, along their line. What a column shows above that bound is
// what the layer algorithm added; the bound itself is the geometry's.
#pragma once

#include <vector>

#include "layers/layers.hpp"

namespace lamina {

// The least skew (deg) one direction can have over the unit normals,
// within the planes (unit normals; none: any direction; one: in that
// plane; two or more: along the line of the first two). ok is false when
// no direction sees every normal (a saddle: antipodal normals) in 3D.
double least_skew_deg(const std::vector<Vec3>& normals, const std::vector<Vec3>& planes, bool* ok);

// One lateral edge of the face prisms of K (bottom -> top): the largest
// angle to the base normals of the prisms sharing it, and the least
// possible for those bases within the column's sliding planes.
struct LateralEdgeSkew {
  Index column = kInvalid;  // a column the bottom vertex is on
  int layer = 0;            // the layer of the prisms (0: on the wall)
  double skew_deg = 0, least_deg = 0;
};

std::vector<LateralEdgeSkew> lateral_edge_skews(const Mesh& m, const LayerBuilder& b);

// Per column of b (index into b.wall_verts()): the least skew the wall
// geometry leaves the columns of its wall vertex when multi-normals split it:
// the largest over the vertex's sectors (LayerBuilder::wall_vertex_sectors,
// whatever multi_normals is) of their least_skew_deg, in the column's sliding
// planes; 90 for a sector no direction sees (a saddle left whole). Closed
// ridges and smooth fans stay one sector, as one column serves them, so a
// mono-normal column across an open ridge is held to what split columns reach
// there.
std::vector<double> wall_skew_bounds(const Mesh& m, const LayerBuilder& b);

}  // namespace lamina
