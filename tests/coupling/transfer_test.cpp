// Field transfer between meshes: linear fields exactly, points outside the
// old mesh get the closest boundary point's value, a non-convex old mesh is
// searched past its notch, metrics stay metrics, bad input is refused.
#include "coupling/transfer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "adapt/analytic_metric.hpp"
#include "adapt/metric.hpp"
#include "base/error.hpp"
#include "mesh/generate.hpp"

namespace lamina::coupling {
namespace {

double affine(const Vec3& p) { return 2 * p[0] - p[1] + 3 * p[2] + 1; }

std::vector<double> sample(const Mesh& m) {
  std::vector<double> f(m.num_verts());
  for (Index v = 0; v < m.num_verts(); ++v) f[v] = affine(m.point(v));
  return f;
}

// An L: generate_box(n) without the cubes of x > 0.5 and y > 0.5.
Mesh l_shape(int n) {
  const Mesh box = generate_box(n);
  Mesh m;
  for (Index v = 0; v < box.num_verts(); ++v) m.add_vertex(box.point(v));
  for (Index t = 0; t < box.num_tet_slots(); ++t) {
    const Index* v = box.tet(t);
    Vec3 c{0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int d = 0; d < 3; ++d) c[d] += box.point(v[i])[d] / 4;
    if (c[0] > 0.5 && c[1] > 0.5) continue;
    m.add_tet(v[0], v[1], v[2], v[3], 1);
  }
  m.build_adjacency();
  close_boundary(m, [](const Vec3&) { return Index{1}; });
  m.compact();
  return m;
}

TEST(Transfer, AnAffineFieldArrivesExactly) {
  const Mesh from = generate_box(3), to = generate_box(5);
  TransferReport r;
  const std::vector<double> f = transfer_field(from, sample(from), 1, to, FieldKind::Values, &r);
  EXPECT_EQ(r.inside, to.num_verts());
  EXPECT_EQ(r.outside, 0);
  for (Index v = 0; v < to.num_verts(); ++v) ASSERT_NEAR(f[v], affine(to.point(v)), 1e-12) << "vertex " << v;
  // Several components at once: each its own.
  std::vector<double> two(2 * from.num_verts());
  for (Index v = 0; v < from.num_verts(); ++v) two[2 * v] = affine(from.point(v)), two[2 * v + 1] = -1;
  const std::vector<double> g = transfer_field(from, two, 2, to);
  for (Index v = 0; v < to.num_verts(); ++v) {
    ASSERT_NEAR(g[2 * v], affine(to.point(v)), 1e-12);
    ASSERT_NEAR(g[2 * v + 1], -1, 1e-12);
  }
}

TEST(Transfer, PointsOutsideGetTheClosestBoundaryPointsValue) {
  // A box 10 % larger on each side: its outer vertices are outside the old
  // one, whose closest point to them is the point clamped into [0, 1]^3.
  const Mesh from = generate_box(3), to = generate_box(4, {-0.1, -0.1, -0.1}, {1.1, 1.1, 1.1});
  TransferReport r;
  const std::vector<double> f = transfer_field(from, sample(from), 1, to, FieldKind::Values, &r);
  EXPECT_GT(r.outside, 0);
  EXPECT_GT(r.inside, 0);
  EXPECT_EQ(r.inside + r.outside, to.num_verts());
  EXPECT_NEAR(r.max_outside, 0.1 * std::sqrt(3.0), 1e-12);
  for (Index v = 0; v < to.num_verts(); ++v) {
    Vec3 q = to.point(v);
    for (double& x : q) x = std::clamp(x, 0.0, 1.0);
    ASSERT_NEAR(f[v], affine(q), 1e-12) << "vertex " << v;
  }
}

TEST(Transfer, ANonConvexSourceIsSearchedPastItsNotch) {
  // Walks between the L's arms leave it through the notch; every vertex of
  // the finer L is inside the coarse one all the same.
  const Mesh from = l_shape(2), to = l_shape(8);
  TransferReport r;
  const std::vector<double> f = transfer_field(from, sample(from), 1, to, FieldKind::Values, &r);
  EXPECT_EQ(r.inside, to.num_verts()) << r.summary();
  for (Index v = 0; v < to.num_verts(); ++v) ASSERT_NEAR(f[v], affine(to.point(v)), 1e-12);
}

TEST(Transfer, MetricsStayMetrics) {
  const Mesh from = generate_box(3), to = generate_box(5);
  const AnalyticMetricSpec spec{AnalyticMetric::Linear, 0.01};
  const std::vector<double> f = transfer_field(from, evaluate_metric(from, spec), 6, to, FieldKind::Metric);
  for (Index v = 0; v < to.num_verts(); ++v) {
    const Metric x = metric_at(f, v);
    ASSERT_TRUE(metric_is_spd(x));
    // Vertices of the old mesh keep their metric.
    const Vec3 p = to.point(v);
    if (std::abs(p[0] * 3 - std::round(p[0] * 3)) < 1e-12 && std::abs(p[1] * 3 - std::round(p[1] * 3)) < 1e-12 &&
        std::abs(p[2] * 3 - std::round(p[2] * 3)) < 1e-12) {
      const Metric want = spec.at(p);
      for (int k = 0; k < 6; ++k) ASSERT_NEAR(x[k], want[k], 1e-9 * want[5]);
    }
  }
}

TEST(Transfer, BadInputIsRefused) {
  const Mesh from = generate_box(2), to = generate_box(3);
  EXPECT_THROW(transfer_field(from, std::vector<double>(5, 0.0), 1, to), Error);
  EXPECT_THROW(transfer_field(from, sample(from), 0, to), Error);
  EXPECT_THROW(transfer_field(from, sample(from), 1, to, FieldKind::Metric), Error);
  EXPECT_THROW(transfer_field(Mesh{}, {}, 1, to), Error);
}

}  // namespace
}  // namespace lamina::coupling
