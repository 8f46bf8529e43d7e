#include "layers/remove.hpp"

#include <algorithm>
#include <array>
#include <vector>

#include "mesh/vec3.hpp"
#include "operators/collapse.hpp"

namespace lamina {
namespace {

bool contains(const std::vector<Index>& tags, Index tag) { return std::find(tags.begin(), tags.end(), tag) != tags.end(); }

// Per vertex: on a boundary triangle that is not on a sliding plane (a wall,
// or a surface the layers met): such points never move.
std::vector<char> off_slide_boundary(const Mesh& m, const std::vector<Index>& slide_tags) {
  std::vector<char> fixed(m.num_verts(), 0);
  for (Index k = 0; k < m.num_tris(); ++k)
    if (!contains(slide_tags, m.tri2tag[k]))
      for (int i = 0; i < 3; ++i) fixed[m.tri(k)[i]] = 1;
  return fixed;
}

std::array<Index, 4> sorted_verts(const Mesh& m, Index t) {
  std::array<Index, 4> v;
  std::copy_n(m.tet(t), 4, v.begin());
  std::sort(v.begin(), v.end());
  return v;
}

using Edge = std::array<Index, 2>;

// Per vertex, the prism lateral edges (i, i+3) and the given edges at it,
// as a compact graph.
struct Lateral {
  std::vector<Index> start, next;
  explicit Lateral(const Mesh& m, const std::vector<Edge>& extra = {}) : start(m.num_verts() + 1, 0) {
    std::vector<Edge> edges = extra;
    for (const HybridElement& h : m.hybrids)
      if (h.type == HybridType::Prism)
        for (int i = 0; i < 3; ++i) edges.push_back({h.verts[i], h.verts[i + 3]});
    for (const Edge& e : edges) ++start[e[0] + 1], ++start[e[1] + 1];
    for (Index v = 0; v < m.num_verts(); ++v) start[v + 1] += start[v];
    next.resize(start.back());
    std::vector<Index> fill(start.begin(), start.end() - 1);
    for (const Edge& e : edges) {
      next[fill[e[0]]++] = e[1];
      next[fill[e[1]]++] = e[0];
    }
  }
};

// Hexahedra with two lateral edges (i, i+4) that step from one depth d to
// d + 1 stand in the layers: their other lateral edges step so too (the fan
// columns of a trailing edge, on no prism, are found so). Repeated until no
// hexahedron adds a depth; returns the lateral edges of those hexahedra.
std::vector<Edge> hex_depths(const Mesh& m, std::vector<int>& depth) {
  std::vector<Edge> edges;
  std::vector<char> done(m.hybrids.size(), 0);
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < m.hybrids.size(); ++k) {
      const HybridElement& h = m.hybrids[k];
      if (h.type != HybridType::Hex || done[k]) continue;
      int d = -1, steps = 0;
      bool one_depth = true;
      for (int i = 0; i < 4; ++i) {
        const int lo = depth[h.verts[i]], hi = depth[h.verts[i + 4]];
        if (lo < 0 || hi != lo + 1) continue;
        one_depth = one_depth && (d < 0 || lo == d);
        d = lo;
        ++steps;
      }
      if (steps < 2 || !one_depth) continue;
      done[k] = 1;
      for (int i = 0; i < 4; ++i) {
        const Index lo = h.verts[i], hi = h.verts[i + 4];
        if (depth[lo] < 0) depth[lo] = d, changed = true;
        if (depth[hi] < 0) depth[hi] = d + 1, changed = true;
        if (depth[lo] == d && depth[hi] == d + 1) edges.push_back({lo, hi});
      }
    }
  }
  return edges;
}

// The neighbours of v one layer lower or more, the column's own first:
// lateral edges, then the other vertices of v's ball; nearest first in each.
void collapse_targets(const Mesh& m, const Lateral& lat, const std::vector<int>& depth, Index v,
                      std::vector<Index>& out) {
  out.clear();
  const Vec3 p = m.point(v);
  const auto by_distance = [&](Index a, Index b) { return dist(m.point(a), p) < dist(m.point(b), p); };
  for (Index k = lat.start[v]; k < lat.start[v + 1]; ++k) {
    const Index u = lat.next[k];
    if (depth[u] >= 0 && depth[u] < depth[v] && std::find(out.begin(), out.end(), u) == out.end()) out.push_back(u);
  }
  std::sort(out.begin(), out.end(), by_distance);
  const std::size_t own = out.size();
  for (Index t : m.ball(v))
    for (int i = 0; i < 4; ++i) {
      const Index u = m.tet(t)[i];
      if (depth[u] >= 0 && depth[u] < depth[v] && std::find(out.begin(), out.end(), u) == out.end()) out.push_back(u);
    }
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(own), out.end(), by_distance);
}

// All the other vertices of v's ball: those of v's depth first, nearest
// first in each group.
void any_targets(const Mesh& m, const std::vector<int>& depth, Index v, std::vector<Index>& out) {
  out.clear();
  for (Index t : m.ball(v))
    for (int i = 0; i < 4; ++i) {
      const Index u = m.tet(t)[i];
      if (u != v && std::find(out.begin(), out.end(), u) == out.end()) out.push_back(u);
    }
  const Vec3 p = m.point(v);
  std::sort(out.begin(), out.end(), [&](Index a, Index b) {
    const bool sa = depth[a] == depth[v], sb = depth[b] == depth[v];
    if (sa != sb) return sa;
    return dist(m.point(a), p) < dist(m.point(b), p);
  });
}

// Depths from the layer index, for the layers standing on these walls only.
// A vertex of layer tets lies at level 1 + the lowest of their layers, or 0
// on a wall (a boundary that is not a sliding plane). Going up from the
// walls' vertices, a layer-l tet belongs to them when all its level-l
// vertices do; its level-(l+1) vertices then do too. So another wall's
// layers are left out, also where the walls meet.
void depth_from_index(const Mesh& m, const std::vector<Index>& wall_tags, const std::vector<Index>& slide_tags,
                      const std::vector<int>& tet2layer, std::vector<int>& depth) {
  const Index n = std::min<Index>(m.num_tet_slots(), static_cast<Index>(tet2layer.size()));
  const std::vector<char> fixed = off_slide_boundary(m, slide_tags);
  std::vector<int> level(m.num_verts(), -1);
  std::vector<std::vector<Index>> by_layer;
  for (Index t = 0; t < n; ++t) {
    const int layer = tet2layer[t];
    if (layer < 0 || !m.tet_alive(t)) continue;
    if (layer >= static_cast<int>(by_layer.size())) by_layer.resize(layer + 1);
    by_layer[layer].push_back(t);
    for (int i = 0; i < 4; ++i) {
      int& l = level[m.tet(t)[i]];
      l = l < 0 ? layer + 1 : std::min(l, layer + 1);
    }
  }
  std::vector<char> ours(m.num_verts(), 0);  // of these walls: depth 0 in `depth` so far
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (level[v] >= 0 && fixed[v]) level[v] = 0;
    ours[v] = depth[v] == 0;
  }
  for (int l = 0; l < static_cast<int>(by_layer.size()); ++l)
    for (Index t : by_layer[l]) {
      bool standing = true;
      for (int i = 0; i < 4; ++i) {
        const Index v = m.tet(t)[i];
        standing = standing && (level[v] != l || ours[v]);
      }
      if (!standing) continue;
      for (int i = 0; i < 4; ++i)
        if (level[m.tet(t)[i]] == l + 1) ours[m.tet(t)[i]] = 1;
    }
  for (Index v = 0; v < m.num_verts(); ++v)
    if (ours[v] && level[v] > 0) depth[v] = level[v];
}

// Depths from the layer index when there is one, else up the prism lateral
// edges from the walls, then across hexahedra (their edges to hex_edges).
std::vector<int> depths(const Mesh& m, const std::vector<Index>& wall_tags, const std::vector<Index>& slide_tags,
                        const std::vector<int>* tet2layer, const Lateral& lat, std::vector<Edge>* hex_edges) {
  std::vector<int> depth(m.num_verts(), -1);
  std::vector<Index> queue;
  for (Index k = 0; k < m.num_tris(); ++k)
    if (contains(wall_tags, m.tri2tag[k]))
      for (int i = 0; i < 3; ++i) {
        const Index v = m.tri(k)[i];
        if (depth[v] < 0) depth[v] = 0, queue.push_back(v);
      }
  if (tet2layer && !tet2layer->empty()) {
    depth_from_index(m, wall_tags, slide_tags, *tet2layer, depth);
    return depth;
  }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const Index v = queue[q];
    for (Index k = lat.start[v]; k < lat.start[v + 1]; ++k) {
      const Index u = lat.next[k];
      if (depth[u] < 0) depth[u] = depth[v] + 1, queue.push_back(u);
    }
  }
  std::vector<Edge> edges = hex_depths(m, depth);
  if (hex_edges) hex_edges->swap(edges);
  return depth;
}

}  // namespace

std::vector<int> layer_depths(const Mesh& m, const std::vector<Index>& wall_tags,
                              const std::vector<Index>& slide_tags, const std::vector<int>* tet2layer) {
  return depths(m, wall_tags, slide_tags, tet2layer, Lateral(m), nullptr);
}

LayerRemoval remove_layers(Mesh& m, const std::vector<Index>& wall_tags, const std::vector<Index>& slide_tags,
                           const std::vector<int>* tet2layer) {
  LayerRemoval r;
  std::vector<Edge> hex_edges;
  std::vector<int> depth = depths(m, wall_tags, slide_tags, tet2layer, Lateral(m), &hex_edges);
  const Lateral lat(m, hex_edges);  // a point collapses down its own column first
  const std::vector<char> fixed = off_slide_boundary(m, slide_tags);
  std::vector<Index> points;
  for (Index v = 0; v < m.num_verts(); ++v)
    if (depth[v] > 0 && !fixed[v] && m.vert_alive(v)) points.push_back(v);
  r.points = static_cast<Index>(points.size());
  // The records of the layers go first (each collapse then only scans the
  // others); they would not survive their points anyway.
  std::vector<char> layer_point(m.num_verts(), 0);
  for (Index v : points) layer_point[v] = 1;
  std::vector<HybridElement> others;
  for (const HybridElement& h : m.hybrids) {
    bool in_layer = false;
    for (int i = 0; i < hybrid_num_verts(h.type); ++i) in_layer = in_layer || layer_point[h.verts[i]];
    if (!in_layer || h.type == HybridType::Quad) {
      others.push_back(h);
      continue;
    }
    ++(h.type == HybridType::Prism ? r.prisms : h.type == HybridType::Hex ? r.hexes : r.pyramids);
  }
  m.hybrids.swap(others);
  for (Index v : points) r.depth = std::max(r.depth, depth[v]);
  // The top first; a point whose collapses all fail is tried again after the
  // others of its sweep (their removal can free it).
  std::stable_sort(points.begin(), points.end(), [&](Index a, Index b) { return depth[a] > depth[b]; });
  std::vector<Status> last(m.num_verts(), Status::Applied);
  std::vector<Index> targets, left;
  // Sweeps of collapses into lower neighbours; then the points that no
  // lower neighbour can take (each such collapse would invert a tet, as next
  // to a vertex the volume improvement put just above the layers) go into
  // any neighbour: one of their own layer first, then the others, nearest
  // first.
  for (const bool sideways : {false, true})
    for (int sweep = 0; sweep < 8 && !points.empty(); ++sweep) {
      left.clear();
      for (Index v : points) {
        if (sideways) any_targets(m, depth, v, targets);
        else collapse_targets(m, lat, depth, v, targets);
        Status s = Status::Topology;  // no neighbour to go into
        for (Index u : targets)
          if ((s = collapse_vertex(m, v, u)) == Status::Applied) break;
        if (s == Status::Applied) {
          ++r.removed;
          r.sideways += sideways;
          depth[v] = -1;
        } else {
          last[v] = s;
          left.push_back(v);
        }
      }
      if (left.size() == points.size()) break;
      points.swap(left);
    }
  for (Index v : points) r.kept.add(last[v]);  // those still there
  return r;
}

LayerIndexByVertices::LayerIndexByVertices(const Mesh& m, const std::vector<int>& tet2layer) {
  const Index n = std::min<Index>(m.num_tet_slots(), static_cast<Index>(tet2layer.size()));
  for (Index t = 0; t < n; ++t)
    if (m.tet_alive(t) && tet2layer[t] >= 0) by_verts_.emplace_back(sorted_verts(m, t), tet2layer[t]);
  std::sort(by_verts_.begin(), by_verts_.end());
}

std::vector<int> LayerIndexByVertices::after(const Mesh& m) const {
  std::vector<int> out(m.num_tet_slots(), -1);
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    const std::array<Index, 4> key = sorted_verts(m, t);
    const auto it = std::lower_bound(by_verts_.begin(), by_verts_.end(), std::make_pair(key, -1));
    if (it != by_verts_.end() && it->first == key) out[t] = it->second;
  }
  return out;
}

}  // namespace lamina
