// Fan columns (LayerOptions::fan_angle_deg). Where two sub-columns lean
// far apart (a trailing edge: nearly 180 deg), the hexahedron between them
// is a flat slab. Fan columns, with no wall face, go between them: each
// steps along the slerp of its bounds' steps, goes in between them in the
// first layer (the multi-normal cavity) and after them above it, and turns
// the ridge gap into a ladder of hexahedra. A ridge line's fans all get as
// many columns, so the ladders match; next to a vertex without fans the gap
// is one cell of tets while the layers grow, split afterwards into the
// hexahedra and prisms its tets fill (split_transition_elements).
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "layers/gap_geometry.hpp"
#include "layers/layers.hpp"
#include "layers/normals.hpp"
#include "layers/union_find.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/vec3.hpp"

namespace lamina {

using detail::inward_normal;
using detail::orient_positive;
using detail::tets_fill;

// Fan columns in the wedges between sub-columns. A wedge is a split
// vertex's pair of sub-columns across a split edge; the wedges at the two
// ends of each split edge are linked, so a ridge line's wedges form one set,
// and every fan of a set gets as many columns as its widest turn needs (the
// ridge gaps between two fans stay ladders of hexahedra). Where fans would
// meet trouble, none: a corner (3+ sectors) or a wedge turning nearly
// opposite (over kMaxFanTurnDeg: the plane a fan turns in is not defined)
// and the vertices next to a corner; a set reaching a closed ridge; a fan
// between two vertices without (the gap next to a vertex without fans is
// one cell of tets, add_gap_cells).
void LayerBuilder::add_fans(const std::vector<SplitEdgeRef>& edges, const std::vector<int>& col2sectors) {
  if (!(opt_.fan_angle_deg < 180)) return;
  std::vector<std::pair<Index, Index>> wedges;  // (lo, hi), lo < hi
  std::map<std::pair<Index, Index>, Index> wedge_ids;
  auto wedge_of = [&](Index f, Index g, Index v) {
    const Index x = face_column(f, v), y = face_column(g, v);
    const auto [it, added] = wedge_ids.emplace(std::make_pair(std::min(x, y), std::max(x, y)), wedges.size());
    if (added) wedges.push_back(it->first);
    return it->second;
  };
  std::vector<std::array<Index, 2>> links;
  for (const SplitEdgeRef& e : edges) links.push_back({wedge_of(e.f, e.g, e.v), wedge_of(e.f, e.g, e.u)});
  const Index nw = static_cast<Index>(wedges.size());
  UnionFind sets(nw);
  for (const auto& l : links) sets.unite(l[0], l[1]);
  auto sectors = [&](Index w) { return col2sectors[col_sibling_[wedges[w].first]]; };
  std::vector<int> count(nw, 1);  // per set root: wedges in each of its fans
  std::vector<char> fans(nw, 0);   // the wedge takes fan columns
  std::vector<char> mixed(nw, 0);  // per set root: it reaches a vertex with a closed ridge
  for (Index w = 0; w < nw; ++w) {
    const Index r = sets.find(w);
    mixed[r] = mixed[r] || sectors(w) < 0;
    const double turn = sectors(w) == 2 ? wedge_turn_deg(wedges[w].first, wedges[w].second) : INFINITY;
    if (!(turn <= kMaxFanTurnDeg)) continue;
    count[r] = std::max(count[r], static_cast<int>(std::ceil(turn / opt_.fan_angle_deg - 1e-9)));
    fans[w] = 1;
  }
  for (const auto& l : links)
    for (int k = 0; k < 2; ++k)
      if (std::abs(sectors(l[1 - k])) >= 3) fans[l[k]] = 0;
  std::vector<char> paired(nw, 0);
  for (const auto& l : links)
    if (l[0] != l[1] && fans[l[0]] && fans[l[1]]) paired[l[0]] = paired[l[1]] = 1;
  for (Index w = 0; w < nw; ++w) {
    const Index r = sets.find(w);
    if (paired[w] && !mixed[r] && count[r] >= 2) add_fan_columns(wedges[w].first, wedges[w].second, count[r]);
  }
}

// The angle (deg) between the most normal directions of sub-columns lo and
// hi's faces; infinity when either has none.
double LayerBuilder::wedge_turn_deg(Index lo, Index hi) const {
  MostNormal mn[2];
  std::vector<Vec3> normals;
  for (int s = 0; s < 2; ++s) {
    const Index c = s == 0 ? lo : hi;
    normals.clear();
    for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1]; ++k)
      normals.push_back(inward_normal(m_, wall_tris_[wall2faces_[k]]));
    mn[s] = most_normal(normals.data(), static_cast<int>(normals.size()));
  }
  if (lo == hi || !mn[0].ok || !mn[1].ok) return INFINITY;
  return std::acos(std::clamp(dot(mn[0].n, mn[1].n), -1.0, 1.0)) * 180.0 / M_PI;
}

// wedges - 1 fan columns between the sub-columns lo and hi of one vertex,
// inserted between them (fan order: lo, the fan columns, hi).
void LayerBuilder::add_fan_columns(Index lo, Index hi, int wedges) {
  const Index first = col_sibling_[lo];
  std::vector<Index>& sibs = siblings_[first];
  sibs.erase(std::find(sibs.begin(), sibs.end(), hi));
  for (int k = 1; k < wedges; ++k) {
    const Index c = add_sub_column(first, wall_verts_[lo]);
    fan_.resize(columns_.size());
    fan_[c] = {lo, hi, static_cast<double>(k) / wedges};
    ++num_fan_;
  }
  sibs.push_back(hi);
}

Index LayerBuilder::fan_siblings(Index c) const {
  const auto& sibs = siblings_[col_sibling_[c]];
  return static_cast<Index>(std::count_if(sibs.begin(), sibs.end(), [&](Index u) { return is_fan_column(u); }));
}

// The columns of a split wall vertex from its sub-column a1 to a2 across
// their wedge: a1, the fan columns between them in turning order, a2 ({a1}
// when a1 == a2).
std::vector<Index> LayerBuilder::wedge_path(Index a1, Index a2) const {
  std::vector<Index> path{a1};
  if (a1 == a2) return path;
  for (Index u : siblings_[col_sibling_[a1]])
    if (is_fan_column(u) && ((fan_[u].lo == a1 && fan_[u].hi == a2) || (fan_[u].lo == a2 && fan_[u].hi == a1)))
      path.push_back(u);
  if (path.size() > 1 && fan_[path[1]].lo == a2) std::reverse(path.begin() + 1, path.end());
  path.push_back(a2);
  return path;
}

// The step of fan column c: its bounds' steps (this layer's) turned into
// each other at its fraction (slerp of the directions, lengths blended),
// kept in the sliding planes. Not ok when a bound has stopped or the two
// point nearly opposite ways.
Vec3 LayerBuilder::fan_step(Index c, const std::vector<Vec3>& steps, bool* ok) const {
  *ok = false;
  const FanColumn& f = fan_[c];
  if (column_stop_[f.lo] != ColumnStop::Active || column_stop_[f.hi] != ColumnStop::Active) return {0, 0, 0};
  const double ll = norm(steps[f.lo]), lh = norm(steps[f.hi]);
  if (!(ll > 0 && lh > 0)) return {0, 0, 0};
  const Vec3 dl = scale(steps[f.lo], 1 / ll), dh = scale(steps[f.hi], 1 / lh);
  const double angle = std::acos(std::clamp(dot(dl, dh), -1.0, 1.0)), s = std::sin(angle);
  if (angle > M_PI / 2 && s < std::sin(5.0 * M_PI / 180.0)) return {0, 0, 0};
  Vec3 d;
  for (int i = 0; i < 3; ++i)
    d[i] = s < 1e-9 ? (1 - f.t) * dl[i] + f.t * dh[i]
                    : (std::sin((1 - f.t) * angle) * dl[i] + std::sin(f.t * angle) * dh[i]) / s;
  Vec3 x = scale(unit(d), (1 - f.t) * ll + f.t * lh);
  if (!project_to_slides(c, x)) return {0, 0, 0};
  *ok = true;
  return x;
}

// In the first layer, the columns of a vertex without fans that ends a
// transition cell (a ridge gap between ends with different fans) go
// before all others, in their order. The other end's cone, inserted first,
// made tets across the cell from its new points to this vertex, and this
// vertex's columns could not see past them (on the flatter saddle bodies
// of bl_saddle.geo, columns stopped in the first layer).
void LayerBuilder::transition_ends_first(std::vector<Index>& order) const {
  if (num_fan_ == 0) return;
  std::vector<char> early(columns_.size(), 0);
  for (const GapCell& g : gaps_) {
    if (g.ends == 0) continue;
    for (Index c : g.cols) {
      if (fan_siblings(c) > 0) continue;
      early[c] = 1;
      for (Index u : siblings_[col_sibling_[c]]) early[u] = 1;
    }
  }
  std::stable_partition(order.begin(), order.end(), [&](Index c) { return early[c] != 0; });
}

// Above the first layer, the tets of a cell between ends with different
// fans (add_gap_cells) may tile the strip between the two wedge paths as
// hexahedra (a quad step) and prisms (a triangle step): each transition
// element whose tets do is replaced by those elements.
void LayerBuilder::split_transition_elements() {
  std::vector<LayerElement> parts;
  const std::size_t n = elements_.size();
  for (std::size_t k = 0; k < n; ++k) {
    const LayerElement& e = elements_[k];
    if (e.base != ElementBase::Edge || !e.is_tet || e.layer < 1 || gaps_[e.gap].ends == 0) continue;
    if (!split_transition(e, parts)) continue;
    elements_[k] = parts[0];
    elements_.insert(elements_.end(), parts.begin() + 1, parts.end());
  }
}

// The strip decomposition of transition element e that its tets fill, as
// elements (false when none does). Every path from the wedge paths' first
// columns to their last, stepping along one path (a prism) or both (a
// hexahedron), is tried; the tets must split among its cells, each filled
// and with no inverted corner.
bool LayerBuilder::split_transition(const LayerElement& e, std::vector<LayerElement>& parts) const {
  const GapCell& g = gaps_[e.gap];
  const int na = g.ends, nb = static_cast<int>(g.cols.size()) - g.ends;
  if (na > 4 || nb > 4) return false;
  std::vector<Index> bottom(g.cols.size()), top(g.cols.size());
  for (std::size_t i = 0; i < g.cols.size(); ++i) {
    const auto& col = columns_[g.cols[i]];
    if (static_cast<int>(col.size()) <= e.layer + 1) return false;
    bottom[i] = col[e.layer];
    top[i] = col[e.layer + 1];
  }
  for (Index t : e.gap_tets)
    if (!m_.tet_alive(t)) return false;
  auto a = [&](int i) { return i; };                                // column i of path a
  auto b = [&](int j) { return static_cast<int>(g.cols.size()) - 1 - j; };  // column j of path b
  // One cell of the strip as an element, with the tets inside its vertex set.
  auto cell = [&](std::initializer_list<int> ids, LayerElement& out) {
    out = LayerElement{};
    out.base = ElementBase::Edge;
    out.gap = e.gap;
    out.layer = e.layer;
    out.complete = true;
    const int nv = static_cast<int>(ids.size());
    out.type = nv == 3 ? HybridType::Prism : HybridType::Hex;
    int k = 0;
    for (int id : ids) out.verts[k] = bottom[id], out.verts[k + nv] = top[id], ++k;
    orient_positive(m_, out.type, out.verts);
    const Index* vb = out.verts.data();
    const Index* ve = vb + 2 * nv;
    for (Index t : e.gap_tets)
      if (std::all_of(m_.tet(t), m_.tet(t) + 4, [&](Index x) { return std::find(vb, ve, x) != ve; }))
        out.gap_tets.push_back(t);
    if (static_cast<int>(out.gap_tets.size()) != hybrid_num_parts(out.type)) return false;
    std::copy(out.gap_tets.begin(), out.gap_tets.end(), out.tets.begin());
    return tets_fill(m_, out.gap_tets, out.type, out.verts.data()) &&
           hybrid_scaled_jacobian(m_, out.type, out.verts.data()) > 0;
  };
  std::vector<LayerElement> path;
  // Depth first over the steps from (i, j): both paths, path a, path b.
  std::function<bool(int, int)> walk = [&](int i, int j) {
    if (i == na - 1 && j == nb - 1) {
      std::size_t used = 0;
      for (const LayerElement& p : path) used += p.gap_tets.size();
      return used == e.gap_tets.size();
    }
    LayerElement next;
    const bool both = i + 1 < na && j + 1 < nb && cell({a(i), a(i + 1), b(j + 1), b(j)}, next);
    if (both) {
      path.push_back(next);
      if (walk(i + 1, j + 1)) return true;
      path.pop_back();
    }
    if (i + 1 < na && cell({a(i), a(i + 1), b(j)}, next)) {
      path.push_back(next);
      if (walk(i + 1, j)) return true;
      path.pop_back();
    }
    if (j + 1 < nb && cell({a(i), b(j + 1), b(j)}, next)) {
      path.push_back(next);
      if (walk(i, j + 1)) return true;
      path.pop_back();
    }
    return false;
  };
  if (!walk(0, 0)) return false;
  parts = path;
  return true;
}

}  // namespace lamina
