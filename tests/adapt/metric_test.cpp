// Metrics: lengths and mean ratios in a metric (UGAWG's definitions), SPD
// checks, log-Euclidean interpolation, field validation and the UGAWG
// analytic metrics.
#include "adapt/metric.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "adapt/analytic_metric.hpp"
#include "base/error.hpp"
#include "mesh/generate.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

// The regular tet of unit edges.
std::array<Vec3, 4> regular_tet(double edge) {
  const double s = edge;
  return {Vec3{0, 0, 0}, Vec3{s, 0, 0}, Vec3{s / 2, s * std::sqrt(3.0) / 2, 0},
          Vec3{s / 2, s * std::sqrt(3.0) / 6, s * std::sqrt(2.0 / 3.0)}};
}

TEST(Metric, LengthsAreEuclideanOverTheSize) {
  const Metric unit = isotropic_metric(1), half = isotropic_metric(0.5);
  const Vec3 v{3, 4, 0};
  EXPECT_DOUBLE_EQ(metric_edge_length(unit, unit, v), 5);
  EXPECT_DOUBLE_EQ(metric_edge_length(half, half, v), 10);
  // Anisotropic, rotated axes: along each axis the length is |v| / h.
  const double c = std::cos(0.3), s = std::sin(0.3);
  const std::array<Vec3, 3> axes{Vec3{c, s, 0}, Vec3{-s, c, 0}, Vec3{0, 0, 1}};
  const Metric m = metric_from_sizes(axes, {0.01, 0.1, 2});
  EXPECT_NEAR(metric_edge_length(m, m, scale(axes[0], 0.5)), 50, 1e-9);
  EXPECT_NEAR(metric_edge_length(m, m, scale(axes[1], 0.5)), 5, 1e-9);
  EXPECT_NEAR(metric_edge_length(m, m, scale(axes[2], 0.5)), 0.25, 1e-12);
}

TEST(Metric, EndpointMetricsCombineAsOmegaH) {
  // la = 1, lb = 2: (la - lb) / log(la / lb) = 1 / log 2; close ones: the mean.
  const Vec3 v{1, 0, 0};
  EXPECT_NEAR(metric_edge_length(isotropic_metric(1), isotropic_metric(0.5), v), 1 / std::log(2.0), 1e-14);
  const double l = metric_edge_length(isotropic_metric(1), isotropic_metric(1 / 1.0005), v);
  EXPECT_NEAR(l, 1.00025, 1e-12);
}

TEST(Metric, MeanRatioIsOneForTheUnitRegularTetInItsMetric) {
  const Metric unit = isotropic_metric(1), tenth = isotropic_metric(0.1);
  auto p = regular_tet(1);
  EXPECT_NEAR(metric_mean_ratio(p, {&unit, &unit, &unit, &unit}), 1, 1e-12);
  // Any size: the tet of edge 0.1 in the metric of size 0.1.
  auto q = regular_tet(0.1);
  EXPECT_NEAR(metric_mean_ratio(q, {&tenth, &tenth, &tenth, &tenth}), 1, 1e-12);
  // Stretched along z 100 times, in the metric of size 100 along z: regular.
  const Metric tall = metric_from_sizes({Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}}, {1, 1, 100});
  for (auto& x : p) x[2] *= 100;
  EXPECT_NEAR(metric_mean_ratio(p, {&tall, &tall, &tall, &tall}), 1, 1e-12);
  EXPECT_LT(metric_mean_ratio(p, {&unit, &unit, &unit, &unit}), 0.1);
  // Inverted: negative; the largest-determinant metric is the one used.
  std::swap(q[0], q[1]);
  EXPECT_NEAR(metric_mean_ratio(q, {&tenth, &tenth, &tenth, &tenth}), -1, 1e-12);
  std::swap(q[0], q[1]);
  EXPECT_NEAR(metric_mean_ratio(q, {&unit, &tenth, &unit, &unit}), 1, 1e-12);
}

// The unit regular tet holds one unit tet of its metric; halving the size
// makes 8, either way round, and orientation does not matter. A size that
// varies across the tet is averaged over 11 points: a metric that is fine
// only at one corner counts 1/11 of that corner's share.
TEST(Metric, TetCountIsTheVolumeInTheMetric) {
  auto p = regular_tet(1);
  auto unit = [](const Vec3&) { return isotropic_metric(1); };
  auto half = [](const Vec3&) { return isotropic_metric(0.5); };
  EXPECT_NEAR(metric_tet_count(p, unit), 1, 1e-12);
  EXPECT_NEAR(metric_tet_count(p, half), 8, 1e-12);
  EXPECT_NEAR(metric_tet_count(regular_tet(2), unit), 8, 1e-12);
  std::swap(p[0], p[1]);
  EXPECT_NEAR(metric_tet_count(p, half), 8, 1e-12);
  const Vec3 corner = p[2];
  auto fine_at_corner = [corner](const Vec3& x) { return isotropic_metric(x == corner ? 0.1 : 1.0); };
  EXPECT_NEAR(metric_tet_count(p, fine_at_corner), (10 + 1000) / 11.0, 1e-9);
}

TEST(Metric, SpdCheckRejectsWhatIsNotAMetric) {
  EXPECT_TRUE(metric_is_spd(isotropic_metric(0.3)));
  EXPECT_FALSE(metric_is_spd({1, 0, -1, 0, 0, 1}));     // diag(1, -1, 1)
  EXPECT_FALSE(metric_is_spd({1, 2, 1, 0, 0, 1}));      // indefinite 2x2 block
  EXPECT_FALSE(metric_is_spd({0, 0, 0, 0, 0, 0}));
  EXPECT_FALSE(metric_is_spd({1, 0, 1, 0, 0, std::numeric_limits<double>::quiet_NaN()}));
  EXPECT_FALSE(metric_is_spd({1, 0, 1, 0, 0, std::numeric_limits<double>::infinity()}));
}

TEST(Metric, LogEuclideanInterpolationIsTheGeometricMeanOfSizes) {
  const Metric a = isotropic_metric(1), b = isotropic_metric(0.25);
  const Metric* ms[2] = {&a, &b};
  const double w[2] = {0.5, 0.5};
  const Metric mid = interpolate_metric(ms, w, 2);
  const Metric want = isotropic_metric(0.5);  // sqrt(1 * 0.25)
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(mid[k], want[k], 1e-12 * std::abs(want[0]));
  // The same metric interpolates to itself, rotated axes included.
  const double c = std::cos(1.1), s = std::sin(1.1);
  const Metric r = metric_from_sizes({Vec3{c, s, 0}, Vec3{-s, c, 0}, Vec3{0, 0, 1}}, {0.01, 0.2, 1});
  const Metric* rs[3] = {&r, &r, &r};
  const double w3[3] = {0.2, 0.3, 0.5};
  const Metric same = interpolate_metric(rs, w3, 3);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(same[k], r[k], 1e-8 * std::abs(r[0]));
  EXPECT_TRUE(metric_is_spd(same));
}

TEST(Metric, FieldCheckNamesTheSourceAndTheVertex) {
  const Mesh m = generate_box(1);
  std::vector<double> f = evaluate_metric(m, {AnalyticMetric::Uniform, 0.1});
  EXPECT_NO_THROW(check_metric_field(m, f, "m.solb"));
  f[6 * 2 + 5] = -1;  // vertex 3 (1-based)
  try {
    check_metric_field(m, f, "m.solb");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("m.solb: vertex 3:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not symmetric positive definite"), std::string::npos) << e.what();
  }
  f.resize(f.size() - 6);
  EXPECT_THROW(check_metric_field(m, f, "m.solb"), Error);
}

TEST(Metric, UgawgAnalyticMetrics) {
  AnalyticMetricSpec lin{AnalyticMetric::Linear, 0.001};
  const Metric at_mid = lin.at({0.3, 0.7, 0.5}), at_wall = lin.at({0.3, 0.7, 0});
  EXPECT_NEAR(at_mid[5], 1e6, 1e-6);     // h_z = h0
  EXPECT_NEAR(at_wall[5], 1e2, 1e-9);    // h_z = 0.1
  EXPECT_NEAR(at_mid[0], 1e2, 1e-9);
  EXPECT_DOUBLE_EQ(at_mid[1], 0);
  // polar-1 at r = 0.5 on the y axis: the radial size h0 is along y.
  AnalyticMetricSpec p1{AnalyticMetric::Polar1, 0.001};
  const Metric on_y = p1.at({0, 0.5, 0.2});
  EXPECT_NEAR(on_y[2], 1e6, 1e-3);
  EXPECT_NEAR(on_y[0], 1e2, 1e-6);
  // polar-2: the tangential size is 0.025 at r = 0.5, 0.1 from r = 0.6.
  AnalyticMetricSpec p2{AnalyticMetric::Polar2, 0.001};
  EXPECT_NEAR(p2.at({0, 0.5, 0})[0], 1 / (0.025 * 0.025), 1e-6);
  EXPECT_NEAR(p2.at({0, 0.65, 0})[0], 1e2, 1e-9);
  AnalyticMetric k;
  EXPECT_TRUE(parse_analytic_metric("polar-2", &k));
  EXPECT_EQ(k, AnalyticMetric::Polar2);
  EXPECT_FALSE(parse_analytic_metric("polar", &k));
}

}  // namespace
}  // namespace lamina
