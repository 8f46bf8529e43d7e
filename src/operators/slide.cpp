#include "operators/slide.hpp"

#include <algorithm>

#include "mesh/vec3.hpp"

namespace lamina {

bool vertex_slide_plane(const Mesh& m, Index v, const std::vector<Index>& ball, const std::vector<Index>& slide_tags,
                        Index* tag, Vec3* normal) {
  *tag = kInvalid;
  for (Index t : ball) {
    const Index* tv = m.tet(t);
    for (int j = 0; j < 4; ++j) {
      const FaceLink l = m.mirror(t, j);
      if (tv[j] == v || link_is_tet(l)) continue;  // the face opposite v, or an interior face
      if (!link_is_tri(l)) return false;
      const Index tri = link_tri_index(l), tg = m.tri2tag[tri];
      if ((*tag != kInvalid && tg != *tag) || std::find(slide_tags.begin(), slide_tags.end(), tg) == slide_tags.end())
        return false;
      const Index* k = m.tri(tri);
      const Vec3 n = unit(cross(sub(m.point(k[1]), m.point(k[0])), sub(m.point(k[2]), m.point(k[0]))));
      if (*tag != kInvalid && !(dot(n, *normal) > 1 - 1e-12)) return false;  // not one plane
      *tag = tg;
      *normal = n;
    }
  }
  return true;
}

}  // namespace lamina
