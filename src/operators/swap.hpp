// Topological swaps outside a frozen set: the face swap (2 tets -> 3) and
// edge removal (the n tets of an edge's shell -> 2 (n - 2), the 3 -> 2 swap
// for n = 3), the star of a new point over a tet and its neighbours, and
// the relinking every local re-triangulation needs.
//
// A swap is applied only when every new tet is positive (exact orientation)
// and the worst mean ratio of the re-triangulated region gets strictly
// better; otherwise it declines with a Status and the mesh is bit-identical.
// Swaps never touch a frozen tet, a boundary triangle or a region interface.
#pragma once

#include <array>
#include <vector>

#include "mesh/mesh.hpp"
#include "operators/frozen.hpp"
#include "operators/status.hpp"

namespace lamina {

// The quality a swap maximises, of a positive tet given by its vertices
// (the swaps' default: the Euclidean mean ratio). A metric-based
// adaptation passes the mean ratio in its metric.
class TetMeasure {
 public:
  virtual ~TetMeasure() = default;
  virtual double operator()(const Mesh& m, const std::array<Index, 4>& tet) const = 0;
};

// Replaces the live tets `old` by tets with the vertices `fresh` (each
// positive) that fill the same region: each external face of `old` must be
// a face of exactly one new tet and the new tets' other faces must pair up.
// Links to the outside (tets or boundary triangles) and vert2tet follow;
// the new tets get the tag of old[0]. `created` (if not null) receives the
// new tet ids in the order of `fresh`.
void replace_tets(Mesh& m, const std::vector<Index>& old, const std::vector<std::array<Index, 4>>& fresh,
                  std::vector<Index>* created = nullptr);

// Largest shell remove_edge re-triangulates (its 2 (n - 2) new tets are
// chosen by dynamic programming over the ring's triangulations).
constexpr int kMaxEdgeRemovalShell = 7;

// Removes interior edge (a, b): its shell's ring polygon is triangulated so
// that the worst new tet is best, and each ring triangle joined to a and to
// b. Declines with Frozen (a shell tet is frozen), ConstrainedFace (the edge
// lies on a boundary or region interface), NoGain (no better
// triangulation, or a shell larger than kMaxEdgeRemovalShell), Inverted.
// `measure` (null: the mean ratio) is the quality compared.
Status remove_edge(Mesh& m, Index a, Index b, const FrozenSet* frozen = nullptr,
                   const TetMeasure* measure = nullptr);

// Swaps face `face` of tet t with the tet across it (2 -> 3): the new edge
// joins their opposite vertices. Declines with ConstrainedFace (a boundary
// triangle or region interface), Frozen, Inverted (the pair is not convex
// across the face), NoGain. `measure` as for remove_edge.
Status swap_face(Mesh& m, Index t, int face, const FrozenSet* frozen = nullptr,
                 const TetMeasure* measure = nullptr);

// Replaces tet t and its neighbours across its faces between tets (those
// unfrozen and of t's region) by the star of a new vertex, for a tet no
// swap or vertex move can mend: a flat tet whose four vertices are all
// frozen, as on the top of boundary layers. Three points are tried (the
// mean of the points making each face's tet regular, the region's vertex
// centroid, half way between); for each, the region grows across the faces
// the point does not see (unfrozen tets of t's region, at most 16 tets,
// staying a ball). The best point whose star's worst mean ratio beats the
// region's is taken. Declines with Frozen or ConstrainedFace (t itself),
// NoGain (no neighbour to take in, or no point that sees every face and
// gains); the mesh is then bit-identical. new_vertex (if not null) gets the
// vertex.
Status split_tet_region(Mesh& m, Index t, const FrozenSet* frozen = nullptr, Index* new_vertex = nullptr);

}  // namespace lamina
