// Feature detection on an interface surface (issue 5, section 1): ridges
// (tag borders and creases above a feature angle), each open (convex) or
// closed (concave) as seen from the volume the layers grow into; ridge
// vertices; corners with their pattern of incident ridges; saddle vertices
// where no single direction sees all incident faces (the paper's F117
// corners: most_normal(...).ok == false).
//
// The interface surface is any oriented triangle set over the vertices of a
// Mesh: the wall triangles for the first layer, the frontier between the
// previous layer and the rest afterwards. Its faces are oriented so that the
// right-hand normal (b-a)x(c-a) points INTO the volume the layers grow into
// (the reverse of the mesh's outward boundary triangles).
//
// Sign convention. For an edge a->b of face f1 (normal n1) shared with f2
// (normal n2), the signed turn is atan2((n1 x n2) . t, n1 . n2) with t the
// unit direction a->b: positive when the surface folds away from the volume
// (open, convex: a cube edge seen from outside, a trailing edge; normals
// diverge), negative when it folds towards it (closed, concave: a step's foot;
// normals cross). The volume-side angle is 180 deg + turn.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

struct InterfaceSurface {
  std::vector<std::array<Index, 3>> faces;  // oriented: normal into the layer volume
  std::vector<Index> face2tag;              // tag per face; empty: all faces tag 0
};

// The wall triangles of m with the given surface tags, reversed so their
// normals point into the domain. Throws Error naming a tag with no triangle.
InterfaceSurface wall_interface(const Mesh& m, const std::vector<Index>& wall_tags);

struct FeatureOptions {
  double feature_angle_deg = 30.0;  // |turn| above this: a crease ridge
  double flat_angle_deg = 1.0;      // |turn| below this on a tag border: Flat
};

enum class RidgeKind : std::uint8_t {
  Convex = 0,   // open: volume-side angle > 180 deg, normals diverge
  Concave = 1,  // closed: volume-side angle < 180 deg, normals cross
  Flat = 2,     // a tag border without a crease (|turn| < flat angle)
};
const char* to_string(RidgeKind k);

struct Ridge {
  Index a = kInvalid, b = kInvalid;          // a -> b is the edge's direction in faces[0]
  std::array<Index, 2> faces{kInvalid, kInvalid};  // interface face indices
  RidgeKind kind = RidgeKind::Flat;
  double turn_deg = 0;          // signed turn (> 0 convex)
  double volume_angle_deg = 180;  // 180 + turn
  bool tag_border = false;      // the two faces carry different tags
};

// A chain of ridge edges between two corners (or a closed loop with no
// corner): one curve of the geometry. All its edges have the same kind
// (a vertex where the kind changes is a corner).
struct RidgeLine {
  std::vector<Index> verts;  // mesh vertices along the chain (closed: first not repeated)
  RidgeKind kind = RidgeKind::Flat;
  bool closed = false;
  double min_turn_deg = 0, max_turn_deg = 0;  // over its edges (signed)
};

// Per interface vertex: the incident ridge pattern and its visibility.
struct FeatureVertex {
  Index vert = kInvalid;  // mesh vertex
  int faces = 0;          // incident interface faces
  int convex = 0, concave = 0, flat = 0;  // incident ridges by kind
  int border = 0;         // incident edges with one face (open surface border)
  int nonmanifold = 0;    // incident edges with 3+ faces
  bool ridge = false;     // on at least one ridge
  bool corner = false;    // ridge count != 2, mixed kinds, kink > feature angle, or non-manifold
  bool saddle = false;    // most_normal of the incident face normals has no solution
  double visibility = 0;  // min_i n . n_i of the most normal n (0 when saddle)
  int ridges() const { return convex + concave + flat; }
};

struct FeatureReport {
  FeatureOptions options;
  Index faces = 0, edges = 0;
  std::vector<FeatureVertex> vertices;  // every interface vertex, by increasing mesh id
  std::vector<Ridge> ridges;             // ridge edges
  std::vector<RidgeLine> lines;          // ridge edges chained between corners
  std::vector<std::array<Index, 2>> border_edges;       // edges with one face
  std::vector<std::array<Index, 2>> nonmanifold_edges;  // edges with 3+ faces

  Index count_ridges(RidgeKind k) const;
  Index count_lines(RidgeKind k) const;
  Index count_ridge_verts() const;
  Index count_corners() const;
  // Corners whose ridges are all convex (all concave); mixed otherwise.
  Index count_convex_corners() const;
  Index count_concave_corners() const;
  Index count_mixed_corners() const;
  Index count_saddles() const;
  std::vector<Index> saddle_verts() const;
  // Corner patterns "<convex>x<concave>" (e.g. "3x0" for a cube corner) -> count.
  std::map<std::string, Index> corner_patterns() const;
  // The feature of mesh vertex v, or nullptr when v is not on the interface.
  const FeatureVertex* find(Index v) const;
};

// Throws Error for a face with an out-of-range or repeated vertex, a
// degenerate (zero-area) face, or two faces traversing an edge in the same
// direction (inconsistent orientation), naming the face(s).
FeatureReport detect_features(const Mesh& m, const InterfaceSurface& s, const FeatureOptions& o = {});

// Counts, corner patterns, the ridge lines (kind, turn range, vertices) and the
// corner and saddle vertices with their coordinates.
void write_features_json(const Mesh& m, const FeatureReport& r, std::ostream& os);

}  // namespace lamina
