// Gmsh MSH files: 4.1 ASCII and binary (read and write), 2.2 ASCII/binary (read).
//
// Elements read: tetrahedra (4), triangles (2), hexahedra (5), prisms (6),
// pyramids (7), quadrangles (3, boundary faces of hybrid cells) and lines (1,
// feature curves). Points (15) are skipped. Any other type (second-order
// ones too) is an error naming it. Hexahedra, prisms, pyramids and quads are
// split into tets / triangles and recorded as HybridElement (see
// mesh/hybrid.hpp) so they are written back as such.
// Tags: the physical group of an element when it has one, else its entity
// tag. $PhysicalNames fill Mesh::{region,surface,curve}_names. Node tags may
// be sparse and in any order; they are renumbered 0..n-1 in file order.
// The layer index travels as $ElementData "lamina_layer" when given (see
// read_msh / MshWriteOptions). Not carried by MSH: vertex refs
// (read as 0), and the split chosen for a hybrid record whose parts were not
// made by add_hybrid (read back as add_hybrid's split). Dead tet slots are
// not written. In MSH 2.2 an element listed once per physical group is read
// once per listing.
#pragma once

#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina::io {

// Throws lamina::Error "path:line: problem" (or "path: byte N: problem" in
// binary sections) on malformed, truncated or inconsistent input. With
// tet2layer, fills it per tet with the boundary-layer index of a
// "lamina_layer" $ElementData (MSH 4.1; -1 for tets it does not list), or
// leaves it empty when the file has none; hybrid records get it too.
Mesh read_msh(const std::string& path, std::vector<int>* tet2layer = nullptr);
// Parses file contents already in memory; `source` names it in errors.
Mesh parse_msh(const std::string& contents, const std::string& source, std::vector<int>* tet2layer = nullptr);

struct MshWriteOptions {
  bool binary = false;
  // Per tet slot: a boundary-layer index or -1. When given, the volume
  // elements with an index are listed in $ElementData "lamina_layer" (a view
  // gmsh shows; a hybrid takes its first part's).
  const std::vector<int>* tet2layer = nullptr;
};
// Writes MSH 4.1 atomically (a temporary renamed into place).
void write_msh(const Mesh& m, const std::string& path, const MshWriteOptions& options = {});

}  // namespace lamina::io
