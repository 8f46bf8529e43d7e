// VTK XML unstructured grid (.vtu) writer for ParaView: mixed cell types
// (tets, prisms, pyramids, hexahedra from HybridElement records, boundary
// triangles and quads), cell data "tag" and "dim" always, plus any
// caller-supplied arrays.
#pragma once

#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina::io {

// A per-volume-cell array, in the order of volume_cells(): hybrid records
// first (prisms, pyramids and hexahedra, in Mesh::hybrids order), then live tets not
// covered by a hybrid, in slot order. Surface cells get 0.
struct CellArray {
  std::string name;
  std::vector<double> values;
};

struct VolumeCell {
  HybridType type;   // Prism, Pyramid or Hex, or (is_tet) a plain tet
  bool is_tet = false;
  Index id = kInvalid; // hybrid record index or tet slot
};
// The volume cells as written: hybrids, then uncovered live tets.
std::vector<VolumeCell> volume_cells(const Mesh& m);

void write_vtu(const Mesh& m, const std::string& path, const std::vector<CellArray>& cell_data = {});

}  // namespace lamina::io
