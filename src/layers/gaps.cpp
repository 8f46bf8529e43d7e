// Layers in gaps: where two parts of the wall face each other (a channel, a
// slot, a wing over a flap) closer than their two layer stacks, each
// column's stack is fitted into LayerOptions::gap_fraction of its gap
// (twice that of its distance to another boundary that faces it, which
// grows no stack: a symmetry plane over a half channel) before the first
// layer: the first height stays, the column's growth is
// lowered until its N layers fit (all N layers, thinner). Where even N
// first heights do not fit, the growth is 1 and the column stops at the
// fitted thickness (ColumnStop::GapLimit); so does a column whose growth
// is 1 or less. The fitted thicknesses are
// graded along the wall (at most kGapSlope of thickness per unit of wall
// distance) so the layer tops do not step between gap and open wall.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

#include "geometry/bvh.hpp"
#include "geometry/closest.hpp"
#include "layers/layers.hpp"
#include "mesh/vec3.hpp"

namespace lamina {

namespace {

constexpr double kGapSlope = 0.15;

// Total thickness of n layers from h0 at growth r.
double stack_thickness(double h0, double r, int n) {
  return std::abs(r - 1) < 1e-12 ? n * h0 : h0 * (std::pow(r, n) - 1) / (r - 1);
}

// The growth in [1, r] whose n layers from h0 are `thickness` thick
// (thickness in (n h0, stack_thickness(h0, r, n))).
double growth_for(double h0, double r, int n, double thickness) {
  double lo = 1, hi = r;
  for (int it = 0; it < 100 && hi - lo > 1e-14 * r; ++it) {
    const double mid = 0.5 * (lo + hi);
    (stack_thickness(h0, mid, n) > thickness ? hi : lo) = mid;
  }
  return lo;
}

}  // namespace

// Per column: the distance from its wall vertex to the nearest point of
// the boundary triangles `tris` that faces it (walls_face), searched up to
// `radius` (infinity beyond).
std::vector<double> LayerBuilder::facing_gaps(const std::vector<Index>& tris, double radius) const {
  const Index nf = static_cast<Index>(tris.size());
  const Index nc = static_cast<Index>(columns_.size());
  std::vector<double> gap(nc, std::numeric_limits<double>::infinity());
  if (nf == 0) return gap;
  std::vector<geom::Box> boxes(nf);
  std::vector<Vec3> fnormal(nf);
  for (Index f = 0; f < nf; ++f) {
    const Index* t = m_.tri(tris[f]);
    const Vec3 corners[3] = {m_.point(t[0]), m_.point(t[1]), m_.point(t[2])};
    boxes[f] = geom::box_of(corners, 3);
    const Vec3& a = corners[0];
    fnormal[f] = unit(cross(sub(corners[2], a), sub(corners[1], a)));  // into the domain
  }
  geom::Bvh bvh;
  bvh.build(boxes);
  for (Index c = 0; c < nc; ++c) {
    const Index w = columns_[c][0];
    const Vec3 p = m_.point(w), n = column_wall_normal(c);
    double best2 = radius * radius;
    // A box can hold a facing point only if it is nearer than the best so
    // far and some of it lies within 60 deg of n (walls_face).
    auto keep = [&](const double* lo, const double* hi) {
      double d2 = 0, ahead = 0;
      for (int k = 0; k < 3; ++k) {
        const double e = p[k] < lo[k] ? lo[k] - p[k] : (p[k] > hi[k] ? p[k] - hi[k] : 0.0);
        d2 += e * e;
        ahead += std::max(n[k] * (lo[k] - p[k]), n[k] * (hi[k] - p[k]));
      }
      return d2 < best2 && ahead > 0 && ahead * ahead > kWallsFacingCone * kWallsFacingCone * d2;
    };
    bvh.visit_if(keep, [&](Index slot) {
      const Index f = bvh.order()[slot];
      if (dot(n, fnormal[f]) >= kWallsFacingCos) return;
      const Index* t = m_.tri(tris[f]);
      if (t[0] == w || t[1] == w || t[2] == w) return;
      double x[9], bary[3];
      for (int i = 0; i < 3; ++i)
        for (int d = 0; d < 3; ++d) x[3 * i + d] = m_.point(t[i])[d];
      const Vec3 q = geom::closest_on_triangle(p, x, bary);
      const double d2 = dot(sub(q, p), sub(q, p));
      if (d2 < best2 && walls_face(p, n, q, fnormal[f])) best2 = d2;
    });
    if (best2 < radius * radius) gap[c] = std::sqrt(best2);
  }
  return gap;
}

// Sets col_growth_ and col_cap_ (see the file comment); nothing when
// gap_fraction is 0 or no wall faces another within reach.
void LayerBuilder::fit_gaps() {
  const Index nc = static_cast<Index>(columns_.size());
  col_growth_.assign(nc, opt_.growth);
  col_cap_.assign(nc, std::numeric_limits<double>::infinity());
  if (!(opt_.gap_fraction > 0) || nc == 0) return;
  const double h0 = opt_.first_height, full = requested_thickness();
  const double reach = full / opt_.gap_fraction;
  // Facing walls grow their own stacks: each side gets gap_fraction of the
  // gap. Any other boundary facing the wall (a symmetry plane over a half
  // channel, a far field too near) gets none: the stack may fill twice
  // that fraction of the distance, leaving the same band as between two.
  std::vector<Index> others;
  for (Index k = 0; k < m_.num_tris(); ++k)
    if (std::find(opt_.wall_tags.begin(), opt_.wall_tags.end(), m_.tri2tag[k]) == opt_.wall_tags.end())
      others.push_back(k);
  std::vector<double> gap = facing_gaps(wall_tris_, reach);
  const std::vector<double> to_other = facing_gaps(others, reach / 2);
  for (Index c = 0; c < nc; ++c) gap[c] = std::min(gap[c], 2 * to_other[c]);
  // Graded caps: Dijkstra from the raw caps over the wall's edges.
  std::vector<double> cap(nc);
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (Index c = 0; c < nc; ++c) {
    cap[c] = opt_.gap_fraction * gap[c];
    if (std::isfinite(cap[c])) queue.push({cap[c], c});
  }
  if (queue.empty()) return;
  while (!queue.empty()) {
    const auto [t, c] = queue.top();
    queue.pop();
    if (t > cap[c]) continue;
    const Vec3 wc = m_.point(columns_[c][0]);
    for (Index k = wall2faces_start_[c]; k < wall2faces_start_[c + 1]; ++k)
      for (Index u : face2cols_[wall2faces_[k]]) {
        const double tu = t + kGapSlope * dist(wc, m_.point(columns_[u][0]));
        if (tu < cap[u]) {
          cap[u] = tu;
          queue.push({tu, u});
        }
      }
  }
  // The sub-columns of a wall vertex (multi-normals) take their lowest.
  if (col_sibling_.size() == static_cast<std::size_t>(nc)) {
    for (Index c = 0; c < nc; ++c) cap[col_sibling_[c]] = std::min(cap[col_sibling_[c]], cap[c]);
    for (Index c = 0; c < nc; ++c) cap[c] = cap[col_sibling_[c]];
  }
  for (Index c = 0; c < nc; ++c) {
    if (!(cap[c] < full)) continue;
    col_cap_[c] = cap[c];
    // A growth of 1 or less (layers as thin or thinner away from the wall)
    // is kept: the column stops at the cap.
    if (opt_.growth > 1)
      col_growth_[c] = cap[c] > opt_.layers * h0 ? growth_for(h0, opt_.growth, opt_.layers, cap[c]) : 1.0;
  }
}

double LayerBuilder::requested_thickness() const {
  return std::min(stack_thickness(opt_.first_height, opt_.growth, opt_.layers), opt_.max_thickness);
}

// Height of layer k of column c, and the thickness of its layers below k.
double LayerBuilder::column_height(Index c, int k) const {
  return col_growth_.empty() ? layer_height(k) : opt_.first_height * std::pow(col_growth_[c], k);
}

double LayerBuilder::column_below(Index c, int k) const {
  return stack_thickness(opt_.first_height, col_growth_.empty() ? opt_.growth : col_growth_[c], k);
}

}  // namespace lamina
