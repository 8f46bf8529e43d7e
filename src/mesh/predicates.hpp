// Geometric predicates with exact sign.
//
// orient3d(a,b,c,d) = det[b-a, c-a, d-a] (six times the signed volume of the
// tet abcd). The sign is exact for any finite double input: a floating-point
// filter decides the easy cases and an exact expansion evaluation decides the
// rest, so near-degenerate boundary-layer tets (aspect ratio 1e5 and more)
// are classified correctly. Validity decisions use the sign; quality choices
// may use the floating value.
#pragma once

#include "mesh/mesh.hpp"

namespace lamina {

// +1, 0 or -1: the exact sign of det[b-a, c-a, d-a].
int orient3d_sign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
// Floating-point value of det[b-a, c-a, d-a] (not exact).
double orient3d_value(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
// Exact sign of the orientation of tet t of m (+1 for a valid tet).
int tet_orientation(const Mesh& m, Index t);

}  // namespace lamina
