// Built-in meshes made by our own code (no external mesher).
#pragma once

#include <vector>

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

// The conforming Kuhn split of one lattice cube into 6 positively oriented
// tets (all share the diagonal corner 0 - corner 7). corner[i + 2j + 4k] is
// the vertex at offset (i, j, k) of the cube.
void kuhn_split_cube(const Index corner[8], Index out[6][4]);

// Adds a boundary triangle on every face of a live tet that has no
// neighbour and no triangle, oriented outward, tagged by tag_of(face
// centroid); then rebuilds adjacency.
template <typename TagOf>
void close_boundary(Mesh& m, TagOf tag_of);
// Non-template core of close_boundary: open faces as 4*t+i.
std::vector<FaceLink> open_faces(const Mesh& m);

struct SphereCaseOptions {
  double radius = 0.5;     // the sphere wall
  double half_width = 2.0; // box [-w, w]^3
  int n = 12;              // resolution (cells across the box in each direction)
};
// The built-in curved-wall case: a sphere (tag 7, "sphere") inside a box
// (tags 1..6 as generate_box), tets only, valid, adjacency built.
Mesh generate_sphere_in_box(const SphereCaseOptions& options = {});

template <typename TagOf>
void close_boundary(Mesh& m, TagOf tag_of) {
  for (FaceLink f : open_faces(m)) {
    auto v = m.face_verts(link_tet(f), link_face(f));
    Vec3 c{0, 0, 0};
    for (Index x : v)
      for (int d = 0; d < 3; ++d) c[d] += m.vert2coords[3 * x + d] / 3.0;
    m.add_tri(v[0], v[1], v[2], tag_of(c));
  }
  m.build_adjacency();
}

}  // namespace lamina
