// The validity checker: a structured report listing offending entities.
//
// Checks, independently of any stored state being right:
//  - non-positive tets (exact orientation sign <= 0);
//  - asymmetric adjacency (link of (t,i) does not point back, or points to a
//    face with different vertices);
//  - internal faces not shared by exactly two tets (recomputed from tet2verts
//    by hashing, not from tet2tets): a face of 3+ tets, or a face of one tet
//    with no boundary triangle;
//  - boundary triangles not matching exactly one tet face, or matching it
//    with inward orientation;
//  - a boundary surface that is not closed and manifold (edge used by a
//    number of triangles other than 2) or not consistently oriented (edge of
//    2 triangles running the same way); faces allowed open by open_face_ok
//    count as surface triangles here;
//  - out-of-range vertex ids and array sizes that disagree (reported, never
//    read out of bounds);
//  - unreferenced vertices; duplicate tets (same vertex set); dead tets still
//    linked; vert2tet pointing at a tet not containing the vertex;
//  - prisms and pyramids (hybrid records) with an inverted corner, which a
//    solver taking the element whole would see even when its tets are
//    positive (hybrid_corners_consistent).
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

struct CheckOptions {
  bool check_orientation = true;
  bool check_adjacency = true;   // stored tet2tets / tri2face symmetry
  bool check_boundary = true;    // closed, manifold surface
  bool allow_unreferenced_vertices = false;
  // Faces of tets marked here may lack a neighbour (partition interiors:
  // faces on the partition interface are open). Empty: none.
  std::vector<char> open_face_ok;  // per tet face (4*t+i), optional
};

struct ValidityReport {
  std::vector<Index> nonpositive_tets;
  std::vector<FaceLink> asymmetric_faces;      // 4*t+i
  std::vector<FaceLink> unmatched_faces;       // 4*t+i: one tet, no triangle
  std::vector<std::array<Index, 3>> overshared_faces;  // vertex triples in 3+ tets
  std::vector<Index> unmatched_tris;           // triangle on no tet face
  std::vector<Index> multiply_matched_tris;    // duplicate triangle / on an internal face
  std::vector<Index> inward_tris;              // oriented into the domain
  std::vector<std::array<Index, 2>> nonmanifold_edges;  // boundary edge with != 2 triangles (open or 3+)
  std::vector<Index> unreferenced_verts;
  std::vector<std::array<Index, 2>> duplicate_tets;
  std::vector<Index> bad_vert2tet;             // vertices whose vert2tet is wrong
  std::vector<Index> bad_vertex_ids;           // tets/tris referencing out-of-range vertices (tet ids)
  // Added by the checker (not in the first contract):
  std::vector<Index> bad_tri_vertex_ids;       // triangles referencing out-of-range vertices
  std::vector<Index> bad_tri_links;            // tri2face missing or not pointing back (tri ids)
  std::vector<std::array<Index, 2>> misoriented_edges;  // boundary edge of 2 triangles in the same direction
  std::vector<std::string> size_mismatches;    // arrays whose size disagrees with the entity counts
  std::vector<Index> inverted_hybrid_corners;  // hybrid records (prism, pyramid) with a corner of the wrong sign
  // {t, v0, v1, v2, v3} for every tet listed above (sorted by t), so that
  // summary() can print vertices without the mesh.
  std::vector<std::array<Index, 5>> tet_vertices;

  bool ok() const;
  std::size_t num_problems() const;
  // Human-readable, listing at most max_list entities per kind.
  std::string summary(std::size_t max_list = 10) const;
  // (kind, count) for every kind, in a fixed order, with stable snake_case
  // names (same as the member names): for JSON output.
  std::vector<std::pair<std::string, std::size_t>> counts() const;
};

ValidityReport check_mesh(const Mesh& m, const CheckOptions& options = {});

}  // namespace lamina
