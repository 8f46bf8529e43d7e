// distance_report: how far the mesh's boundary vertices are from the model.
#include "geometry/geometry.hpp"

#include <algorithm>

namespace lamina::geom {

DistanceReport distance_report(const Mesh& m, const Geometry& g) {
  DistanceReport r;
  const Index nv = m.num_verts();
  std::vector<double> vert2dist(nv, -1.0);   // largest distance over the vertex's tags
  std::vector<char> vert2boundary(nv, 0);    // 1: on a boundary triangle
  std::vector<Index> last_tag(nv, kInvalid); // skip repeated (vertex, tag) pairs
  for (Index k = 0; k < m.num_tris(); ++k) {
    Index tag = m.tri2tag[k];
    bool known = g.has_surface(tag);
    for (int i = 0; i < 3; ++i) {
      Index v = m.tri2verts[3 * k + i];
      vert2boundary[v] = 1;
      if (!known || last_tag[v] == tag) continue;
      last_tag[v] = tag;
      Projection pr = g.project_surface(tag, m.point(v));
      if (!pr.ok) continue;
      vert2dist[v] = std::max(vert2dist[v], pr.distance);
      double& by_tag = r.max_by_tag[tag];
      by_tag = std::max(by_tag, pr.distance);
    }
  }
  double sum = 0;
  for (Index v = 0; v < nv; ++v) {
    if (!vert2boundary[v]) continue;
    if (vert2dist[v] < 0) {
      ++r.unprojected;
      continue;
    }
    ++r.vertices;
    sum += vert2dist[v];
    if (r.worst_vertex == kInvalid || vert2dist[v] > r.max) {
      r.max = vert2dist[v];
      r.worst_vertex = v;
    }
  }
  r.mean = r.vertices > 0 ? sum / r.vertices : 0.0;
  return r;
}

}  // namespace lamina::geom
