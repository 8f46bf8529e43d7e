// INRIA/Gamma medit meshes: .mesh (ASCII) and .meshb (binary, versions 1-4),
// read and write, with references (vertex refs, element refs as tags).
// Keywords: Vertices, Tetrahedra, Triangles, Edges, Prisms, Pyramids,
// Quadrilaterals; others are skipped (ASCII: to the next keyword; binary: by
// the next-keyword offset). Prisms / pyramids / quads are split and recorded
// as HybridElement as in msh.hpp.
#pragma once

#include <string>

#include "mesh/mesh.hpp"

namespace lamina::io {

// Chooses ASCII or binary by extension (.mesh / .meshb).
Mesh read_medit(const std::string& path);
Mesh parse_medit(const std::string& contents, const std::string& source, bool binary);
// Writes .mesh or .meshb (version 2: 32-bit ints, 64-bit reals) by extension,
// atomically.
void write_medit(const Mesh& m, const std::string& path);

}  // namespace lamina::io
