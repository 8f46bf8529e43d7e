#include "geometry/analytic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "base/error.hpp"

namespace lamina::geom {
namespace {

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

struct Rng {
  std::mt19937 gen{12345};
  std::uniform_real_distribution<double> u{-3.0, 3.0};
  Vec3 point() { return {u(gen), u(gen), u(gen)}; }
};

TEST(Analytic, PlaneClosedForm) {
  AnalyticGeometry g;
  const Vec3 a{0.5, -1, 2};
  const Vec3 n{1 / std::sqrt(3.0), 1 / std::sqrt(3.0), -1 / std::sqrt(3.0)};
  g.add_plane(4, a, {2, 2, -2});  // not unit: normalised
  Rng rng;
  for (int i = 0; i < 1000; ++i) {
    Vec3 p = rng.point();
    Projection pr = g.project_surface(4, p);
    ASSERT_TRUE(pr.ok);
    EXPECT_NEAR(dot(sub(pr.point, a), n), 0, 1e-13);
    EXPECT_NEAR(pr.distance, std::fabs(dot(sub(p, a), n)), 1e-13);
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(pr.direction[d], n[d], 1e-15);
    // p - q is along the normal.
    Vec3 r = sub(p, pr.point);
    double along = dot(r, n);
    EXPECT_NEAR(norm(sub(r, {along * n[0], along * n[1], along * n[2]})), 0, 1e-13);
  }
  EXPECT_FALSE(g.project_surface(5, {0, 0, 0}).ok);
}

TEST(Analytic, SphereClosedFormAndMinimality) {
  AnalyticGeometry g;
  const Vec3 c{1, 2, 3};
  const double r = 0.75;
  g.add_sphere(1, c, r);
  g.add_sphere(2, c, r, /*outward=*/false);
  Rng rng;
  std::uniform_real_distribution<double> ang(0, 2 * M_PI), z(-1, 1);
  for (int i = 0; i < 1000; ++i) {
    Vec3 p = rng.point();
    Projection pr = g.project_surface(1, p), in = g.project_surface(2, p);
    ASSERT_TRUE(pr.ok && in.ok);
    EXPECT_NEAR(norm(sub(pr.point, c)), r, 1e-14);
    EXPECT_NEAR(pr.distance, std::fabs(norm(sub(p, c)) - r), 1e-13);
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(pr.direction[d], (pr.point[d] - c[d]) / r, 1e-13);
      EXPECT_NEAR(in.direction[d], -pr.direction[d], 1e-15);
    }
    // No sampled sphere point is closer.
    double zz = z(rng.gen), t = ang(rng.gen), s = std::sqrt(1 - zz * zz);
    Vec3 q{c[0] + r * s * std::cos(t), c[1] + r * s * std::sin(t), c[2] + r * zz};
    EXPECT_LE(pr.distance, norm(sub(p, q)) + 1e-13);
  }
}

TEST(Analytic, CylinderClosedForm) {
  AnalyticGeometry g;
  const Vec3 a{0, 1, 0}, axis{0, 0, 1};
  const double r = 2;
  g.add_cylinder(3, a, {0, 0, 5}, r);
  Rng rng;
  for (int i = 0; i < 1000; ++i) {
    Vec3 p = rng.point();
    Projection pr = g.project_surface(3, p);
    ASSERT_TRUE(pr.ok);
    double rho = std::hypot(p[0] - a[0], p[1] - a[1]);
    EXPECT_NEAR(pr.distance, std::fabs(rho - r), 1e-13);
    EXPECT_NEAR(std::hypot(pr.point[0] - a[0], pr.point[1] - a[1]), r, 1e-13);
    EXPECT_NEAR(pr.point[2], p[2], 1e-14);  // the move is perpendicular to the axis
    EXPECT_NEAR(dot(pr.direction, axis), 0, 1e-14);
    EXPECT_NEAR(pr.direction[0], (pr.point[0] - a[0]) / r, 1e-13);
    EXPECT_NEAR(pr.direction[1], (pr.point[1] - a[1]) / r, 1e-13);
  }
}

TEST(Analytic, LineAndCircleClosedForm) {
  AnalyticGeometry g;
  const Vec3 a{1, 1, 1};
  g.add_line(10, a, {1, 0, 0});
  g.add_circle(11, {0, 0, 0}, {0, 0, 2}, 1.5);
  Rng rng;
  for (int i = 0; i < 1000; ++i) {
    Vec3 p = rng.point();
    Projection l = g.project_curve(10, p);
    ASSERT_TRUE(l.ok);
    EXPECT_NEAR(l.distance, std::hypot(p[1] - 1, p[2] - 1), 1e-13);
    EXPECT_DOUBLE_EQ(l.point[0], p[0]);
    EXPECT_DOUBLE_EQ(l.direction[0], 1.0);
    Projection c = g.project_curve(11, p);
    ASSERT_TRUE(c.ok);
    double rho = std::hypot(p[0], p[1]);
    EXPECT_NEAR(c.distance, std::hypot(rho - 1.5, p[2]), 1e-13);
    EXPECT_NEAR(std::hypot(c.point[0], c.point[1]), 1.5, 1e-13);
    EXPECT_NEAR(c.point[2], 0, 1e-15);
    EXPECT_NEAR(norm(c.direction), 1, 1e-14);
    EXPECT_NEAR(dot(c.direction, c.point), 0, 1e-13);  // tangent
    EXPECT_NEAR(c.direction[2], 0, 1e-15);
  }
  EXPECT_FALSE(g.project_surface(10, a).ok);  // a curve tag is not a surface
  EXPECT_TRUE(g.has_curve(11));
  EXPECT_EQ(g.curves(), (std::vector<Index>{10, 11}));
}

TEST(Analytic, DegenerateInputsFailWithoutNaN) {
  AnalyticGeometry g;
  g.add_sphere(1, {0, 0, 0}, 1);
  g.add_cylinder(2, {0, 0, 0}, {0, 1, 0}, 1);
  g.add_circle(3, {0, 0, 0}, {0, 0, 1}, 1);
  for (auto pr : {g.project_surface(1, {0, 0, 0}), g.project_surface(2, {0, 7, 0}), g.project_curve(3, {0, 0, 4})}) {
    EXPECT_FALSE(pr.ok);
    for (double x : pr.point) EXPECT_FALSE(std::isnan(x));
    for (double x : pr.direction) EXPECT_FALSE(std::isnan(x));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(g.project_surface(1, {nan, 0, 0}).ok);
  EXPECT_THROW(g.add_sphere(4, {0, 0, 0}, 0), Error);
  EXPECT_THROW(g.add_plane(5, {0, 0, 0}, {0, 0, 0}), Error);
  EXPECT_THROW(g.add_line(6, {0, 0, 0}, {nan, 0, 0}), Error);
  EXPECT_THROW(g.add_cylinder(7, {0, 0, 0}, {0, 0, 1}, -1), Error);
  EXPECT_EQ(g.surfaces(), (std::vector<Index>{1, 2}));
}

TEST(Analytic, TheSphereCaseLiesOnItsModel) {
  const SphereCaseOptions c{0.5, 2.0, 8};
  const Mesh m = generate_sphere_in_box(c);
  const DistanceReport d = distance_report(m, sphere_in_box_model(c));
  EXPECT_LT(d.max, 1e-12);
  EXPECT_EQ(d.unprojected, 0);
  EXPECT_EQ(d.max_by_tag.size(), 7u);
}

}  // namespace
}  // namespace lamina::geom
