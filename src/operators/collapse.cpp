#include "operators/collapse.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

bool has_vertex(const Index* verts, int n, Index v) { return std::find(verts, verts + n, v) != verts + n; }

Vec3 tri_normal(const Mesh& m, const Index* t, Index from, Index to) {
  Vec3 p[3];
  for (int i = 0; i < 3; ++i) p[i] = m.point(t[i] == from ? to : t[i]);
  return cross(sub(p[1], p[0]), sub(p[2], p[0]));
}

// The boundary triangles on faces of `ball` that contain v, once each.
void boundary_tris_of(const Mesh& m, const std::vector<Index>& ball, Index v, std::vector<Index>& out) {
  out.clear();
  for (Index t : ball)
    for (int f = 0; f < 4; ++f) {
      const FaceLink l = m.mirror(t, f);
      if (!link_is_tri(l) || m.tet(t)[f] == v) continue;  // face f is opposite vertex f
      const Index k = link_tri_index(l);
      if (std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
    }
}

// The surface checks: v on the boundary collapses along a boundary edge that
// carries every tag of v, and the moved triangles keep their side.
Status check_surface(const Mesh& m, Index v, Index u, const std::vector<Index>& tris, double min_cos) {
  std::vector<Index> tags_v, tags_uv;
  for (Index k : tris) {
    const Index tag = m.tri2tag[k];
    if (std::find(tags_v.begin(), tags_v.end(), tag) == tags_v.end()) tags_v.push_back(tag);
    if (has_vertex(m.tri(k), 3, u) && std::find(tags_uv.begin(), tags_uv.end(), tag) == tags_uv.end())
      tags_uv.push_back(tag);
  }
  if (tags_uv.size() != tags_v.size()) return Status::Topology;
  for (Index k : tris) {
    if (has_vertex(m.tri(k), 3, u)) continue;
    const Vec3 before = tri_normal(m, m.tri(k), v, v), after = tri_normal(m, m.tri(k), v, u);
    const double nb = norm(before), na = norm(after);
    if (!(na > 0) || !(dot(before, after) >= min_cos * nb * na)) return Status::SurfaceQuality;
  }
  return Status::Applied;
}

}  // namespace

Status collapse_vertex(Mesh& m, Index v, Index u, const FrozenSet* frozen, const CollapseOptions& options) {
  const Index nv = m.num_verts();
  if (v < 0 || v >= nv || u < 0 || u >= nv || u == v || !m.vert_alive(v) || !m.vert_alive(u) ||
      !(options.max_surface_turn_deg >= 0 && options.max_surface_turn_deg <= 180))
    return Status::InvalidInput;
  thread_local std::vector<Index> ball, shell, keep, tris;
  m.ball(v, ball);
  if (ball.empty()) return Status::InvalidInput;
  shell.clear();
  keep.clear();
  for (Index t : ball) {
    if (frozen && frozen->contains(t)) return Status::Frozen;
    (has_vertex(m.tet(t), 4, u) ? shell : keep).push_back(t);
  }
  if (shell.empty()) return Status::Topology;  // u-v is not an edge
  boundary_tris_of(m, ball, v, tris);
  const double min_cos = std::cos(options.max_surface_turn_deg * M_PI / 180.0);
  if (!tris.empty()) {
    const Status s = check_surface(m, v, u, tris, min_cos);
    if (s != Status::Applied) return s;
  }
  // The new tets: v replaced by u in place (same slot, same orientation).
  for (Index t : keep) {
    Vec3 p[4];
    for (int i = 0; i < 4; ++i) p[i] = m.point(m.tet(t)[i] == v ? u : m.tet(t)[i]);
    if (orient3d_sign(p[0], p[1], p[2], p[3]) <= 0) return Status::Inverted;
  }
  // Each shell tet d = (u, v, x, y) leaves; what lay across its face x-y-v
  // (a kept tet or a triangle) meets what lay across x-y-u.
  struct Glue {
    FaceLink across_v, across_u;
  };
  thread_local std::vector<Glue> glue;
  glue.clear();
  for (Index d : shell) {
    const int iu = m.local_vertex(d, u), iv = m.local_vertex(d, v);
    const Glue g{m.mirror(d, iu), m.mirror(d, iv)};  // face opposite u contains v, and back
    if (!link_is_tet(g.across_v) && !link_is_tet(g.across_u)) return Status::Topology;
    glue.push_back(g);
  }
  // Last (a scan of all feature edges): v must be on none.
  for (Index e = 0; e < m.num_edges(); ++e)
    if (m.edge2verts[2 * e] == v || m.edge2verts[2 * e + 1] == v) return Status::Topology;

  // Apply. The triangles on u-v go (found before v turns into u).
  thread_local std::vector<Index> gone;
  gone.clear();
  for (Index k : tris)
    if (has_vertex(m.tri(k), 3, u)) gone.push_back(k);
  for (Index t : keep) m.tet2verts[4 * static_cast<std::size_t>(t) + m.local_vertex(t, v)] = u;
  for (Index k : tris)
    if (!has_vertex(m.tri(k), 3, u))
      for (int i = 0; i < 3; ++i)
        if (m.tri2verts[3 * static_cast<std::size_t>(k) + i] == v) m.tri2verts[3 * static_cast<std::size_t>(k) + i] = u;
  for (const Glue& g : glue) {
    if (link_is_tet(g.across_v) && link_is_tet(g.across_u)) {
      m.set_adjacency(link_tet(g.across_v), link_face(g.across_v), link_tet(g.across_u), link_face(g.across_u));
    } else if (link_is_tet(g.across_v)) {
      m.link_boundary(link_tet(g.across_v), link_face(g.across_v), link_tri_index(g.across_u));
    } else {
      m.link_boundary(link_tet(g.across_u), link_face(g.across_u), link_tri_index(g.across_v));
    }
  }
  for (Index d : shell) m.remove_tet(d);
  // Largest index first: remove_tri moves the last triangle into the freed slot.
  std::sort(gone.rbegin(), gone.rend());
  for (Index k : gone) m.remove_tri(k);
  // One live tet per vertex the removed tets touched.
  for (const Glue& g : glue) {
    const Index t = link_tet(link_is_tet(g.across_u) ? g.across_u : g.across_v);
    for (int i = 0; i < 4; ++i) m.vert2tet[m.tet(t)[i]] = t;
  }
  if (!keep.empty()) m.vert2tet[u] = keep.back();
  m.kill_vertex(v);
  if (!m.hybrids.empty())
    m.hybrids.erase(std::remove_if(m.hybrids.begin(), m.hybrids.end(),
                                   [&](const HybridElement& h) {
                                     return has_vertex(h.verts.data(), hybrid_num_verts(h.type), v);
                                   }),
                    m.hybrids.end());
  return Status::Applied;
}

}  // namespace lamina
