// Field transfer between meshes: linear fields exactly, points outside the
// old mesh get the closest boundary point's value, a non-convex old mesh is
// searched past its notch, metrics stay metrics, bad input is refused.
#include "coupling/transfer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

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

// The background metric at a point is the transfer's value there, in any
// order of points (each walk starts from the last one's tet).
TEST(BackgroundMetric, IsTheTransferAtAnyPoint) {
  const Mesh from = generate_box(3), to = generate_box(5, {-0.1, -0.1, -0.1}, {1.1, 1.1, 1.1});
  const AnalyticMetricSpec spec{AnalyticMetric::Linear, 0.01};
  const std::vector<double> field = evaluate_metric(from, spec);
  const std::vector<double> moved = transfer_field(from, field, 6, to, FieldKind::Metric);
  const auto at = background_metric(from, field);
  for (Index k = 0; k < to.num_verts(); ++k) {
    const Index v = (k * 37) % to.num_verts();  // not the transfer's Morton order
    const Metric x = at(to.point(v)), want = metric_at(moved, v);
    for (int i = 0; i < 6; ++i) ASSERT_NEAR(x[i], want[i], 1e-9 * std::abs(want[5])) << "vertex " << v;
  }
}

// Sizes exp(x) / 10: log M is affine, so log-Euclidean interpolation is
// exact inside, and outside the metric is the clamped point's.
TEST(BackgroundMetric, LogAffineSizesAreExactInsideAndClampedOutside) {
  const Mesh from = generate_box(4);
  auto size = [](const Vec3& p) { return std::exp(p[0]) / 10; };
  std::vector<double> field(6 * static_cast<std::size_t>(from.num_verts()));
  for (Index v = 0; v < from.num_verts(); ++v) set_metric(field, v, isotropic_metric(size(from.point(v))));
  const auto at = background_metric(from, field);
  for (const Vec3& p : {Vec3{0.3, 0.7, 0.2}, Vec3{0.91, 0.05, 0.5}, Vec3{1.4, 0.5, 0.5}, Vec3{-0.2, 1.3, 0.5}}) {
    Vec3 q = p;
    for (double& x : q) x = std::clamp(x, 0.0, 1.0);
    const Metric want = isotropic_metric(size(q)), x = at(p);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(x[i], want[i], 1e-9 * want[0]) << p[0] << " " << p[1] << " " << p[2];
  }
}

TEST(BackgroundMetric, BadInputIsRefused) {
  const Mesh box = generate_box(2);
  std::vector<double> field(6 * static_cast<std::size_t>(box.num_verts()));
  for (Index v = 0; v < box.num_verts(); ++v) set_metric(field, v, isotropic_metric(0.1));
  EXPECT_THROW(background_metric(Mesh{}, {}), Error);
  EXPECT_THROW(background_metric(box, std::vector<double>(field.begin(), field.end() - 6)), Error);
  std::vector<double> nan = field;
  nan[6 * 4] = std::nan("");
  try {
    background_metric(box, nan);
    ADD_FAILURE() << "a NaN metric was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 5"), std::string::npos) << e.what();
  }
  // Tets without boundary triangles: a point outside has no location.
  Mesh bare;
  for (Index v = 0; v < box.num_verts(); ++v) bare.add_vertex(box.point(v));
  for (Index t = 0; t < box.num_tet_slots(); ++t) bare.add_tet(box.tet(t)[0], box.tet(t)[1], box.tet(t)[2], box.tet(t)[3]);
  const auto at = background_metric(bare, field);
  EXPECT_NEAR(at({0.5, 0.5, 0.5})[0], 100, 1e-9);
  EXPECT_THROW(at({2, 0.5, 0.5}), Error);
}

}  // namespace
}  // namespace lamina::coupling
