// The tetrahedral mesh core: flat 0-based arrays named a2b (stride noted).
//
// Conventions, stated once:
//  - A tet t has vertices tet2verts[4t..4t+3] and is positively oriented:
//    orient3d(v0, v1, v2, v3) = det[v1-v0, v2-v0, v3-v0] > 0.
//  - Local face i of a tet is the face opposite local vertex i; its vertices,
//    ordered so that the face normal points out of the tet, are
//    kFaceVerts[i] = {1,2,3}, {0,3,2}, {0,1,3}, {0,2,1}.
//  - tet2tets[4t+i] is a FaceLink: the neighbour tet across face i and its
//    local face there (encoded 4*t'+i'), or the boundary triangle lying on the
//    face (encoded -(tri+2)), or kNoLink (-1) while unset.
//  - A boundary triangle tri2verts[3k..3k+2] is oriented outward of the
//    domain (its normal agrees with the outward normal of the tet face it
//    lies on) and has one surface tag tri2tag[k] (physical group / CAD face).
//  - A dead tet (removed, in the free list) has tet2verts[4t] == kInvalid.
//  - vert2tet[v] is one live tet incident to v (kInvalid if none).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace lamina {

using Index = std::int32_t;
constexpr Index kInvalid = -1;

using Vec3 = std::array<double, 3>;

constexpr int kFaceVerts[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
// The 6 edges of a tet as pairs of local vertices.
constexpr int kEdgeVerts[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

// Half-face link of tet2tets.
using FaceLink = Index;
constexpr FaceLink kNoLink = -1;
inline FaceLink link_tet_face(Index tet, int face) { return 4 * tet + face; }
inline FaceLink link_tri(Index tri) { return -(tri + 2); }
inline bool link_is_tet(FaceLink l) { return l >= 0; }
inline bool link_is_tri(FaceLink l) { return l <= -2; }
inline Index link_tet(FaceLink l) { return l >> 2; }
inline int link_face(FaceLink l) { return l & 3; }
inline Index link_tri_index(FaceLink l) { return -l - 2; }

// Classification slot of a vertex (filled by later stages; Unknown after
// reading).
// Dead: removed by an operator (no live tet references it); compact() drops it.
enum class VertexClass : std::uint8_t { Unknown = 0, Interior, Surface, Ridge, Corner, Dead = 255 };

// A prism, pyramid, hexahedron or quad face recorded as a group of simplices. The core
// records, recovers (checks the group is still present) and writes these as
// one element. Vertex order follows Gmsh:
//  - Prism: bottom triangle 0,1,2 and top 3,4,5 with i+3 above i.
//  - Pyramid: quad base 0,1,2,3 and apex 4.
//  - Hex: bottom quad 0,1,2,3 and top 4,5,6,7 with i+4 above i.
//  - Quad: 0,1,2,3 around the face (outward like triangles).
enum class HybridType : std::uint8_t { Prism = 0, Pyramid = 1, Quad = 2, Hex = 3 };
constexpr int kMaxHybridVerts = 8;
constexpr int kMaxHybridParts = 6;

struct HybridElement {
  HybridType type = HybridType::Prism;
  std::array<Index, kMaxHybridVerts> verts{kInvalid, kInvalid, kInvalid, kInvalid,
                                           kInvalid, kInvalid, kInvalid, kInvalid};
  // Tets (prism: 3, pyramid: 2, hex: 6) or boundary triangles (quad: 2) forming it.
  std::array<Index, kMaxHybridParts> parts{kInvalid, kInvalid, kInvalid, kInvalid, kInvalid, kInvalid};
  Index tag = 0;    // region tag (volume) or surface tag (quad)
  Index layer = -1; // boundary-layer index, -1 when not from a layer
};
int hybrid_num_verts(HybridType type);
int hybrid_num_parts(HybridType type);

class Mesh {
 public:
  // --- vertices (stride 3 for coordinates) ---
  std::vector<double> vert2coords;
  std::vector<Index> vert2ref;         // vertex reference (medit), 0 by default
  std::vector<VertexClass> vert2class; // classification slot
  std::vector<Index> vert2tet;         // one incident live tet, built with adjacency

  // --- tetrahedra (stride 4) ---
  std::vector<Index> tet2verts;
  std::vector<FaceLink> tet2tets;
  std::vector<Index> tet2tag; // region tag ("Cell Sets")

  // --- boundary triangles (stride 3) ---
  std::vector<Index> tri2verts;
  std::vector<Index> tri2tag; // surface tag ("Face Sets")
  std::vector<FaceLink> tri2face; // the tet face the triangle lies on (4*t+i), built with adjacency

  // --- feature edges (stride 2): Gmsh lines / medit Edges, with a curve tag ---
  std::vector<Index> edge2verts;
  std::vector<Index> edge2tag;

  // --- hybrid element records ---
  std::vector<HybridElement> hybrids;

  // --- names of tags (Gmsh physical names), by dimension ---
  std::map<Index, std::string> region_names;  // dim 3
  std::map<Index, std::string> surface_names; // dim 2
  std::map<Index, std::string> curve_names;   // dim 1

  // --- sizes ---
  Index num_verts() const { return static_cast<Index>(vert2coords.size() / 3); }
  // Slots, including dead tets in the free list.
  Index num_tet_slots() const { return static_cast<Index>(tet2verts.size() / 4); }
  Index num_live_tets() const { return num_tet_slots() - static_cast<Index>(free_tets_.size()); }
  Index num_tris() const { return static_cast<Index>(tri2verts.size() / 3); }
  Index num_edges() const { return static_cast<Index>(edge2verts.size() / 2); }
  bool tet_alive(Index t) const { return tet2verts[4 * t] != kInvalid; }
  bool vert_alive(Index v) const { return vert2class[v] != VertexClass::Dead; }

  // --- accessors ---
  Vec3 point(Index v) const { return {vert2coords[3 * v], vert2coords[3 * v + 1], vert2coords[3 * v + 2]}; }
  void set_point(Index v, const Vec3& p);
  const Index* tet(Index t) const { return &tet2verts[4 * t]; }
  const Index* tri(Index k) const { return &tri2verts[3 * k]; }
  // Local index (0..3) of vertex v in tet t, or -1.
  int local_vertex(Index t, Index v) const {
    const Index* tv = &tet2verts[4 * t];
    return tv[0] == v ? 0 : tv[1] == v ? 1 : tv[2] == v ? 2 : tv[3] == v ? 3 : -1;
  }
  // The three vertices of local face i of tet t, outward ordered.
  std::array<Index, 3> face_verts(Index t, int face) const {
    const Index* tv = &tet2verts[4 * t];
    return {tv[kFaceVerts[face][0]], tv[kFaceVerts[face][1]], tv[kFaceVerts[face][2]]};
  }

  // --- building ---
  // Capacity for this many vertices and tet slots (no change of content):
  // operators that add many of either say so once instead of regrowing.
  void reserve(Index verts, Index tet_slots);
  Index add_vertex(const Vec3& p, Index ref = 0);
  // Appends a triangle (adjacency is not updated; call build_adjacency or link it).
  Index add_tri(Index a, Index b, Index c, Index tag);
  Index add_edge(Index a, Index b, Index tag);
  // Creates a tet, reusing a free slot when there is one. Links are kNoLink;
  // the caller connects them with set_adjacency / link_boundary.
  Index add_tet(Index a, Index b, Index c, Index d, Index tag = 0);
  // Kills a tet: puts it in the free list; its neighbours' links to it are
  // left for the caller to rewrite (operators replace whole cavities).
  void remove_tet(Index t);
  const std::vector<Index>& free_tets() const { return free_tets_; }
  // Removes boundary triangle k by moving the last triangle into its slot
  // (its tet link follows it); the tet face k lay on is left kNoLink. Quad
  // records covering either triangle are not updated (drop_broken_hybrids).
  void remove_tri(Index k);
  // While on, remove_tri records each triangle it renumbers: {old id, new
  // id} (the last triangle moved into the freed slot), so a caller that
  // keeps triangle ids (LayerBuilder's wall faces) can follow them.
  // Turning it on or off clears the record.
  void track_tri_renames(bool on) {
    track_tri_renames_ = on;
    tri_renames_.clear();
  }
  // The renames recorded since the last call, in order; clears them.
  std::vector<std::array<Index, 2>> take_tri_renames() {
    std::vector<std::array<Index, 2>> out;
    out.swap(tri_renames_);
    return out;
  }
  // Marks a vertex no live tet uses any more as Dead (compact() drops it).
  void kill_vertex(Index v);

  // Connects half-faces (t0,i0) and (t1,i1) both ways.
  void set_adjacency(Index t0, int i0, Index t1, int i1) {
    tet2tets[4 * t0 + i0] = link_tet_face(t1, i1);
    tet2tets[4 * t1 + i1] = link_tet_face(t0, i0);
  }
  // Puts boundary triangle tri on face i of tet t (both directions).
  void link_boundary(Index t, int i, Index tri) {
    tet2tets[4 * t + i] = link_tri(tri);
    tri2face[tri] = link_tet_face(t, i);
  }
  // The link seen from the other side of face i of t: (t', i') such that
  // mirror(mirror(t,i)) == (t,i); kNoLink or a triangle link otherwise.
  FaceLink mirror(Index t, int i) const { return tet2tets[4 * t + i]; }

  // Builds tet2tets, tri2face and vert2tet from tet2verts and tri2verts
  // (live tets only; vertex ids must be in range, else Error). Never fails on
  // bad topology: a face of one tet and no triangle, a face of 3+ tets, or a
  // triangle on no free tet face is left unlinked (kNoLink) for the checker
  // to report. Linear time (buckets by smallest vertex).
  void build_adjacency();
  // Recomputes vert2tet from live tets.
  void build_vert2tet();

  // Removes dead tet slots and unreferenced vertices; renumbers everything
  // (adjacency, vert2tet, hybrid records). Returns old2new for tets; fills
  // old2new_verts if non-null (kInvalid for removed vertices).
  std::vector<Index> compact(std::vector<Index>* old2new_verts = nullptr);

  // --- topology walks (generation-marked, no clearing) ---
  // Live tets incident to v, by adjacency walk from vert2tet[v].
  void ball(Index v, std::vector<Index>& out) const;
  std::vector<Index> ball(Index v) const;
  // Live tets containing edge (a,b), by rotation about the edge.
  void shell(Index a, Index b, std::vector<Index>& out) const;
  std::vector<Index> shell(Index a, Index b) const;

  // A fresh generation for marking tets in walks (mark_ then covers every tet slot).
  std::uint32_t next_generation() const;
  bool marked(Index t, std::uint32_t gen) const { return t < static_cast<Index>(mark_.size()) && mark_[t] == gen; }
  void mark(Index t, std::uint32_t gen) const;

  // Equality of vertices, elements, tags and names (not adjacency); used by
  // round-trip tests. Coordinates compare exactly.
  bool same_content(const Mesh& other, std::string* why = nullptr) const;

 private:
  std::vector<Index> free_tets_;
  bool track_tri_renames_ = false;
  std::vector<std::array<Index, 2>> tri_renames_;
  mutable std::vector<std::uint32_t> mark_;
  mutable std::uint32_t generation_ = 0;
};

// Signed volume (floating point, 1/6 det) of tet t; use predicates for signs.
double tet_volume(const Mesh& m, Index t);

// The distinct edges of the live tets as sorted pairs (a < b), in
// ascending order: bucketed by the smaller end (a counting sort), each
// bucket sorted. Linear in the tets but for the small buckets' sorts.
std::vector<std::array<Index, 2>> tet_edges(const Mesh& m);

// The live tets' edge graph as CSR arrays: vertex v's neighbours are
// vert2nbr[vert2first[v] .. vert2first[v + 1]), ascending.
struct VertexGraph {
  std::vector<Index> vert2first, vert2nbr;
};
VertexGraph tet_vertex_graph(const Mesh& m);

// A per-slot field (`stride` values per slot) renumbered by old2new (what
// Mesh::compact or canonical_order gives; kInvalid: dropped) into `count`
// slots; slots nothing maps to get zeros.
std::vector<double> renumbered_slots(const std::vector<double>& values, int stride, const std::vector<Index>& old2new,
                                     Index count);

}  // namespace lamina
