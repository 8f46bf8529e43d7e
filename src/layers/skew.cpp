#include "layers/skew.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

#include "layers/normals.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

double deg_of_cos(double c) { return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI; }

double min_dot(const Vec3& d, const std::vector<Vec3>& normals) {
  double lo = 1;
  for (const Vec3& n : normals) lo = std::min(lo, dot(d, n));
  return lo;
}

}  // namespace

double least_skew_deg(const std::vector<Vec3>& normals, const std::vector<Vec3>& planes, bool* ok) {
  *ok = !normals.empty();
  if (normals.empty()) return 0;
  if (planes.size() >= 2) {
    const Vec3 line = cross(planes[0], planes[1]);
    const double l = norm(line);
    if (l > 1e-9) {
      const Vec3 d = scale(line, 1 / l);
      return deg_of_cos(std::max(min_dot(d, normals), min_dot(scale(d, -1.0), normals)));
    }
    // Parallel planes: as one.
  }
  if (!planes.empty()) {
    const MostNormal mn = most_normal_in_plane(normals.data(), static_cast<int>(normals.size()), planes[0]);
    *ok = norm(mn.n) > 0;  // an in-plane direction was found (its skew may exceed 90 deg)
    return deg_of_cos(mn.visibility);
  }
  const MostNormal mn = most_normal(normals.data(), static_cast<int>(normals.size()));
  *ok = mn.ok;
  return mn.ok ? deg_of_cos(mn.visibility) : 0;
}

std::vector<LateralEdgeSkew> lateral_edge_skews(const Mesh& m, const LayerBuilder& b) {
  std::vector<Index> vert2col(m.num_verts(), kInvalid);
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c)
    for (int k = 0; k <= b.column_layers()[c]; ++k) {
      Index& slot = vert2col[b.column_vertex(c, k)];
      if (slot == kInvalid) slot = c;
    }
  // (bottom, top, layer, base normal) of every lateral edge of every face prism.
  struct Entry {
    Index bottom, top;
    int layer;
    Vec3 n;
  };
  std::vector<Entry> entries;
  for (const LayerElement& e : b.elements()) {
    if (e.base != ElementBase::Face || e.is_tet || e.type != HybridType::Prism) continue;
    const Vec3 a = m.point(e.verts[0]);
    const Vec3 n = unit(cross(sub(m.point(e.verts[1]), a), sub(m.point(e.verts[2]), a)));
    for (int i = 0; i < 3; ++i) entries.push_back({e.verts[i], e.verts[i + 3], e.layer, n});
  }
  std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
    return std::tie(x.bottom, x.top) < std::tie(y.bottom, y.top);
  });
  std::vector<LateralEdgeSkew> out;
  std::vector<Vec3> normals;
  for (std::size_t i = 0; i < entries.size();) {
    std::size_t j = i;
    normals.clear();
    while (j < entries.size() && entries[j].bottom == entries[i].bottom && entries[j].top == entries[i].top)
      normals.push_back(entries[j++].n);
    const Entry& e = entries[i];
    i = j;
    const Vec3 edge = unit(sub(m.point(e.top), m.point(e.bottom)));
    LateralEdgeSkew s;
    s.column = vert2col[e.bottom];
    s.layer = e.layer;
    s.skew_deg = deg_of_cos(min_dot(edge, normals));
    bool ok = false;
    const std::vector<Vec3> planes = s.column == kInvalid ? std::vector<Vec3>{} : b.column_slide_normals(s.column);
    s.least_deg = least_skew_deg(normals, planes, &ok);
    // No direction sees every base (a saddle): the bound is 90 deg or more,
    // and the edge's own skew is at least that.
    if (!ok) s.least_deg = s.skew_deg;
    out.push_back(s);
  }
  return out;
}

std::vector<double> wall_skew_bounds(const Mesh& m, const LayerBuilder& b) {
  const Index nc = static_cast<Index>(b.wall_verts().size());
  std::vector<Index> vert2col(m.num_verts(), kInvalid);  // wall vertex -> its first column
  for (Index c = 0; c < nc; ++c)
    if (vert2col[b.wall_verts()[c]] == kInvalid) vert2col[b.wall_verts()[c]] = c;
  std::vector<std::vector<Index>> col2faces(nc);  // first columns only: every face of the vertex
  for (Index f = 0; f < static_cast<Index>(b.wall_tris().size()); ++f)
    for (int i = 0; i < 3; ++i) {
      const Index c = vert2col[m.tri(b.wall_tris()[f])[i]];
      if (c != kInvalid) col2faces[c].push_back(f);
    }
  std::vector<double> out(nc, 0.0);
  for (Index c = 0; c < nc; ++c) {
    const Index first = vert2col[b.wall_verts()[c]];
    if (first != c) {
      out[c] = out[first];
      continue;
    }
    const std::vector<Vec3> planes = b.column_slide_normals(c);
    for (const std::vector<Vec3>& normals : b.wall_vertex_sectors(c, col2faces[c])) {
      bool ok = false;
      const double d = least_skew_deg(normals, planes, &ok);
      out[c] = std::max(out[c], ok ? d : 90.0);
    }
  }
  return out;
}

}  // namespace lamina
