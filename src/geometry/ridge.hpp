// Points of the ridge where two surfaces of a model meet, found from the
// surfaces alone, and the check that a curve is that ridge.
#pragma once

#include "geometry/geometry.hpp"

namespace lamina::geom {

// The point of the ridge between surfaces s0 and s1 near p, by alternating
// projections (they converge where the surfaces cross transversally); not
// ok when a surface is missing, a projection fails or they do not settle.
// Needs no curve, so it does not depend on how the model numbers them.
Projection project_to_ridge(const Geometry& g, Index s0, Index s1, const Vec3& p);

// True when `onto`, a curve's projection of `from`, is a point of the ridge
// between s0 and s1: on both surfaces (within max(1e3 tolerance(),
// 1e-3 |onto - from|)) with the curve's tangent across both normals (a
// cosine below 0.05). A curve of another ridge, as from a curve map that
// does not match the mesh's tags, fails it, even at an end it shares with
// this ridge.
bool curve_point_on_ridge(const Geometry& g, Index s0, Index s1, const Projection& onto, const Vec3& from);

}  // namespace lamina::geom
