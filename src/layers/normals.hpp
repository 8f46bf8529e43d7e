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

// Solves the QP exactly by enumerating active sets of one, two and three
// constraints (the optimum in 3D has at most three). normals must be unit.
MostNormal most_normal(const Vec3* normals, int count);

}  // namespace lamina
