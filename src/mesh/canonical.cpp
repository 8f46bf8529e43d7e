#include "mesh/canonical.hpp"

#include <algorithm>
#include <array>
#include <numeric>

namespace lamina {
namespace {

// The even permutation of a tet's vertices that puts the smallest first
// (the orientation is kept): rotate the other three so that the second is
// their smallest.
std::array<Index, 4> rotated(std::array<Index, 4> v) {
  static const int kEven[12][4] = {{0, 1, 2, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {1, 0, 3, 2}, {1, 2, 0, 3}, {1, 3, 2, 0},
                                   {2, 0, 1, 3}, {2, 1, 3, 0}, {2, 3, 0, 1}, {3, 0, 2, 1}, {3, 1, 0, 2}, {3, 2, 1, 0}};
  std::array<Index, 4> best = v;
  for (const auto& p : kEven) {
    const std::array<Index, 4> c{v[p[0]], v[p[1]], v[p[2]], v[p[3]]};
    if (c < best) best = c;
  }
  return best;
}

// A triangle rotated to start at its smallest vertex (orientation kept).
std::array<Index, 3> rotated(std::array<Index, 3> v) {
  while (v[0] != std::min({v[0], v[1], v[2]})) std::rotate(v.begin(), v.begin() + 1, v.end());
  return v;
}

}  // namespace

CanonicalOrder canonical_order(const Mesh& m) {
  CanonicalOrder out;
  std::vector<Index> verts;
  for (Index v = 0; v < m.num_verts(); ++v)
    if (m.vert_alive(v)) verts.push_back(v);
  std::sort(verts.begin(), verts.end(), [&](Index a, Index b) { return m.point(a) < m.point(b); });
  out.old2new_verts.assign(m.num_verts(), kInvalid);
  Mesh& c = out.mesh;
  for (Index v : verts) out.old2new_verts[v] = c.add_vertex(m.point(v), m.vert2ref.empty() ? 0 : m.vert2ref[v]);
  const auto& o2n = out.old2new_verts;
  // Tets: (rotated new vertices, tag, old slot), sorted.
  std::vector<std::pair<std::array<Index, 5>, Index>> tets;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const Index* v = m.tet(t);
    const auto r = rotated(std::array<Index, 4>{o2n[v[0]], o2n[v[1]], o2n[v[2]], o2n[v[3]]});
    tets.push_back({{r[0], r[1], r[2], r[3], m.tet2tag.empty() ? 0 : m.tet2tag[t]}, t});
  }
  std::sort(tets.begin(), tets.end());
  out.old2new_tets.assign(m.num_tet_slots(), kInvalid);
  for (const auto& [k, t] : tets) out.old2new_tets[t] = c.add_tet(k[0], k[1], k[2], k[3], k[4]);
  std::vector<std::array<Index, 4>> tris;
  for (Index k = 0; k < m.num_tris(); ++k) {
    const Index* v = m.tri(k);
    const auto r = rotated(std::array<Index, 3>{o2n[v[0]], o2n[v[1]], o2n[v[2]]});
    tris.push_back({r[0], r[1], r[2], m.tri2tag[k]});
  }
  std::sort(tris.begin(), tris.end());
  for (const auto& k : tris) c.add_tri(k[0], k[1], k[2], k[3]);
  std::vector<std::array<Index, 3>> edges;
  for (Index k = 0; k < m.num_edges(); ++k) {
    const Index a = o2n[m.edge2verts[2 * k]], b = o2n[m.edge2verts[2 * k + 1]];
    edges.push_back({std::min(a, b), std::max(a, b), m.edge2tag[k]});
  }
  std::sort(edges.begin(), edges.end());
  for (const auto& k : edges) c.add_edge(k[0], k[1], k[2]);
  c.region_names = m.region_names;
  c.surface_names = m.surface_names;
  c.curve_names = m.curve_names;
  c.build_adjacency();
  return out;
}

}  // namespace lamina
