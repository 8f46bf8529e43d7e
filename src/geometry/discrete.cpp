// Discrete backend: closest points on the initial surface mesh.
#include "geometry/discrete.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "base/error.hpp"
#include "geometry/closest.hpp"
#include "geometry/vec.hpp"

namespace lamina::geom {
namespace {

std::uint64_t edge_key(Index a, Index b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}
Index key_first(std::uint64_t k) { return static_cast<Index>(k >> 32); }
Index key_second(std::uint64_t k) { return static_cast<Index>(k & 0xffffffffu); }

}  // namespace

DiscreteGeometry::DiscreteGeometry(const Mesh& m, const DiscreteOptions& options) : options_(options) {
  for (Index v : m.tri2verts)
    if (v < 0 || v >= m.num_verts())
      throw_error("DiscreteGeometry: a boundary triangle has vertex ", v, " out of range [0, ", m.num_verts(), ")");
  for (Index v : m.edge2verts)
    if (v < 0 || v >= m.num_verts())
      throw_error("DiscreteGeometry: a feature edge has vertex ", v, " out of range [0, ", m.num_verts(), ")");
  build_surfaces(m);
  build_curves(m, options.detect_ridges);
}

void DiscreteGeometry::build_surfaces(const Mesh& m) {
  std::map<Index, std::vector<Index>> tag2tris;
  for (Index k = 0; k < m.num_tris(); ++k) tag2tris[m.tri2tag[k]].push_back(k);
  std::vector<Index> global2local(m.num_verts(), kInvalid);
  Box all{};
  bool first = true;
  for (const auto& [tag, tris] : tag2tris) {
    Surface& s = surfaces_[tag];
    std::vector<Box> boxes(tris.size());
    std::vector<Index> used;
    for (std::size_t i = 0; i < tris.size(); ++i) {
      Vec3 pts[3];
      for (int j = 0; j < 3; ++j) pts[j] = m.point(m.tri2verts[3 * tris[i] + j]);
      boxes[i] = box_of(pts, 3);
      for (int k = 0; k < 3; ++k) {
        all.lo[k] = first ? boxes[i].lo[k] : std::min(all.lo[k], boxes[i].lo[k]);
        all.hi[k] = first ? boxes[i].hi[k] : std::max(all.hi[k], boxes[i].hi[k]);
      }
      first = false;
    }
    s.bvh.build(boxes);
    const Index n = static_cast<Index>(tris.size());
    s.slot2coords.resize(9 * n);
    s.slot2tri.resize(n);
    s.slot2normal.resize(n);
    s.slot2verts.resize(3 * n);
    for (Index slot = 0; slot < n; ++slot) {
      Index k = tris[s.bvh.order()[slot]];
      s.slot2tri[slot] = k;
      Vec3 pts[3];
      for (int j = 0; j < 3; ++j) {
        Index v = m.tri2verts[3 * k + j];
        pts[j] = m.point(v);
        for (int d = 0; d < 3; ++d) s.slot2coords[9 * slot + 3 * j + d] = pts[j][d];
        if (global2local[v] == kInvalid) {
          global2local[v] = static_cast<Index>(s.vert2normal.size());
          s.vert2normal.push_back({0, 0, 0});
          used.push_back(v);
        }
        s.slot2verts[3 * slot + j] = global2local[v];
      }
      Vec3 n2 = cross(sub(pts[1], pts[0]), sub(pts[2], pts[0]));  // |n2| = 2 area
      s.slot2normal[slot] = unit(n2);
      for (int j = 0; j < 3; ++j) {
        Vec3& vn = s.vert2normal[s.slot2verts[3 * slot + j]];
        vn = add(vn, n2);
      }
    }
    for (Vec3& vn : s.vert2normal) vn = unit(vn);
    for (Index v : used) global2local[v] = kInvalid;
  }
  if (!first) tolerance_ = 1e-12 * std::max(dist(all.lo, all.hi), 1e-300);
}

void DiscreteGeometry::build_curve(Curve& c, const std::vector<Vec3>& ends) {
  const Index n = static_cast<Index>(ends.size() / 2);
  std::vector<Box> boxes(n);
  for (Index i = 0; i < n; ++i) boxes[i] = box_of(&ends[2 * i], 2);
  c.bvh.build(boxes);
  c.slot2coords.resize(6 * n);
  for (Index slot = 0; slot < n; ++slot) {
    Index i = c.bvh.order()[slot];
    for (int j = 0; j < 2; ++j)
      for (int d = 0; d < 3; ++d) c.slot2coords[6 * slot + 3 * j + d] = ends[2 * i + j][d];
  }
}

void DiscreteGeometry::build_curves(const Mesh& m, bool detect_ridges) {
  std::map<Index, std::vector<Vec3>> tag2ends;
  std::unordered_map<std::uint64_t, Index> edge2curve;  // feature edge -> its curve tag
  Index next_tag = 1;
  for (Index e = 0; e < m.num_edges(); ++e) {
    Index a = m.edge2verts[2 * e], b = m.edge2verts[2 * e + 1], tag = m.edge2tag[e];
    auto& ends = tag2ends[tag];
    ends.push_back(m.point(a));
    ends.push_back(m.point(b));
    edge2curve.emplace(edge_key(a, b), tag);
    next_tag = std::max(next_tag, tag + 1);
  }
  if (detect_ridges) {
    // Half-edges (edge key, surface tag), sorted so that each edge's tags are adjacent.
    std::vector<std::pair<std::uint64_t, Index>> halves;
    halves.reserve(3 * m.num_tris());
    for (Index k = 0; k < m.num_tris(); ++k)
      for (int j = 0; j < 3; ++j)
        halves.push_back({edge_key(m.tri2verts[3 * k + j], m.tri2verts[3 * k + (j + 1) % 3]), m.tri2tag[k]});
    std::sort(halves.begin(), halves.end());
    halves.erase(std::unique(halves.begin(), halves.end()), halves.end());
    std::map<std::pair<Index, Index>, std::vector<std::uint64_t>> pair2edges;
    for (std::size_t i = 0; i < halves.size();) {
      std::size_t j = i;
      while (j < halves.size() && halves[j].first == halves[i].first) ++j;
      for (std::size_t x = i; x < j; ++x)
        for (std::size_t y = x + 1; y < j; ++y) pair2edges[{halves[x].second, halves[y].second}].push_back(halves[i].first);
      i = j;
    }
    for (const auto& [pair, edges] : pair2edges) {
      auto it = edge2curve.find(edges[0]);
      Index existing = it == edge2curve.end() ? kInvalid : it->second;
      for (std::uint64_t key : edges) {
        auto f = edge2curve.find(key);
        if (f == edge2curve.end() || f->second != existing) existing = kInvalid;
      }
      if (existing != kInvalid) {
        ridges_[pair] = existing;
        continue;
      }
      Index tag = next_tag++;
      ridges_[pair] = tag;
      auto& ends = tag2ends[tag];
      for (std::uint64_t key : edges) {
        ends.push_back(m.point(key_first(key)));
        ends.push_back(m.point(key_second(key)));
      }
    }
  }
  for (const auto& [tag, ends] : tag2ends) build_curve(curves_[tag], ends);
}

bool DiscreteGeometry::has_surface(Index tag) const { return surfaces_.count(tag) > 0; }
bool DiscreteGeometry::has_curve(Index tag) const { return curves_.count(tag) > 0; }

std::vector<Index> DiscreteGeometry::surfaces() const {
  std::vector<Index> out;
  for (const auto& kv : surfaces_) out.push_back(kv.first);
  return out;
}

std::vector<Index> DiscreteGeometry::curves() const {
  std::vector<Index> out;
  for (const auto& kv : curves_) out.push_back(kv.first);
  return out;
}

Index DiscreteGeometry::ridge_curve(Index a, Index b) const {
  auto it = ridges_.find({std::min(a, b), std::max(a, b)});
  return it == ridges_.end() ? kInvalid : it->second;
}

Index DiscreteGeometry::num_triangles(Index tag) const {
  auto it = surfaces_.find(tag);
  return it == surfaces_.end() ? 0 : static_cast<Index>(it->second.slot2tri.size());
}

DiscreteGeometry::Hit DiscreteGeometry::closest_in_surface(const Surface& s, const Vec3& p, const Vec3* guess) const {
  Hit hit;
  auto search = [&](double bound2) {
    hit.d2 = bound2;
    s.bvh.closest(p, hit.d2, [&](Index slot) {
      double bary[3];
      Vec3 q = closest_on_triangle(p, &s.slot2coords[9 * slot], bary);
      Vec3 d = sub(p, q);
      double d2 = dot(d, d);
      if (d2 < hit.d2 || (hit.slot == kInvalid && d2 <= hit.d2)) {
        hit.d2 = d2;
        hit.slot = slot;
        hit.point = q;
        std::copy(bary, bary + 3, hit.bary);
      }
    });
  };
  if (guess && finite(*guess)) {
    // A point on the surface bounds the distance; a guess off the surface
    // may exclude everything, then search again without bound.
    Vec3 d = sub(p, *guess);
    search(dot(d, d) * (1 + 1e-10) + tolerance_ * tolerance_);
    if (hit.slot != kInvalid) return hit;
  }
  search(std::numeric_limits<double>::infinity());
  return hit;
}

Projection DiscreteGeometry::project_surface(Index tag, const Vec3& p, const Vec3* guess) const {
  auto it = surfaces_.find(tag);
  if (it == surfaces_.end() || !finite(p)) return {};
  const Surface& s = it->second;
  Hit hit = closest_in_surface(s, p, guess);
  if (hit.slot == kInvalid) return {};
  Projection out;
  out.ok = true;
  out.point = hit.point;
  out.distance = std::sqrt(hit.d2);
  out.direction = s.slot2normal[hit.slot];
  if (options_.normals == NormalMode::Smooth) {
    Vec3 n{0, 0, 0};
    for (int j = 0; j < 3; ++j) n = add(n, scale(s.vert2normal[s.slot2verts[3 * hit.slot + j]], hit.bary[j]));
    Vec3 u = unit(n);
    if (norm(u) > 0) out.direction = u;
  }
  return out;
}

Index DiscreteGeometry::closest_triangle(Index tag, const Vec3& p) const {
  auto it = surfaces_.find(tag);
  if (it == surfaces_.end() || !finite(p)) return kInvalid;
  Hit hit = closest_in_surface(it->second, p, nullptr);
  return hit.slot == kInvalid ? kInvalid : it->second.slot2tri[hit.slot];
}

Projection DiscreteGeometry::project_curve(Index tag, const Vec3& p, const Vec3* guess) const {
  auto it = curves_.find(tag);
  if (it == curves_.end() || !finite(p)) return {};
  const Curve& c = it->second;
  double best2 = std::numeric_limits<double>::infinity();
  Index best = kInvalid;
  Vec3 q{0, 0, 0};
  c.bvh.closest(p, best2, [&](Index slot) {
    double t;
    Vec3 x = closest_on_segment(p, load(&c.slot2coords[6 * slot]), load(&c.slot2coords[6 * slot + 3]), t);
    Vec3 d = sub(p, x);
    double d2 = dot(d, d);
    if (d2 < best2 || best == kInvalid) {
      best2 = d2;
      best = slot;
      q = x;
    }
  });
  if (best == kInvalid) return {};
  Projection out;
  out.ok = true;
  out.point = q;
  out.distance = std::sqrt(best2);
  out.direction = unit(sub(load(&c.slot2coords[6 * best + 3]), load(&c.slot2coords[6 * best])));
  return out;
}

}  // namespace lamina::geom
