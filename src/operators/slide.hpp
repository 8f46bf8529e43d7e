// Where a vertex may slide: on no surface (a volume vertex) or in one
// sliding plane (a symmetry plane), from the boundary triangles through it.
#pragma once

#include <vector>

#include "mesh/mesh.hpp"

namespace lamina {

// From the faces through v of the tets `ball` (its ball): *tag = kInvalid
// for a volume vertex (no boundary triangle through it), else the surface of
// slide_tags it lies on, with its triangles' unit normal in *normal. False
// when v may not move: a triangle through it of a surface not in slide_tags,
// triangles of two surfaces or of one surface not in one plane, or a face
// through it left unlinked.
bool vertex_slide_plane(const Mesh& m, Index v, const std::vector<Index>& ball, const std::vector<Index>& slide_tags,
                        Index* tag, Vec3* normal);

}  // namespace lamina
