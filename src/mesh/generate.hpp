// Built-in meshes made by our own code (no external mesher).
#pragma once

#include "mesh/mesh.hpp"

namespace lamina {

// An n x n x n grid of cubes over [lower, upper], 6 tets per cube (Kuhn
// split, conforming), positively oriented, with one boundary tag per face:
// 1: x = lower, 2: x = upper, 3: y = lower, 4: y = upper, 5: z = lower,
// 6: z = upper (named "xmin", "xmax", ... ). Region tag 1 ("volume").
// Adjacency is built. n >= 1 (throws Error otherwise).
Mesh generate_box(int n, const Vec3& lower = {0, 0, 0}, const Vec3& upper = {1, 1, 1});
// As generate_box with nx, ny, nz cubes per direction.
Mesh generate_box(int nx, int ny, int nz, const Vec3& lower, const Vec3& upper);

struct SphereCaseOptions {
  double radius = 0.5;     // the sphere wall
  double half_width = 2.0; // box [-w, w]^3
  int n = 12;              // resolution (cells across the box in each direction)
};
// The built-in curved-wall case: a sphere (tag 7, "sphere") inside a box
// (tags 1..6 as generate_box), tets only, valid, adjacency built.
Mesh generate_sphere_in_box(const SphereCaseOptions& options = {});

}  // namespace lamina
