// Per-vertex move constraints from the vertex classification (vert2class,
// see mesh/classify.hpp) and the tags of the vertex's boundary triangles.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"
#include "operators/reinsert.hpp"

namespace lamina {

// One constraint per vertex:
//  - Interior: interior();
//  - Surface:  surface(tag of its boundary triangles; the smallest if several);
//  - Ridge:    ridge(a, b) with the two smallest distinct tags of its
//              triangles; ridge(t, t) for a feature-angle ridge inside ONE tag;
//  - Corner, Dead, Unknown: corner() (never moves).
// A Surface or Ridge vertex without a boundary triangle gets corner().
std::vector<MoveConstraint> vertex_constraints(const Mesh& m);

}  // namespace lamina
