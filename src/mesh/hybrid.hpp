// Hybrid elements (prism, pyramid, hexahedron, quad face) as groups of simplices.
//
// Splitting follows Dompierre et al. (the paper's [5]): each quad face is cut
// by the diagonal from its smallest vertex id, so neighbouring elements always
// agree on shared quad faces and the split is conforming.
#pragma once

#include <array>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

// Splits the element (Gmsh vertex order, see HybridElement), appends its tets
// (or triangles for a quad) to m with the given tag, and records it in
// m.hybrids. Returns the record index. Adjacency is not updated.
Index add_hybrid(Mesh& m, HybridType type, const Index* verts, Index tag, Index layer = -1);

// One of the six ways to cut a prism (Gmsh order) into 3 tets: `rotation`
// (0..5) is the orientation-preserving symmetry that brings the vertex
// carrying two diagonals to position 0, `diag15` picks the third diagonal.
void prism_split(const Index* verts, int rotation, bool diag15, Index out[3][4]);

// Records an element whose parts already exist (e.g. a prism K1,K2,K3 built
// by layer insertion). Throws Error if the parts do not exactly cover the
// element's vertices.
Index record_hybrid(Mesh& m, HybridType type, const Index* verts, const Index* parts, Index tag, Index layer = -1);

// The split of a prism (Gmsh order) with prescribed lateral diagonals:
// quad k = (k, k+1, k+4, k+3) is cut from bottom k to top k+1 when diag[k]
// is true, else from bottom k+1 to top k. False when the choice is cyclic
// (Schonhardt's prism has no split).
bool prism_split_with(const Index* verts, const std::array<bool, 3>& diag, Index out[3][4]);

// The faces of a hex (Gmsh order), outward: bottom, top, then the sides
// from edge 0-1 on.
const int (&hex_faces())[6][4];
// The faces of a prism, pyramid or hex as local vertex ids, a triangle's
// fourth -1; returns their number. Quads come in the order prism_split_with
// (quad k = k, k+1, k+4, k+3) and hex_splits_with (hex_faces) take cuts.
int hybrid_faces(HybridType type, std::array<int, 4> out[6]);

// Every split of a hex (Gmsh order) into 6 tets whose cut of face k
// (hex_faces order) joins its corners 0 and 2 when d02[k], else 1 and 3:
// the cones from a vertex whose three faces are all cut through it, and the
// pairs of prisms across a diagonal plane. Empty when there is none without
// an added point. Orientation is not checked.
using HexSplit = std::array<std::array<Index, 4>, 6>;
std::vector<HexSplit> hex_splits_with(const Index* verts, const std::array<bool, 6>& d02);

// The tets add_hybrid (and every reader) cuts a prism (3), pyramid (2) or
// hex (6: the cone from its smallest vertex) into; returns their number (0
// for a quad).
int canonical_split(HybridType type, const Index* verts, Index out[kMaxHybridParts][4]);

// True when the tets `parts` are exactly the split add_hybrid (and so every
// reader) makes of this prism, pyramid or hex: writing it as one element and
// reading it back then gives the same tets.
bool split_matches(const Mesh& m, HybridType type, const Index* verts, const Index* parts);
// True when the live tets `parts` are exactly the n tets t (as vertex sets).
bool parts_are(const Mesh& m, const Index* parts, const Index t[][4], int n);

// True when every corner of the prism, pyramid or hex (a vertex and its three
// neighbours in the element; the base corners of a pyramid with its apex)
// makes a tet of the same, nonzero orientation (exact predicate): a solver
// that takes the element whole then sees no inverted corner, which a valid
// split alone does not promise for a sheared element. False for a quad.
bool hybrid_corners_consistent(const Mesh& m, HybridType type, const Index* verts);

// The least scaled Jacobian over the corners hybrid_corners_consistent
// checks: the determinant of the corner's three unit edges, 1 for right
// angles, <= 0 at an inverted or flat corner (0 for a quad).
double hybrid_scaled_jacobian(const Mesh& m, HybridType type, const Index* verts);
// hybrid_scaled_jacobian of every record of this type, in record order.
std::vector<double> hybrid_scaled_jacobians(const Mesh& m, HybridType type);

// True when record h still matches live parts with the recorded vertices.
bool hybrid_intact(const Mesh& m, Index h);
// Drops records whose parts changed; returns how many were dropped.
Index drop_broken_hybrids(Mesh& m);

// Per tet slot: the hybrid record covering it, or kInvalid.
std::vector<Index> tet2hybrid(const Mesh& m);
// Per triangle: the quad record covering it, or kInvalid.
std::vector<Index> tri2hybrid(const Mesh& m);

}  // namespace lamina
