// Built-in box mesh (Kuhn split) and boundary closing.
#include "mesh/generate.hpp"

#include <algorithm>
#include <cmath>

#include "base/error.hpp"

namespace lamina {
namespace {

// det[b, c, d] of corner offsets given as bit masks (x=1, y=2, z=4).
int offset_det_sign(int b, int c, int d) {
  auto x = [](int m, int axis) { return (m >> axis) & 1; };
  int det = x(b, 0) * (x(c, 1) * x(d, 2) - x(c, 2) * x(d, 1)) - x(b, 1) * (x(c, 0) * x(d, 2) - x(c, 2) * x(d, 0)) +
            x(b, 2) * (x(c, 0) * x(d, 1) - x(c, 1) * x(d, 0));
  return det > 0 ? 1 : (det < 0 ? -1 : 0);
}

}  // namespace

void kuhn_split_cube(const Index corner[8], Index out[6][4]) {
  static const int axes[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  for (int t = 0; t < 6; ++t) {
    int a = axes[t][0], ab = a | axes[t][1];
    int local[4] = {0, a, ab, 7};
    if (offset_det_sign(a, ab, 7) < 0) std::swap(local[1], local[2]);
    for (int i = 0; i < 4; ++i) out[t][i] = corner[local[i]];
  }
}

std::vector<FaceLink> open_faces(const Mesh& m) {
  std::vector<FaceLink> out;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    for (int i = 0; i < 4; ++i)
      if (m.tet2tets[4 * t + i] == kNoLink) out.push_back(link_tet_face(t, i));
  }
  return out;
}

Mesh generate_box(int n, const Vec3& lower, const Vec3& upper) { return generate_box(n, n, n, lower, upper); }

Mesh generate_box(int nx, int ny, int nz, const Vec3& lower, const Vec3& upper) {
  if (nx < 1 || ny < 1 || nz < 1) throw_error("generate_box: cells per direction must be >= 1, got ", nx, "x", ny, "x", nz);
  for (int d = 0; d < 3; ++d)
    if (!(upper[d] > lower[d]) || !std::isfinite(lower[d]) || !std::isfinite(upper[d]))
      throw_error("generate_box: upper corner must exceed lower corner in every direction (axis ", d, ")");
  const int n[3] = {nx, ny, nz};
  Mesh m;
  auto coord = [&](int d, int i) { return i == n[d] ? upper[d] : lower[d] + (upper[d] - lower[d]) * (double(i) / n[d]); };
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) m.add_vertex({coord(0, i), coord(1, j), coord(2, k)});
  auto vid = [&](int i, int j, int k) { return static_cast<Index>(i + (nx + 1) * (j + (ny + 1) * k)); };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        Index corner[8], tets[6][4];
        for (int c = 0; c < 8; ++c) corner[c] = vid(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1));
        kuhn_split_cube(corner, tets);
        for (auto& t : tets) m.add_tet(t[0], t[1], t[2], t[3], 1);
      }
  m.build_adjacency();
  close_boundary(m, [&](const Vec3& c) {
    for (int d = 0; d < 3; ++d) {
      double tol = 1e-9 * (upper[d] - lower[d]);
      if (std::abs(c[d] - lower[d]) < tol) return static_cast<Index>(2 * d + 1);
      if (std::abs(c[d] - upper[d]) < tol) return static_cast<Index>(2 * d + 2);
    }
    return static_cast<Index>(0);
  });
  m.region_names[1] = "volume";
  const char* names[6] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
  for (int s = 0; s < 6; ++s) m.surface_names[s + 1] = names[s];
  return m;
}

}  // namespace lamina
