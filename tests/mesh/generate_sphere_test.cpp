// The built-in sphere-in-box case: valid, exact orientations, the wall on
// the sphere, volume converging, tags and orientation of the boundary.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "base/error.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/predicates.hpp"

namespace lamina {
namespace {

constexpr double kPi = 3.14159265358979323846;

double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

Mesh sphere(int n, double radius = 0.5, double half_width = 2.0) {
  SphereCaseOptions o;
  o.n = n;
  o.radius = radius;
  o.half_width = half_width;
  return generate_sphere_in_box(o);
}

double volume(const Mesh& m) {
  double v = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t) v += tet_volume(m, t);
  return v;
}

double exact_volume(double radius, double half_width) {
  return std::pow(2 * half_width, 3) - 4.0 / 3.0 * kPi * std::pow(radius, 3);
}

// Outward normal (unnormalised) and centroid of triangle k.
void tri_geometry(const Mesh& m, Index k, Vec3& normal, Vec3& centroid) {
  const Vec3 a = m.point(m.tri(k)[0]), b = m.point(m.tri(k)[1]), c = m.point(m.tri(k)[2]);
  const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  normal = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  for (int d = 0; d < 3; ++d) centroid[d] = (a[d] + b[d] + c[d]) / 3;
}

TEST(GenerateSphere, ValidForSeveralResolutions) {
  for (int n : {4, 8, 12, 16}) {
    const Mesh m = sphere(n);
    const ValidityReport report = check_mesh(m);
    EXPECT_TRUE(report.ok()) << "n = " << n << ": " << report.summary();
    EXPECT_GT(m.num_live_tets(), 0);
  }
}

TEST(GenerateSphere, AllTetsPositiveExactlyFrom4To64) {
  for (int n : {4, 5, 7, 16, 33, 64}) {
    const Mesh m = sphere(n);
    Index nonpositive = 0;
    for (Index t = 0; t < m.num_tet_slots(); ++t) {
      const Index* v = m.tet(t);
      if (orient3d_sign(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])) <= 0) ++nonpositive;
    }
    EXPECT_EQ(nonpositive, 0) << "n = " << n;
  }
}

TEST(GenerateSphere, LargeRadiusRatioStaysPositiveOrIsRefused) {
  for (double radius : {0.8, 1.0, 1.2}) {
    const Mesh m = sphere(20, radius, 2.0);
    EXPECT_TRUE(check_mesh(m).ok()) << "radius " << radius;
  }
  EXPECT_THROW(sphere(12, 1.6, 2.0), Error);
}

TEST(GenerateSphere, SphereVerticesOnTheSphere) {
  const double radius = 0.7;
  const Mesh m = sphere(12, radius, 2.5);
  std::int64_t checked = 0;
  for (Index k = 0; k < m.num_tris(); ++k) {
    if (m.tri2tag[k] != 7) continue;
    for (int i = 0; i < 3; ++i) {
      const double r = norm(m.point(m.tri(k)[i]));
      EXPECT_NEAR(r, radius, 1e-14 * radius);
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(GenerateSphere, BoundaryTagsNamesAndOrientation) {
  const double half_width = 2.0;
  const Mesh m = sphere(8, 0.5, half_width);
  std::map<Index, int> tag_count;
  for (Index k = 0; k < m.num_tris(); ++k) {
    const Index tag = m.tri2tag[k];
    ++tag_count[tag];
    Vec3 normal, c;
    tri_geometry(m, k, normal, c);
    if (tag == 7) {
      // Outward of the domain: toward the sphere centre.
      EXPECT_LT(normal[0] * c[0] + normal[1] * c[1] + normal[2] * c[2], 0) << "triangle " << k;
      continue;
    }
    ASSERT_GE(tag, 1);
    ASSERT_LE(tag, 6);
    const int axis = (tag - 1) / 2;
    const double side = tag % 2 == 1 ? -1.0 : 1.0;
    EXPECT_EQ(c[axis], side * half_width) << "triangle " << k << " tag " << tag;
    EXPECT_GT(side * normal[axis], 0) << "triangle " << k << " tag " << tag;
  }
  EXPECT_EQ(tag_count.size(), 7u);
  for (int tag = 1; tag <= 6; ++tag) EXPECT_EQ(tag_count[tag], tag_count[1]);
  EXPECT_EQ(m.surface_names.at(1), "xmin");
  EXPECT_EQ(m.surface_names.at(6), "zmax");
  EXPECT_EQ(m.surface_names.at(7), "sphere");
  EXPECT_EQ(m.region_names.at(1), "volume");
  for (Index t = 0; t < m.num_tet_slots(); ++t) ASSERT_EQ(m.tet2tag[t], 1);
}

TEST(GenerateSphere, VolumeConvergesToBoxMinusBall) {
  const double exact = exact_volume(0.5, 2.0);
  const double err8 = std::abs(volume(sphere(8)) - exact) / exact;
  const double err16 = std::abs(volume(sphere(16)) - exact) / exact;
  const double err32 = std::abs(volume(sphere(32)) - exact) / exact;
  EXPECT_LT(err8, 1e-2);
  EXPECT_LT(err16, err8);
  EXPECT_LT(err32, err16);
  // The polyhedral ball is inscribed: the domain is slightly larger.
  EXPECT_GT(volume(sphere(16)), exact);
}

TEST(GenerateSphere, BadOptionsThrow) {
  EXPECT_THROW(sphere(0), Error);
  EXPECT_THROW(sphere(8, -1.0, 2.0), Error);
  EXPECT_THROW(sphere(8, 0.5, 0.4), Error);
  EXPECT_THROW(sphere(8, std::nan(""), 2.0), Error);
  EXPECT_THROW(sphere(8, 0.5, INFINITY), Error);
}

}  // namespace
}  // namespace lamina
