// Vertex classification: fills Mesh::vert2class from the boundary triangles'
// tags, the dihedral angles between adjacent boundary triangles and the
// mesh's feature edges.
//
//  - Interior: no boundary triangle contains the vertex.
//  - Surface:  its boundary triangles have one tag and no ridge edge meets it.
//  - Ridge:    on a ridge edge: a boundary edge between two tags, an edge
//              whose dihedral angle (angle between the outward normals of its
//              two triangles) exceeds feature_angle_deg, a non-manifold
//              boundary edge (not 2 triangles), or a feature edge (edge2verts).
//  - Corner:   3+ ridge edges, a single ridge edge (a ridge end), two ridge
//              edges turning by more than feature_angle_deg (a cone point),
//              or boundary triangles of more than 2 tags.
// Dead vertices stay Dead; vertices no live tet uses stay Unknown. The
// overrides are applied last.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

struct ClassifyOptions {
  double feature_angle_deg = 40.0;
  bool use_feature_edges = true;  // edge2verts edges are ridges
  std::vector<std::pair<Index, VertexClass>> overrides;
};

void classify_vertices(Mesh& m, const ClassifyOptions& options = {});

// The ridge edges found by the rules above, as sorted (min, max) pairs,
// sorted and unique.
std::vector<std::array<Index, 2>> ridge_edges(const Mesh& m, const ClassifyOptions& options = {});

// The sorted distinct tags of each vertex's boundary triangles, as CSR: the
// tags of v are tags[offset[v] .. offset[v+1]).
struct VertexTags {
  std::vector<Index> offset;  // num_verts + 1
  std::vector<Index> tags;
  Index count(Index v) const { return offset[v + 1] - offset[v]; }
  const Index* begin(Index v) const { return tags.data() + offset[v]; }
};
VertexTags vertex_tags(const Mesh& m);
// The distinct vertices of the boundary triangles with this tag, ascending.
std::vector<Index> surface_vertices(const Mesh& m, Index tag);

struct ClassCounts {
  Index unknown = 0, interior = 0, surface = 0, ridge = 0, corner = 0, dead = 0;
};
ClassCounts count_classes(const Mesh& m);

}  // namespace lamina
