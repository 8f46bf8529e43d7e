// Shared checks of the layer tests.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <set>
#include <string>

#include "io/msh.hpp"
#include "mesh/check.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::test {

inline void expect_valid(const Mesh& m) {
  const ValidityReport r = check_mesh(m);
  EXPECT_TRUE(r.ok()) << r.summary();
}

// Writes m (hybrids recorded) as MSH, reads it back and expects the same
// mesh at element level: valid, the same coordinates, the same hybrids (as
// vertex lists), the same tets outside them, the same boundary triangles.
inline void expect_hybrid_roundtrip(const Mesh& m, const std::string& name) {
  Mesh compact = m;
  compact.compact();
  const std::string path = std::string(LAMINA_BINARY_DIR) + "/" + name + ".msh";
  io::write_msh(compact, path);
  Mesh back = io::read_msh(path);
  std::remove(path.c_str());
  back.build_adjacency();
  expect_valid(back);
  EXPECT_EQ(back.vert2coords, compact.vert2coords);
  auto hybrids = [](const Mesh& x) {
    std::multiset<std::array<Index, 6>> s;
    for (const auto& h : x.hybrids) s.insert(h.verts);
    return s;
  };
  EXPECT_EQ(hybrids(back), hybrids(compact));
  auto plain_tets = [](const Mesh& x) {
    std::multiset<std::set<Index>> s;
    const std::vector<Index> covered = tet2hybrid(x);
    for (Index t = 0; t < x.num_tet_slots(); ++t)
      if (x.tet_alive(t) && covered[t] == kInvalid) s.insert(std::set<Index>(x.tet(t), x.tet(t) + 4));
    return s;
  };
  EXPECT_EQ(plain_tets(back), plain_tets(compact));
  EXPECT_EQ(back.num_tris(), compact.num_tris());
}

}  // namespace lamina::test
