// Reading and writing meshes by file extension: .msh, .mesh, .meshb, .vtu
// (write only). HDF5 (.h5) lives in plex/ (it goes through DMPlex).
#pragma once

#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina::io {

struct WriteOptions {
  bool msh_binary = false;
  // Per tet slot: a boundary-layer index or -1; written to .msh only
  // ($ElementData "lamina_layer", see io/msh.hpp).
  const std::vector<int>* tet2layer = nullptr;
};

bool can_read(const std::string& path);
bool can_write(const std::string& path);
// Turns every boundary triangle lying on a tet face so that it points out of
// the domain (mesh generators such as gmsh orient surfaces by their own
// parametrisation, not by the volume). Returns how many were flipped.
Index orient_boundary_outward(Mesh& m);
// Reads, builds adjacency and orients the boundary outward (logged). Throws
// Error on bad input or unknown extension.
Mesh read_mesh(const std::string& path, std::vector<int>* tet2layer = nullptr);
void write_mesh(const Mesh& m, const std::string& path, const WriteOptions& options = {});

}  // namespace lamina::io
