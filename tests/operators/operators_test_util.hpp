// Shared measures of the operator tests.
#pragma once

#include <algorithm>
#include <array>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina::test {

inline double total_volume(const Mesh& m) {
  double v = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t)) v += tet_volume(m, t);
  return v;
}

// Boundary triangles as a sorted multiset of (sorted vertex triple, tag).
inline std::vector<std::array<Index, 4>> boundary_of(const Mesh& m) {
  std::vector<std::array<Index, 4>> out;
  for (Index k = 0; k < m.num_tris(); ++k) {
    std::array<Index, 4> e{m.tri(k)[0], m.tri(k)[1], m.tri(k)[2], m.tri2tag[k]};
    std::sort(e.begin(), e.begin() + 3);
    out.push_back(e);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace lamina::test
