#include "geometry/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/analytic.hpp"
#include "mesh/generate.hpp"

namespace lamina::geom {
namespace {

Index nearest_vertex(const Mesh& m, const Vec3& p) {
  Index best = kInvalid;
  double bd = 1e300;
  for (Index v = 0; v < m.num_verts(); ++v) {
    Vec3 x = m.point(v);
    double d = std::hypot(x[0] - p[0], x[1] - p[1], x[2] - p[2]);
    if (d < bd) bd = d, best = v;
  }
  return best;
}

TEST(DistanceReport, BoxAgainstPlanes) {
  Mesh m = generate_box(4);
  Index moved = nearest_vertex(m, {1, 0.5, 0.5});
  m.set_point(moved, {1.01, 0.5, 0.5});
  AnalyticGeometry g;
  g.add_plane(1, {0, 0, 0}, {-1, 0, 0});
  g.add_plane(2, {1, 0, 0}, {1, 0, 0});
  g.add_plane(3, {0, -0.001, 0}, {0, -1, 0});  // every y = 0 vertex is 0.001 away
  g.add_plane(4, {0, 1, 0}, {0, 1, 0});
  g.add_plane(5, {0, 0, 0}, {0, 0, -1});
  // Tag 6 (z = 1) is missing: its 3 x 3 interior vertices are unprojected.
  DistanceReport r = distance_report(m, g);
  EXPECT_EQ(r.unprojected, 9);
  EXPECT_EQ(r.vertices, 5 * 5 * 5 - 3 * 3 * 3 - 9);
  EXPECT_EQ(r.worst_vertex, moved);
  EXPECT_NEAR(r.max, 0.01, 1e-15);
  EXPECT_NEAR(r.mean, (25 * 0.001 + 0.01) / r.vertices, 1e-15);
  EXPECT_NEAR(r.max_by_tag.at(2), 0.01, 1e-15);
  EXPECT_NEAR(r.max_by_tag.at(3), 0.001, 1e-15);
  EXPECT_NEAR(r.max_by_tag.at(1), 0.0, 1e-15);
  EXPECT_EQ(r.max_by_tag.count(6), 0u);
}

TEST(DistanceReport, EmptyModel) {
  Mesh m = generate_box(2);
  AnalyticGeometry g;
  DistanceReport r = distance_report(m, g);
  EXPECT_EQ(r.vertices, 0);
  EXPECT_EQ(r.unprojected, 3 * 3 * 3 - 1);
  EXPECT_EQ(r.worst_vertex, kInvalid);
  EXPECT_EQ(r.mean, 0.0);
}

}  // namespace
}  // namespace lamina::geom
