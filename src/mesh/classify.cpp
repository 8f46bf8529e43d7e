// Vertex classification (see classify.hpp).
#include "mesh/classify.hpp"

#include <algorithm>
#include <cmath>

#include "base/error.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {


Vec3 tri_normal(const Mesh& m, Index k) {
  const Index* t = m.tri(k);
  return cross(sub(m.point(t[1]), m.point(t[0])), sub(m.point(t[2]), m.point(t[0])));
}

// Angle in degrees between vectors a and b (0 when either is zero).
double angle_deg(const Vec3& a, const Vec3& b) {
  const double na = std::sqrt(dot(a, a)), nb = std::sqrt(dot(b, b));
  if (!(na > 0) || !(nb > 0)) return 0;
  const double c = std::max(-1.0, std::min(1.0, dot(a, b) / (na * nb)));
  return std::acos(c) * 180.0 / M_PI;
}

struct EdgeUse {
  Index a, b, tri;
  bool operator<(const EdgeUse& o) const { return a != o.a ? a < o.a : (b != o.b ? b < o.b : tri < o.tri); }
};

void check_ids(const Mesh& m) {
  const Index n = m.num_verts();
  for (Index k = 0; k < m.num_tris(); ++k)
    for (int i = 0; i < 3; ++i)
      if (m.tri(k)[i] < 0 || m.tri(k)[i] >= n)
        throw_error("classify_vertices: triangle ", k, " references vertex ", m.tri(k)[i], " (mesh has ", n, ")");
  for (Index e = 0; e < m.num_edges(); ++e)
    for (int i = 0; i < 2; ++i)
      if (m.edge2verts[2 * e + i] < 0 || m.edge2verts[2 * e + i] >= n)
        throw_error("classify_vertices: feature edge ", e, " references vertex ", m.edge2verts[2 * e + i],
                    " (mesh has ", n, ")");
}

// Is the boundary edge used by triangles uses[k0..k1) a ridge?
bool is_ridge_group(const Mesh& m, const std::vector<EdgeUse>& uses, std::size_t k0, std::size_t k1,
                    double feature_angle_deg) {
  if (k1 - k0 != 2) return true;
  const Index t0 = uses[k0].tri, t1 = uses[k0 + 1].tri;
  if (m.tri2tag[t0] != m.tri2tag[t1]) return true;
  return angle_deg(tri_normal(m, t0), tri_normal(m, t1)) > feature_angle_deg;
}

}  // namespace

std::vector<Index> surface_vertices(const Mesh& m, Index tag) {
  std::vector<Index> out;
  for (Index k = 0; k < m.num_tris(); ++k)
    if (m.tri2tag[k] == tag) out.insert(out.end(), m.tri(k), m.tri(k) + 3);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

VertexTags vertex_tags(const Mesh& m) {
  const Index n = m.num_verts();
  std::vector<std::pair<Index, Index>> vert_tag;
  vert_tag.reserve(3 * m.num_tris());
  for (Index k = 0; k < m.num_tris(); ++k)
    for (int i = 0; i < 3; ++i) vert_tag.emplace_back(m.tri(k)[i], m.tri2tag[k]);
  std::sort(vert_tag.begin(), vert_tag.end());
  vert_tag.erase(std::unique(vert_tag.begin(), vert_tag.end()), vert_tag.end());
  VertexTags vt;
  vt.offset.assign(n + 1, 0);
  for (const auto& p : vert_tag)
    if (p.first >= 0 && p.first < n) ++vt.offset[p.first + 1];
  for (Index v = 0; v < n; ++v) vt.offset[v + 1] += vt.offset[v];
  vt.tags.reserve(vert_tag.size());
  for (const auto& p : vert_tag)
    if (p.first >= 0 && p.first < n) vt.tags.push_back(p.second);
  return vt;
}

std::vector<std::array<Index, 2>> ridge_edges(const Mesh& m, const ClassifyOptions& options) {
  check_ids(m);
  std::vector<EdgeUse> uses;
  uses.reserve(3 * m.num_tris());
  for (Index k = 0; k < m.num_tris(); ++k)
    for (int i = 0; i < 3; ++i) {
      const Index a = m.tri(k)[i], b = m.tri(k)[(i + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), k});
    }
  std::sort(uses.begin(), uses.end());
  std::vector<std::array<Index, 2>> ridges;
  for (std::size_t k = 0; k < uses.size();) {
    std::size_t e = k + 1;
    while (e < uses.size() && uses[e].a == uses[k].a && uses[e].b == uses[k].b) ++e;
    if (is_ridge_group(m, uses, k, e, options.feature_angle_deg)) ridges.push_back({uses[k].a, uses[k].b});
    k = e;
  }
  if (options.use_feature_edges)
    for (Index e = 0; e < m.num_edges(); ++e) {
      const Index a = m.edge2verts[2 * e], b = m.edge2verts[2 * e + 1];
      if (a != b) ridges.push_back({std::min(a, b), std::max(a, b)});
    }
  std::sort(ridges.begin(), ridges.end());
  ridges.erase(std::unique(ridges.begin(), ridges.end()), ridges.end());
  return ridges;
}

namespace {

// Class of a boundary vertex v from its tag count and its ridge neighbours.
VertexClass boundary_class(const Mesh& m, Index v, Index num_tags, const std::vector<Index>& ridge_nbrs,
                           double feature_angle_deg) {
  if (num_tags > 2) return VertexClass::Corner;
  if (ridge_nbrs.empty()) return num_tags == 2 ? VertexClass::Ridge : VertexClass::Surface;
  if (ridge_nbrs.size() != 2) return VertexClass::Corner;
  // Turning angle of the ridge at v: between (v - a) and (b - v).
  const Vec3 p = m.point(v);
  const double turn = angle_deg(sub(p, m.point(ridge_nbrs[0])), sub(m.point(ridge_nbrs[1]), p));
  return turn > feature_angle_deg ? VertexClass::Corner : VertexClass::Ridge;
}

}  // namespace

void classify_vertices(Mesh& m, const ClassifyOptions& options) {
  const Index n = m.num_verts();
  if (static_cast<Index>(m.vert2class.size()) != n) m.vert2class.resize(n, VertexClass::Unknown);
  const auto ridges = ridge_edges(m, options);
  std::vector<std::vector<Index>> vert2ridge_nbrs(n);
  for (const auto& r : ridges) {
    vert2ridge_nbrs[r[0]].push_back(r[1]);
    vert2ridge_nbrs[r[1]].push_back(r[0]);
  }
  const VertexTags vt = vertex_tags(m);
  std::vector<char> used(n, 0);
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t))
      for (int i = 0; i < 4; ++i) used[m.tet(t)[i]] = 1;
  for (Index v = 0; v < n; ++v) {
    if (m.vert2class[v] == VertexClass::Dead) continue;
    if (!used[v]) {
      m.vert2class[v] = VertexClass::Unknown;
    } else if (vt.count(v) == 0 && vert2ridge_nbrs[v].empty()) {
      m.vert2class[v] = VertexClass::Interior;
    } else {
      m.vert2class[v] = boundary_class(m, v, vt.count(v), vert2ridge_nbrs[v], options.feature_angle_deg);
    }
  }
  for (const auto& o : options.overrides) {
    if (o.first < 0 || o.first >= n)
      throw_error("classify_vertices: override of vertex ", o.first, " (mesh has ", n, " vertices)");
    m.vert2class[o.first] = o.second;
  }
}

ClassCounts count_classes(const Mesh& m) {
  ClassCounts c;
  for (VertexClass k : m.vert2class) switch (k) {
      case VertexClass::Unknown: ++c.unknown; break;
      case VertexClass::Interior: ++c.interior; break;
      case VertexClass::Surface: ++c.surface; break;
      case VertexClass::Ridge: ++c.ridge; break;
      case VertexClass::Corner: ++c.corner; break;
      case VertexClass::Dead: ++c.dead; break;
    }
  return c;
}

}  // namespace lamina
