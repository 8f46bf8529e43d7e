// Gradation away from frozen tets: the implied metric and the union it is
// built on, the graded field (coarser only, never finer than the metric,
// the frozen tets' size next to them, the metric itself far off), and the
// adaptation next to coarse frozen tets with and without it.
#include "adapt/gradation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "adapt/metric_adapt.hpp"
#include "base/error.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

double metric_distance(const Metric& a, const Metric& b) {
  double d = 0;
  for (int i = 0; i < 6; ++i) d = std::max(d, std::abs(a[i] - b[i]) / (std::abs(a[i]) + std::abs(b[i]) + 1e-300));
  return d;
}

TEST(Gradation, TheImpliedMetricMakesTheTetUnit) {
  // A regular tet of edge 0.1, stretched 5 times in z.
  const double s = 0.05 / std::sqrt(2.0);
  std::array<Vec3, 4> p{Vec3{s, s, s}, Vec3{s, -s, -s}, Vec3{-s, s, -s}, Vec3{-s, -s, s}};
  for (Vec3& x : p) x[2] *= 5;
  Metric n;
  ASSERT_TRUE(implied_metric(p, &n));
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) EXPECT_NEAR(metric_norm2(n, sub(p[j], p[i])), 1.0, 1e-12);
  EXPECT_NEAR(n[0], 100.0, 1e-9);
  EXPECT_NEAR(n[5], 4.0, 1e-9);
  // A flat tet has none.
  std::array<Vec3, 4> flat{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{1, 1, 0}};
  EXPECT_FALSE(implied_metric(flat, &n));
}

TEST(Gradation, TheUnionTakesTheLargerSizeInEachDirection) {
  const Metric a{1, 0, 4, 0, 0, 9}, b{4, 0, 1, 0, 0, 1};
  const Metric u = metric_union(a, b);
  EXPECT_LT(metric_distance(u, Metric{1, 0, 1, 0, 0, 1}), 1e-12);
  EXPECT_LT(metric_distance(metric_union(a, a), a), 1e-12);
  EXPECT_TRUE(metric_within(a, a));
  EXPECT_TRUE(metric_within(u, a));   // a asks for sizes no larger than the union's
  EXPECT_FALSE(metric_within(a, u));  // the union asks for larger ones than a along y and z
  // Rotated: the union of an anisotropic metric and its rotation by 90 deg
  // about z is isotropic in x-y with the larger size.
  const Metric c = metric_from_sizes({Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}, {0.1, 1, 1});
  const double r = 1 / std::sqrt(2.0);
  const Metric d = metric_from_sizes({Vec3{r, r, 0}, Vec3{-r, r, 0}, Vec3{0, 0, 1}}, {0.1, 1, 1});
  const Metric cd = metric_union(c, d);
  EXPECT_TRUE(metric_within(cd, c));
  EXPECT_TRUE(metric_within(cd, d));
  EXPECT_TRUE(metric_is_spd(cd));
}

// The box's tets touching x <= 1/n frozen.
FrozenSet frozen_slab(const Mesh& m, double x) {
  std::vector<char> t2f(m.num_tet_slots(), 0);
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    for (int i = 0; i < 4; ++i) t2f[t] |= m.point(m.tet(t)[i])[0] <= x + 1e-12;
  return FrozenSet(t2f);
}

TEST(Gradation, SizesGradeFromTheFrozenTetsToTheMetric) {
  const Mesh m = generate_box(8);  // edges 1/8 and more
  const FrozenSet frozen = frozen_slab(m, 0.125);
  const Metric fine = isotropic_metric(0.01);
  std::vector<double> f(6 * static_cast<std::size_t>(m.num_verts()));
  for (Index v = 0; v < m.num_verts(); ++v) set_metric(f, v, fine);
  std::vector<double> g = f;
  const std::vector<char> graded = grade_from_frozen(m, g, frozen, 2.0);
  Index count = 0;
  for (Index v = 0; v < m.num_verts(); ++v) {
    const Metric gv = metric_at(g, v);
    const double x = m.point(v)[0];
    if (!graded[v]) {
      EXPECT_EQ(gv, fine) << "vertex " << v;
      continue;
    }
    ++count;
    EXPECT_TRUE(metric_is_spd(gv));
    EXPECT_TRUE(metric_within(gv, fine)) << "graded finer than the metric at vertex " << v;
    EXPECT_FALSE(metric_within(fine, gv)) << "vertex " << v << " graded but not coarser";
    // Largest graded size: at most the frozen tets' (the longest box edge,
    // sqrt(3)/8), and at x the size can be at most sqrt(3)/8 - (1 - 1/2) x'
    // with x' the distance from the frozen slab, give or take the implied
    // metric's anisotropy: bounded by the mesh size times 2 here.
    const double h = 1 / std::sqrt(std::min({gv[0], gv[2], gv[5]}));
    EXPECT_LE(h, std::sqrt(3.0) / 8 + 1e-9) << "vertex " << v;
    if (x > 0.125 + 1e-12) {
      EXPECT_LE(h, 2 * (std::sqrt(3.0) / 8 - 0.5 * (x - 0.125)) + 1e-9) << "vertex " << v;
    }
  }
  EXPECT_GT(count, 0);
  // The slab's vertices are all graded; the far side of the box is not.
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (m.point(v)[0] <= 0.125 + 1e-12) {
      EXPECT_TRUE(graded[v]) << "frozen vertex " << v;
    }
    if (m.point(v)[0] >= 0.75 - 1e-12) {
      EXPECT_FALSE(graded[v]) << "far vertex " << v;
    }
  }
  EXPECT_THROW(grade_from_frozen(m, g, frozen, 1.0), Error);
}

TEST(Gradation, AMetricCoarserThanTheFrozenTetsIsLeftAlone) {
  const Mesh m = generate_box(4);
  const FrozenSet frozen = frozen_slab(m, 0.25);
  std::vector<double> f(6 * static_cast<std::size_t>(m.num_verts()));
  for (Index v = 0; v < m.num_verts(); ++v) set_metric(f, v, isotropic_metric(1.0));
  const std::vector<double> before = f;
  const std::vector<char> graded = grade_from_frozen(m, f, frozen, 2.0);
  for (char c : graded) EXPECT_EQ(c, 0);
  EXPECT_EQ(f, before);
}

// Adapting to a fine metric with a coarse slab frozen at one end of a long
// box: without gradation the tets next to the slab degrade (needles along
// its long edges); with it the worst tet is better, the far end is adapted
// all the same, and the returned field is the true metric.
TEST(Gradation, AdaptingNextToCoarseFrozenTetsKeepsTheQuality) {
  const Metric fine = isotropic_metric(0.1);
  for (int graded = 0; graded < 2; ++graded) {
    Mesh m = generate_box(9, 3, 3, {0, 0, 0}, {3, 1, 1});
    const FrozenSet frozen = frozen_slab(m, 1.0 / 3);
    MetricAdaptOptions o;
    o.metric_function = [&](const Vec3&) { return fine; };
    o.frozen = &frozen;
    o.compact = false;
    o.frozen_gradation = graded ? 2.0 : 0.0;
    std::vector<double> f(6 * static_cast<std::size_t>(m.num_verts()));
    for (Index v = 0; v < m.num_verts(); ++v) set_metric(f, v, fine);
    const MetricAdaptReport r = adapt_to_metric(m, f, o);
    const ValidityReport v = check_mesh(m);
    ASSERT_TRUE(v.ok()) << v.summary();
    EXPECT_EQ(graded ? r.graded > 0 : r.graded == 0, true);
    for (Index k = 0; k < m.num_verts(); ++k) {
      if (m.vert_alive(k)) {
        ASSERT_EQ(metric_at(f, k), fine) << "vertex " << k;
      }
    }
    // The worst free tet (the frozen ones are as they were), and the edges
    // in range beyond x = 2.
    double worst = INFINITY;
    for (Index t = 0; t < m.num_tet_slots(); ++t) {
      if (!m.tet_alive(t) || frozen.contains(t)) continue;
      const Index* q = m.tet(t);
      worst = std::min(worst, metric_mean_ratio({m.point(q[0]), m.point(q[1]), m.point(q[2]), m.point(q[3])},
                                                {&fine, &fine, &fine, &fine}));
    }
    Index far = 0, in = 0;
    for (const auto& e : tet_edges(m)) {
      if (m.point(e[0])[0] < 2 || m.point(e[1])[0] < 2) continue;
      const double l = metric_edge_length(fine, fine, sub(m.point(e[1]), m.point(e[0])));
      ++far;
      in += l >= 1 / std::sqrt(2.0) && l <= std::sqrt(2.0);
    }
    const double far_in_range = static_cast<double>(in) / static_cast<double>(far);
    std::cout << (graded ? "graded" : "not graded") << ": " << r.after.verts << " vertices, worst free tet " << worst
              << ", " << r.graded << " vertices graded, " << 100 * far_in_range << " % in range beyond x = 2\n";
    EXPECT_GT(far_in_range, 0.85);
    if (graded) {
      EXPECT_GT(worst, 0.2);
    } else {
      EXPECT_LT(worst, 0.1);  // what the gradation is for: if this passes, the test no longer shows it
    }
  }
}

TEST(Gradation, ItNeedsTheMetricFunction) {
  Mesh m = generate_box(2);
  const FrozenSet frozen = frozen_slab(m, 0.5);
  MetricAdaptOptions o;
  o.frozen = &frozen;
  o.frozen_gradation = 2.0;
  std::vector<double> f(6 * static_cast<std::size_t>(m.num_verts()));
  for (Index v = 0; v < m.num_verts(); ++v) set_metric(f, v, isotropic_metric(0.2));
  EXPECT_THROW(adapt_to_metric(m, f, o), Error);
  o.frozen_gradation = 1.0;
  o.metric_function = [](const Vec3&) { return isotropic_metric(0.2); };
  EXPECT_THROW(adapt_to_metric(m, f, o), Error);
}

}  // namespace
}  // namespace lamina
