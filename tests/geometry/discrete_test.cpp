#include "geometry/discrete.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "base/error.hpp"
#include "geom_test_util.hpp"
#include "geometry/closest.hpp"
#include "mesh/generate.hpp"

namespace lamina::geom {
namespace {

const Mesh& sphere() {
  static const Mesh m = test::gmsh_surface("geom_sphere.geo", "-setnumber h 0.1", "geom_sphere.msh");
  return m;
}

// Largest gap between the unit sphere and the flat triangles (whose
// vertices are on it): 1 - min over triangles of the distance from the centre.
double chordal_error(const Mesh& m) {
  double eps = 0;
  for (Index k = 0; k < m.num_tris(); ++k) {
    double x[9], bary[3];
    for (int j = 0; j < 3; ++j)
      for (int d = 0; d < 3; ++d) x[3 * j + d] = m.vert2coords[3 * m.tri2verts[3 * k + j] + d];
    eps = std::max(eps, 1 - norm(closest_on_triangle({0, 0, 0}, x, bary)));
  }
  return eps;
}

TEST(Discrete, SphereVerticesProjectExactly) {
  const Mesh& m = sphere();
  ASSERT_GT(m.num_tris(), 500);
  DiscreteGeometry g(m);
  ASSERT_EQ(g.surfaces(), std::vector<Index>{1});
  EXPECT_EQ(g.num_triangles(1), m.num_tris());
  for (Index k = 0; k < m.num_tris(); ++k)
    for (int j = 0; j < 3; ++j) {
      Vec3 v = m.point(m.tri2verts[3 * k + j]);
      Projection pr = g.project_surface(1, v);
      ASSERT_TRUE(pr.ok);
      ASSERT_EQ(pr.distance, 0.0);
      ASSERT_EQ(pr.point, v);
    }
}

TEST(Discrete, SphereOffSurfaceWithinChordalErrorAndEqualsBruteForce) {
  const Mesh& m = sphere();
  DiscreteGeometry g(m);
  const double eps = chordal_error(m);
  EXPECT_LT(eps, 0.01);
  std::mt19937 gen(7);
  std::normal_distribution<double> nd;
  std::uniform_real_distribution<double> rad(0.7, 1.3);
  for (int i = 0; i < 300; ++i) {
    Vec3 p = scale(unit({nd(gen), nd(gen), nd(gen)}), rad(gen));
    Projection pr = g.project_surface(1, p);
    ASSERT_TRUE(pr.ok);
    EXPECT_NEAR(pr.distance, std::fabs(norm(p) - 1), eps + 1e-15);
    EXPECT_NEAR(dist(p, pr.point), pr.distance, 1e-15);
    double brute = 1e300;
    for (Index k = 0; k < m.num_tris(); ++k) {
      double x[9], bary[3];
      for (int j = 0; j < 3; ++j)
        for (int d = 0; d < 3; ++d) x[3 * j + d] = m.vert2coords[3 * m.tri2verts[3 * k + j] + d];
      brute = std::min(brute, dist(p, closest_on_triangle(p, x, bary)));
    }
    EXPECT_EQ(pr.distance, brute);
    // A guess (nearby on-surface point) or a wrong guess gives the same answer.
    Projection near = g.project_surface(1, scale(p, 1.01));
    Vec3 wrong = scale(p, 0.999);
    EXPECT_EQ(g.project_surface(1, p, &near.point).distance, pr.distance);
    EXPECT_EQ(g.project_surface(1, p, &wrong).distance, pr.distance);
  }
}

TEST(Discrete, SphereNormals) {
  const Mesh& m = sphere();
  DiscreteGeometry facet(m);
  DiscreteOptions o;
  o.normals = NormalMode::Smooth;
  DiscreteGeometry smooth(m, o);
  Vec3 p0 = {0.3, 0.2, 0.9};
  const double sign = dot(facet.project_surface(1, p0).direction, p0) > 0 ? 1.0 : -1.0;
  double worst_facet = 1, worst_smooth = 1;
  for (Index v = 0; v < m.num_verts(); v += 7) {
    Vec3 x = m.point(v);
    Vec3 p = scale(x, 1.05);
    Projection f = facet.project_surface(1, p), s = smooth.project_surface(1, x);
    ASSERT_TRUE(f.ok && s.ok);
    EXPECT_NEAR(norm(f.direction), 1, 1e-14);
    worst_facet = std::min(worst_facet, sign * dot(f.direction, unit(f.point)));
    worst_smooth = std::min(worst_smooth, sign * dot(s.direction, x));
  }
  EXPECT_GT(worst_facet, 0.98);
  EXPECT_GT(worst_smooth, 0.999);  // vertex normals are close to radial
}

TEST(Discrete, BoxRidges) {
  Mesh m = generate_box(3);
  DiscreteGeometry g(m);
  EXPECT_EQ(g.surfaces(), (std::vector<Index>{1, 2, 3, 4, 5, 6}));
  ASSERT_EQ(g.ridges().size(), 12u);
  EXPECT_EQ(g.curves().size(), 12u);
  EXPECT_EQ(g.curves().front(), 1);  // no feature edges: fresh tags from 1
  EXPECT_EQ(g.ridge_curve(1, 2), kInvalid);  // opposite faces
  const Index c13 = g.ridge_curve(3, 1);
  ASSERT_NE(c13, kInvalid);
  EXPECT_EQ(c13, g.ridge_curve(1, 3));
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int i = 0; i < 200; ++i) {
    Vec3 p{u(gen), u(gen), u(gen)};
    Projection pr = g.project_curve(c13, p);  // the edge x = 0, y = 0
    ASSERT_TRUE(pr.ok);
    EXPECT_EQ(pr.point[0], 0.0);
    EXPECT_EQ(pr.point[1], 0.0);
    EXPECT_NEAR(pr.point[2], std::clamp(p[2], 0.0, 1.0), 1e-15);
    EXPECT_NEAR(std::fabs(pr.direction[2]), 1, 1e-15);
    Projection x1 = g.project_surface(1, p);  // face x = 0, outward -x
    EXPECT_NEAR(x1.point[0], 0, 1e-15);
    EXPECT_NEAR(x1.direction[0], -1, 1e-15);
  }
  // Ridge between xmax (2) and zmax (6): the edge x = 1, z = 1.
  Projection e26 = g.project_curve(g.ridge_curve(2, 6), {3, 0.25, 4});
  EXPECT_NEAR(dist(e26.point, {1, 0.25, 1}), 0, 1e-15);
}

TEST(Discrete, RidgeReusesFeatureCurve) {
  Mesh m = generate_box(2);
  // Feature edges on the x = 0, y = 0 edge, curve tag 50.
  for (Index v = 0; v < m.num_verts(); ++v)
    for (Index w = 0; w < m.num_verts(); ++w) {
      Vec3 a = m.point(v), b = m.point(w);
      if (a[0] == 0 && a[1] == 0 && b[0] == 0 && b[1] == 0 && std::fabs(b[2] - a[2] - 0.5) < 1e-12) m.add_edge(v, w, 50);
    }
  ASSERT_EQ(m.num_edges(), 2);
  DiscreteGeometry g(m);
  EXPECT_EQ(g.ridge_curve(1, 3), 50);
  EXPECT_EQ(g.curves().size(), 12u);
  std::vector<Index> fresh;
  for (const auto& kv : g.ridges())
    if (kv.second != 50) fresh.push_back(kv.second);
  std::sort(fresh.begin(), fresh.end());
  ASSERT_EQ(fresh.size(), 11u);
  EXPECT_EQ(fresh.front(), 51);
  EXPECT_EQ(fresh.back(), 61);
  EXPECT_FALSE(g.project_curve(99, {0, 0, 0}).ok);
  EXPECT_FALSE(g.project_surface(99, {0, 0, 0}).ok);
}

TEST(Discrete, BadMeshIsAnError) {
  Mesh m = generate_box(1);
  m.tri2verts[0] = m.num_verts() + 3;
  EXPECT_THROW(DiscreteGeometry g(m), Error);
}

}  // namespace
}  // namespace lamina::geom
