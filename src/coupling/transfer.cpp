#include "coupling/transfer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <sstream>

#include "adapt/metric.hpp"
#include "base/error.hpp"
#include "geometry/bvh.hpp"
#include "geometry/closest.hpp"
#include "mesh/predicates.hpp"
#include "mesh/vec3.hpp"
#include "operators/reinsert.hpp"

namespace lamina::coupling {
namespace {

// 21 bits per axis, interleaved, of p in the box [lo, lo + size].
std::uint64_t morton(const Vec3& p, const Vec3& lo, double size) {
  std::uint64_t key = 0;
  std::uint64_t q[3];
  for (int k = 0; k < 3; ++k) {
    const double u = size > 0 ? (p[k] - lo[k]) / size : 0;
    q[k] = static_cast<std::uint64_t>(std::clamp(u, 0.0, 1.0) * 2097151.0);
  }
  for (int b = 20; b >= 0; --b)
    for (int k = 0; k < 3; ++k) key = (key << 1) | ((q[k] >> b) & 1u);
  return key;
}

// Barycentric weights of p in tet t (they sum to 1; all >= 0 inside).
std::array<double, 4> barycentric(const Mesh& m, Index t, const Vec3& p) {
  const Index* v = m.tet(t);
  Vec3 x[4];
  for (int i = 0; i < 4; ++i) x[i] = m.point(v[i]);
  const double whole = orient3d_value(x[0], x[1], x[2], x[3]);
  std::array<double, 4> w{};
  for (int i = 0; i < 4; ++i) {
    Vec3 y[4] = {x[0], x[1], x[2], x[3]};
    y[i] = p;
    w[i] = orient3d_value(y[0], y[1], y[2], y[3]) / whole;
  }
  return w;
}

// The source's boundary triangles for closest-point queries.
class Boundary {
 public:
  explicit Boundary(const Mesh& m) : m_(m) {
    std::vector<geom::Box> boxes;
    for (Index k = 0; k < m.num_tris(); ++k) {
      Vec3 p[3];
      for (int i = 0; i < 3; ++i) p[i] = m.point(m.tri(k)[i]);
      boxes.push_back(geom::box_of(p, 3));
    }
    if (!boxes.empty()) bvh_.build(boxes);
  }
  // The closest boundary triangle, its closest point's weights and distance.
  Index closest(const Vec3& p, double bary[3], double* distance) const {
    double best2 = INFINITY;
    Index best = kInvalid;
    bvh_.closest(p, best2, [&](Index slot) {
      const Index k = bvh_.order()[slot];
      double x[9], b[3];
      for (int i = 0; i < 3; ++i)
        for (int d = 0; d < 3; ++d) x[3 * i + d] = m_.point(m_.tri(k)[i])[d];
      const Vec3 q = geom::closest_on_triangle(p, x, b);
      const double d2 = (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]);
      if (d2 < best2) {
        best2 = d2;
        best = k;
        std::copy(b, b + 3, bary);
      }
    });
    *distance = std::sqrt(best2);
    return best;
  }
  // p is on the inner side of triangle k (outward oriented) at the point of
  // weights bary.
  bool behind(Index k, const Vec3& p, const double bary[3]) const {
    const Index* t = m_.tri(k);
    const Vec3 a = m_.point(t[0]), b = m_.point(t[1]), c = m_.point(t[2]);
    Vec3 q{0, 0, 0};
    for (int d = 0; d < 3; ++d) q[d] = bary[0] * a[d] + bary[1] * b[d] + bary[2] * c[d];
    const Vec3 n = cross(sub(b, a), sub(c, a));
    return dot(sub(p, q), n) < 0;
  }

 private:
  const Mesh& m_;
  geom::Bvh bvh_;
};

// sum_i w[i] * values[vert[i]], per component (a metric: log-Euclidean).
void combine(const std::vector<double>& values, int components, FieldKind kind, const Index* vert,
             const double* w, int n, double* out) {
  if (kind == FieldKind::Metric) {
    Metric ms[4];
    const Metric* mp[4];
    for (int i = 0; i < n; ++i) ms[i] = metric_at(values, vert[i]), mp[i] = &ms[i];
    const Metric r = interpolate_metric(mp, w, n);
    std::copy(r.begin(), r.end(), out);
    return;
  }
  for (int c = 0; c < components; ++c) {
    double s = 0;
    for (int i = 0; i < n; ++i) s += w[i] * values[static_cast<std::size_t>(vert[i]) * components + c];
    out[c] = s;
  }
}

// Where a point lies in a source mesh: the 4 vertices and barycentric
// weights of its tet (n = 4), or outside, the 3 of its closest boundary
// triangle and the closest point's weights (n = 3, distance to it); n = 0
// when neither is found. Each walk starts from the last tet found.
struct Location {
  std::array<Index, 4> verts{kInvalid, kInvalid, kInvalid, kInvalid};
  std::array<double, 4> weights{0, 0, 0, 0};
  int n = 0;
  double distance = 0;
};

class Locator {
 public:
  explicit Locator(const Mesh& source) : m_(source), boundary_(source) {}
  Location locate(const Vec3& p) {
    Location at;
    Index t = locate_point(m_, p, seed_, false);
    double bary[3], distance = 0;
    Index tri = kInvalid;
    if (t == kInvalid) {
      tri = boundary_.closest(p, bary, &distance);
      if (tri != kInvalid && link_is_tet(m_.tri2face[tri])) t = locate_point(m_, p, link_tet(m_.tri2face[tri]), false);
      // Behind the closest triangle (inward of its outward normal): inside
      // after all, where both walks left the domain; the exact scan finds it.
      if (t == kInvalid && tri != kInvalid && boundary_.behind(tri, p, bary)) t = locate_point(m_, p, kInvalid, true);
    }
    if (t != kInvalid) {
      const std::array<double, 4> b = barycentric(m_, t, p);
      std::copy_n(m_.tet(t), 4, at.verts.begin());
      at.weights = b;
      at.n = 4;
      seed_ = t;
    } else if (tri != kInvalid) {
      std::copy_n(m_.tri(tri), 3, at.verts.begin());
      std::copy_n(bary, 3, at.weights.begin());
      at.n = 3;
      at.distance = distance;
    }
    return at;
  }

 private:
  const Mesh& m_;
  Boundary boundary_;
  Index seed_ = kInvalid;
};

void check_field(const std::vector<double>& values, int components, Index source_verts, FieldKind kind) {
  if (components < 1 || (kind == FieldKind::Metric && components != 6))
    throw_error("transfer: ", components, " components per vertex (a metric has 6)");
  if (values.size() != static_cast<std::size_t>(source_verts) * components)
    throw_error("transfer: the field has ", values.size(), " values, the source mesh ", source_verts,
                " vertices of ", components);
}

}  // namespace

TransferMap map_vertices(const Mesh& source, const Mesh& target) {
  const auto start = std::chrono::steady_clock::now();
  if (source.num_live_tets() == 0) throw_error("transfer: the source mesh has no tet");
  TransferMap map;
  map.vert2source.assign(4 * static_cast<std::size_t>(target.num_verts()), kInvalid);
  map.vert2weight.assign(4 * static_cast<std::size_t>(target.num_verts()), 0.0);
  TransferReport& r = map.report;
  // Target vertices in Morton order.
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  std::vector<Index> order;
  for (Index v = 0; v < target.num_verts(); ++v) {
    if (!target.vert_alive(v)) continue;
    order.push_back(v);
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], target.point(v)[k]), hi[k] = std::max(hi[k], target.point(v)[k]);
  }
  const double size = order.empty() ? 0 : std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  std::vector<std::uint64_t> key(target.num_verts(), 0);
  for (Index v : order) key[v] = morton(target.point(v), lo, size);
  std::sort(order.begin(), order.end(), [&](Index a, Index b) { return key[a] < key[b]; });
  Locator locator(source);
  for (Index v : order) {
    const Location at = locator.locate(target.point(v));
    if (at.n == 0) throw_error("transfer: target vertex ", v + 1, " could not be located in the source mesh");
    std::copy_n(at.verts.begin(), 4, map.vert2source.begin() + 4 * static_cast<std::ptrdiff_t>(v));
    std::copy_n(at.weights.begin(), 4, map.vert2weight.begin() + 4 * static_cast<std::ptrdiff_t>(v));
    if (at.n == 4) {
      ++r.inside;
    } else {
      ++r.outside;
      r.max_outside = std::max(r.max_outside, at.distance);
    }
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return map;
}

std::function<Metric(const Vec3&)> background_metric(Mesh background, std::vector<double> vert2metric) {
  if (background.num_live_tets() == 0) throw_error("background metric: the mesh has no tet");
  check_metric_field(background, vert2metric, "background metric");
  background.build_adjacency();
  // The locator refers to the mesh: both live in one shared block, which
  // the copies of the function share (with the walk's seed).
  struct State {
    Mesh mesh;
    std::vector<double> metric;
    std::unique_ptr<Locator> locator;
  };
  auto state = std::make_shared<State>();
  state->mesh = std::move(background);
  state->metric = std::move(vert2metric);
  state->locator = std::make_unique<Locator>(state->mesh);
  return [state](const Vec3& p) {
    const Location at = state->locator->locate(p);
    if (at.n == 0) throw_error("background metric: the point (", p[0], ", ", p[1], ", ", p[2], ") could not be located");
    Metric out;
    combine(state->metric, 6, FieldKind::Metric, at.verts.data(), at.weights.data(), at.n, out.data());
    return out;
  };
}

std::vector<double> apply_transfer(const TransferMap& map, const std::vector<double>& values, int components,
                                   Index source_verts, FieldKind kind) {
  check_field(values, components, source_verts, kind);
  const std::size_t n = map.vert2source.size() / 4;
  std::vector<double> out(n * components, 0.0);
  for (std::size_t v = 0; v < n; ++v) {
    const Index* src = map.vert2source.data() + 4 * v;
    if (src[0] == kInvalid) continue;  // a dead target slot
    combine(values, components, kind, src, map.vert2weight.data() + 4 * v, src[3] == kInvalid ? 3 : 4,
            out.data() + v * components);
  }
  return out;
}

std::vector<double> transfer_field(const Mesh& source, const std::vector<double>& values, int components,
                                   const Mesh& target, FieldKind kind, TransferReport* report) {
  check_field(values, components, source.num_verts(), kind);  // before the work of locating
  const TransferMap map = map_vertices(source, target);
  std::vector<double> out = apply_transfer(map, values, components, source.num_verts(), kind);
  if (report) *report = map.report;
  return out;
}

std::string TransferReport::summary() const {
  std::ostringstream os;
  os << "transfer: " << inside << " vertices inside the old mesh, " << outside
     << " outside it (the closest boundary point's value, at most " << max_outside << " away), " << seconds << " s";
  return os.str();
}

}  // namespace lamina::coupling
