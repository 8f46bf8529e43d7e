// The "most normal" normal of a vertex (the paper's optimal normal, [2]).
//
// Given the unit normals n_i of the interface faces around a vertex, the
// direction n maximising min_i n . n_i is x / |x| where x solves the small
// quadratic programme
//     minimise |x|^2  subject to  n_i . x >= 1  for every i.
// x itself is the step that offsets every incident face plane by at least
// one unit, and exactly one unit for the active faces: a layer of height h
// moves the vertex by h x, so ridges get the full height, not cos(angle) of
// it.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

struct MostNormal {
  bool ok = false;     // false: the cone of visible directions is empty
  Vec3 x{0, 0, 0};     // the QP solution (|x| >= 1)
  Vec3 n{0, 0, 0};     // x / |x|
  double visibility = 0;  // min_i n . n_i (> 0 when ok)
};

// Solves the QP through its dual: x = p / |p|^2 where p is the point of the
// convex hull of the normals nearest the origin (Gilbert's iteration, a
// simplex of at most three normals, a few steps). ok is false when count is
// 0, some normal is not finite, or |p| (the best visibility) is below 1e-9:
// the hull holds the origin (antipodal normals, a saddle). When ok,
// n_i . x >= 1 for every i up to rounding, |x| = 1 / visibility, and x is
// the optimum to rounding, including nearly parallel and repeated normals.
// normals must be unit; count is small (a vertex's faces, up to ~40).
MostNormal most_normal(const Vec3* normals, int count);

// The same within the plane of unit normal `plane` (a column sliding on a
// symmetry plane): the in-plane direction n maximising min_i n . n_i, with
// x = n / visibility when that is positive. Exact: the maximum of the lower
// envelope of the sinusoids n(a) . n_i is at the peak of one (a normal's
// projection) or where two cross, and every candidate is evaluated
// (O(count^3): for sliding columns only). ok is false when count is 0, a
// normal is not finite, or the best visibility is below 1e-9; visibility is
// then still the best value (possibly negative) and n its direction.
MostNormal most_normal_in_plane(const Vec3* normals, int count, const Vec3& plane);

}  // namespace lamina
