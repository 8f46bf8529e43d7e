// Seed inputs for the reader fuzzing, produced by our own writers from small
// generated meshes (never hand-edited files):
//  - box n=2 (tags, physical names), a prism + pyramid mesh with feature
//    edges and a hexahedron + pyramid mesh (lamina::add_hybrid), in MSH 4.1
//    ASCII and binary, .mesh, .meshb;
//  - the same meshes as MSH 2.2 ASCII and binary, written by a small 2.2
//    emitter here (we do not write 2.2 in the library), with sparse node
//    tags in shuffled order;
//  - scalar and scalar+metric+vector fields in .sol and .solb.
#pragma once

#include <string>
#include <vector>

#include "harness.hpp"
#include "mesh/mesh.hpp"

namespace lamina::fuzz {

struct Seed {
  std::string name;  // e.g. "box2.msh41a"
  Format format = Format::Msh;
  std::string contents;
  // What parsing the seed must give back.
  Index num_verts = 0, num_tets = 0, num_tris = 0;
  std::size_t num_fields = 0;  // sol seeds
};

// The small source meshes.
Mesh seed_box();
Mesh seed_hybrid();  // one prism and one pyramid on it, quads, edges, names
Mesh seed_hex();     // one hexahedron and a pyramid on its top, a quad, names

// MSH 2.2 text (binary = false) or binary; node tags are 7 + 3 * a shuffled
// permutation, so they are sparse and out of order.
std::string msh22(const Mesh& m, bool binary);

// Writes every seed through the library writers into `workdir` (created if
// missing) and returns their contents.
std::vector<Seed> make_seeds(const std::string& workdir);

}  // namespace lamina::fuzz
