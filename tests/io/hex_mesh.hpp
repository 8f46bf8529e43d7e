// Shared by the io tests: a small mesh with hexahedra, and helpers to
// compare what a reader gives back with it.
#pragma once

#include <algorithm>
#include <array>
#include <vector>

#include "mesh/hybrid.hpp"
#include "mesh/mesh.hpp"

namespace lamina::test {

// Two unit-cube hexahedra on [0,2] x [0,1]^2 (tag 1, layers 0 and 1) and a
// prism on the half of [2,3] x [0,1]^2 above y = x - 2 (tag 2, layer 2)
// sharing the second hex's face x = 2. Vertex ids are scattered, so no
// record starts at its smallest vertex. Boundary: outward quads on the first
// hex's bottom (11), the second hex's top (12) and the prism's slanted side
// (13), a triangle on the prism's top (14).
inline Mesh hex_mesh() {
  // Grid point g = x + 3y + 6z for x in 0..2; 12, 13 = (3, 1, 0), (3, 1, 1).
  const Vec3 grid[14] = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}, {0, 0, 1},
                         {1, 0, 1}, {2, 0, 1}, {0, 1, 1}, {1, 1, 1}, {2, 1, 1}, {3, 1, 0}, {3, 1, 1}};
  const Index id[14] = {9, 4, 12, 1, 13, 6, 3, 10, 0, 7, 11, 5, 2, 8};  // vertex id of grid point g
  Mesh m;
  for (Index v = 0; v < 14; ++v) m.add_vertex(grid[std::find(id, id + 14, v) - id], v % 3);
  auto ids = [&](std::initializer_list<int> g, Index* out) {
    for (int k : g) *out++ = id[k];
  };
  Index a[8], b[8], prism[6], bottom[4], top[4], slant[4], cap[3];
  ids({0, 1, 4, 3, 6, 7, 10, 9}, a);
  ids({1, 2, 5, 4, 7, 8, 11, 10}, b);
  ids({2, 12, 5, 8, 13, 11}, prism);
  ids({0, 3, 4, 1}, bottom);
  ids({7, 8, 11, 10}, top);
  ids({2, 12, 13, 8}, slant);
  ids({8, 13, 11}, cap);
  add_hybrid(m, HybridType::Hex, a, 1, 0);
  add_hybrid(m, HybridType::Hex, b, 1, 1);
  add_hybrid(m, HybridType::Prism, prism, 2, 2);
  add_hybrid(m, HybridType::Quad, bottom, 11);
  add_hybrid(m, HybridType::Quad, top, 12);
  add_hybrid(m, HybridType::Quad, slant, 13);
  m.add_tri(cap[0], cap[1], cap[2], 14);
  return m;
}

// Per tet slot: the layer of the record covering it (-1 where none).
inline std::vector<int> record_layers(const Mesh& m) {
  std::vector<int> layer(m.num_tet_slots(), -1);
  for (const HybridElement& h : m.hybrids)
    if (h.type != HybridType::Quad)
      for (int k = 0; k < hybrid_num_parts(h.type); ++k) layer[h.parts[k]] = h.layer;
  return layer;
}

// Live tets as sorted vertex sets with their tag and layer (tet2layer per
// slot, or -1 when shorter), sorted.
inline std::vector<std::array<Index, 6>> tet_sets(const Mesh& m, const std::vector<int>& tet2layer = {}) {
  std::vector<std::array<Index, 6>> out;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    std::array<Index, 6> e;
    std::copy_n(m.tet(t), 4, e.begin());
    std::sort(e.begin(), e.begin() + 4);
    e[4] = m.tet2tag[t];
    e[5] = t < static_cast<Index>(tet2layer.size()) ? tet2layer[t] : -1;
    out.push_back(e);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The records as (type, used vertices, tag), in record order.
struct RecordKey {
  HybridType type;
  std::vector<Index> verts;
  Index tag;
  bool operator==(const RecordKey& o) const { return type == o.type && verts == o.verts && tag == o.tag; }
  bool operator<(const RecordKey& o) const {
    return type != o.type ? type < o.type : verts != o.verts ? verts < o.verts : tag < o.tag;
  }
};
inline std::vector<RecordKey> records(const Mesh& m) {
  std::vector<RecordKey> out;
  for (const HybridElement& h : m.hybrids)
    out.push_back({h.type, {h.verts.begin(), h.verts.begin() + hybrid_num_verts(h.type)}, h.tag});
  return out;
}
// The same, sorted (for formats that group records by type).
inline std::vector<RecordKey> sorted_records(const Mesh& m) {
  std::vector<RecordKey> out = records(m);
  std::sort(out.begin(), out.end());
  return out;
}

inline int count_records(const Mesh& m, HybridType type) {
  return static_cast<int>(std::count_if(m.hybrids.begin(), m.hybrids.end(),
                                        [type](const HybridElement& h) { return h.type == type; }));
}

}  // namespace lamina::test
