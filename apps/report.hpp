// The mesh report behind `lamina info` / `check` / `demo`: counts by element
// type and tag, bounding box, validity and quality, as text or JSON.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "layers/report.hpp"
#include "mesh/check.hpp"
#include "mesh/mesh.hpp"
#include "mesh/quality.hpp"

namespace lamina::cli {

struct TagCount {
  Index tag = 0;
  std::string name;
  std::int64_t count = 0;
};

// The scaled Jacobian (hybrid_scaled_jacobian) of the hybrid elements of one type.
struct HybridJacobian {
  std::string type;  // "prisms", "pyramids", "hexahedra"
  Distribution values;
};
// Per volume hybrid type present in m.
std::vector<HybridJacobian> hybrid_jacobians(const Mesh& m);
// The same from the layer report's hybrid output.
std::vector<HybridJacobian> hybrid_jacobians(const HybridOutput& h);
// "prisms 0.707 / 0.707 / 0.707 (5360), hexahedra ..." (min / 5 % / median).
std::string hybrid_jacobian_text(const std::vector<HybridJacobian>& h);

struct MeshInfo {
  std::string path;
  int ranks = 1;
  // Elements as written (a prism counts once, not as its 3 tets).
  std::int64_t vertices = 0, tets = 0, prisms = 0, pyramids = 0, hexes = 0, triangles = 0, quads = 0, edges = 0;
  // All simplices, including those forming hybrid elements.
  std::int64_t simplex_tets = 0, simplex_triangles = 0;
  std::vector<TagCount> regions;   // simplex tets per region tag
  std::vector<TagCount> surfaces;  // boundary triangles per surface tag
  Vec3 lower{0, 0, 0}, upper{0, 0, 0};
  bool valid = true;
  std::int64_t problems = 0;
  std::string validity_summary;
  QualityReport quality;
  std::vector<HybridJacobian> hybrid_jacobian;  // serial runs only
  std::vector<std::int64_t> tets_per_rank;  // distributed runs only
};

// Counts, tags and bounding box of m (no validity, no quality).
MeshInfo count_mesh(const Mesh& m);
// count_mesh + check_mesh + quality_report.
MeshInfo mesh_info(const Mesh& m, const std::string& path);

void print_info_text(const MeshInfo& info, std::ostream& os);
void print_info_json(const MeshInfo& info, std::ostream& os);

// Edges of the boundary surface used by a number of triangles other than 2
// (the closed-manifold check, on triangles only).
std::int64_t count_nonmanifold_boundary_edges(const Mesh& m);
// Boundary triangles lying on a tet face with the opposite (inward)
// orientation, as triangle ids.
std::vector<Index> inward_boundary_triangles(const Mesh& m);

}  // namespace lamina::cli
