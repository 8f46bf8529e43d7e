// Ridge points from two surfaces (alternating projections) and the check
// that a curve's point is on a given ridge.
#include "geometry/ridge.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/analytic.hpp"

namespace lamina::geom {
namespace {

// A cylinder r = 0.5 about z (tag 1), the planes z = 0 (2) and y = 0 (3);
// the circle where 1 meets 2 (curve 10), the line x = 0.5, y = 0 where 1
// meets 3 (11) and the line y = 0, z = 0 where 2 meets 3 (12).
AnalyticGeometry model() {
  AnalyticGeometry g;
  g.add_cylinder(1, {0, 0, 0}, {0, 0, 1}, 0.5);
  g.add_plane(2, {0, 0, 0}, {0, 0, -1});
  g.add_plane(3, {0, 0, 0}, {0, -1, 0});
  g.add_circle(10, {0, 0, 0}, {0, 0, 1}, 0.5);
  g.add_line(11, {0.5, 0, 0}, {0, 0, 1});
  g.add_line(12, {0, 0, 0}, {1, 0, 0});
  return g;
}

TEST(Ridge, AlternatingProjectionsReachWhereTwoSurfacesMeet) {
  const AnalyticGeometry g = model();
  const Projection p = project_to_ridge(g, 1, 2, {0.3, 0.35, 0.02});
  ASSERT_TRUE(p.ok);
  EXPECT_NEAR(std::hypot(p.point[0], p.point[1]), 0.5, 1e-12);
  EXPECT_NEAR(p.point[2], 0, 1e-12);
  // Same direction from the axis as the start.
  EXPECT_NEAR(std::atan2(p.point[1], p.point[0]), std::atan2(0.35, 0.3), 1e-9);
  EXPECT_FALSE(project_to_ridge(g, 1, 7, {0.3, 0.35, 0.02}).ok);  // no surface 7
}

TEST(Ridge, OnlyTheRidgesOwnCurvePasses) {
  const AnalyticGeometry g = model();
  const Vec3 near_arc{0.3, 0.38, 0.01};
  EXPECT_TRUE(curve_point_on_ridge(g, 1, 2, g.project_curve(10, near_arc), near_arc));
  // Line 12 is on plane 2 but not on the cylinder, away from where it
  // crosses it.
  EXPECT_FALSE(curve_point_on_ridge(g, 1, 2, g.project_curve(12, near_arc), near_arc));
  // At (0.5, 0, 0) the three ridges meet: line 11 gives that point, on both
  // surfaces, but runs along z, across neither normal.
  const Vec3 below{0.5, 0.01, 0};
  const Projection end = g.project_curve(11, below);
  ASSERT_TRUE(end.ok);
  EXPECT_NEAR(end.point[2], 0, 1e-15);
  EXPECT_FALSE(curve_point_on_ridge(g, 1, 2, end, below));
  EXPECT_TRUE(curve_point_on_ridge(g, 1, 3, end, below));
}

}  // namespace
}  // namespace lamina::geom
