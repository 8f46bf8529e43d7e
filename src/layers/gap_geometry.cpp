// Geometry of layer elements shared by the multi-normal and fan code
// (gap_geometry.hpp).
#include "layers/gap_geometry.hpp"

#include <algorithm>

#include "mesh/hybrid.hpp"
#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"

namespace lamina::detail {

// Inward unit normal of a wall triangle (wall triangles point out of the domain).
Vec3 inward_normal(const Mesh& m, Index tri) {
  const Vec3 a = m.point(m.tri(tri)[0]), b = m.point(m.tri(tri)[1]), c = m.point(m.tri(tri)[2]);
  return unit(cross(sub(c, a), sub(b, a)));
}

// Signed volume of a prism, pyramid or hex from its canonical split: the
// split of a consistently ordered element tiles it with one orientation.
double split_volume(const Mesh& m, HybridType type, const Index* v) {
  Index t[kMaxHybridParts][4];
  double vol = 0;
  for (int k = 0, n = canonical_split(type, v, t); k < n; ++k)
    vol += orient3d_value(m.point(t[k][0]), m.point(t[k][1]), m.point(t[k][2]), m.point(t[k][3]));
  return vol;
}

// The element's bottom and top cycles reversed when its split is negative.
void orient_positive(const Mesh& m, HybridType type, std::array<Index, kMaxHybridVerts>& v) {
  if (split_volume(m, type, v.data()) >= 0) return;
  const int nv = hybrid_num_verts(type);
  std::reverse(v.begin() + 1, v.begin() + nv / 2);
  std::reverse(v.begin() + nv / 2 + 1, v.begin() + nv);
}

// True when the tets (as many as the element has parts) fill exactly the
// element: the faces only one of them has are the element's faces, a
// triangle each, two splitting each quad along one of its diagonals.
bool tets_fill(const Mesh& m, const std::vector<Index>& tets, HybridType type, const Index* v) {
  using Face = std::array<Index, 3>;
  std::array<Face, 4 * kMaxHybridParts> faces;
  int nfaces = 0;
  for (Index t : tets)
    for (int i = 0; i < 4; ++i) {
      Face& f = faces[nfaces++];
      for (int k = 0, n = 0; k < 4; ++k)
        if (k != i) f[n++] = m.tet(t)[k];
      std::sort(f.begin(), f.end());
    }
  std::sort(faces.begin(), faces.begin() + nfaces);
  std::array<Face, 4 * kMaxHybridParts> once;
  int nonce = 0;
  for (int a = 0; a < nfaces;) {
    int b = a;
    while (b < nfaces && faces[b] == faces[a]) ++b;
    if (b - a == 1) once[nonce++] = faces[a];
    a = b;
  }
  std::array<int, 4> ef[6];
  const int nf = hybrid_faces(type, ef);
  int want = 0;
  for (int k = 0; k < nf; ++k) {
    const int corners = ef[k][3] < 0 ? 3 : 4;
    want += corners == 3 ? 1 : 2;
    // Which corners the face's boundary triangles leave out: none for a
    // triangle, two opposite ones for a quad.
    int missing = 0, covering = 0;
    for (int x = 0; x < nonce; ++x) {
      const Face& f = once[x];
      int in = 0, out_corner = -1;
      for (int c = 0; c < corners; ++c) {
        const bool has = std::binary_search(f.begin(), f.end(), v[ef[k][c]]);
        in += has;
        if (!has) out_corner = c;
      }
      if (in != 3) continue;
      ++covering;
      if (out_corner >= 0) missing |= 1 << out_corner;
    }
    if (corners == 3 ? covering != 1 : covering != 2 || (missing != 5 && missing != 10)) return false;
  }
  return nonce == want;
}

}  // namespace lamina::detail
