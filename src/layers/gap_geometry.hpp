// Internal to src/layers: the geometry of layer elements that multi.cpp
// and fans.cpp share.
#pragma once

#include <array>
#include <vector>

#include "mesh/hybrid.hpp"
#include "mesh/mesh.hpp"

namespace lamina::detail {

// Inward unit normal of a wall triangle (wall triangles point out of the domain).
Vec3 inward_normal(const Mesh& m, Index tri);

// Signed volume of a prism, pyramid or hex from its canonical split.
double split_volume(const Mesh& m, HybridType type, const Index* v);

// The element's bottom and top cycles reversed when its split is negative.
void orient_positive(const Mesh& m, HybridType type, std::array<Index, kMaxHybridVerts>& v);

// True when the tets fill exactly the element of vertices v: the faces only
// one of them has are the element's faces, a triangle each, two splitting
// each quad along one of its diagonals.
bool tets_fill(const Mesh& m, const std::vector<Index>& tets, HybridType type, const Index* v);

}  // namespace lamina::detail
