// A mesh in an order that depends only on its content: vertices sorted by
// their coordinates, tets, boundary triangles and feature edges by their
// (new) vertex numbers. Operators that walk in index order then give the
// same result whatever order the mesh came in, e.g. however a distributed
// DM was partitioned before it was gathered.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

struct CanonicalOrder {
  Mesh mesh;                     // adjacency built; names carried, hybrids dropped
  std::vector<Index> old2new_verts;  // per old vertex slot (kInvalid: dead)
  std::vector<Index> old2new_tets;   // per old tet slot (kInvalid: dead)
};

// The live vertices and tets of m in canonical order; a tet keeps its
// vertices in the same cyclic order (its orientation), starting from its
// smallest new vertex number. Two meshes with the same content (same
// points, tets, triangles, edges and tags, in any order) give identical
// results (Mesh::same_content, and the same arrays).
CanonicalOrder canonical_order(const Mesh& m);

}  // namespace lamina
