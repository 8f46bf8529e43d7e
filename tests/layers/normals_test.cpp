// The most normal normal (layers/normals.hpp): the QP min |x|^2 subject to
// n_i . x >= 1, on known configurations and against an exhaustive reference.
#include "layers/normals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mesh/vec3.hpp"

using namespace lamina;

namespace {

// Reference: the smallest feasible candidate over every active set of one,
// two and three constraints (the definition, without early exits).
bool reference(const std::vector<Vec3>& n, Vec3* out) {
  double best = INFINITY;
  auto consider = [&](const Vec3& x) {
    for (const Vec3& ni : n)
      if (dot(ni, x) < 1 - 1e-10) return;
    if (dot(x, x) < best) best = dot(x, x), *out = x;
  };
  const int c = static_cast<int>(n.size());
  for (int i = 0; i < c; ++i) consider(n[i]);
  for (int i = 0; i < c; ++i)
    for (int j = i + 1; j < c; ++j)
      if (dot(n[i], n[j]) > -1 + 1e-12) consider(scale(add(n[i], n[j]), 1 / (1 + dot(n[i], n[j]))));
  for (int i = 0; i < c; ++i)
    for (int j = i + 1; j < c; ++j)
      for (int k = j + 1; k < c; ++k) {
        const double det = dot(n[i], cross(n[j], n[k]));
        if (std::abs(det) < 1e-12) continue;
        consider(scale(add(add(cross(n[j], n[k]), cross(n[k], n[i])), cross(n[i], n[j])), 1 / det));
      }
  return std::isfinite(best);
}

}  // namespace

TEST(MostNormal, PlaneRidgeAndCorner) {
  const std::vector<Vec3> plane{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  MostNormal p = most_normal(plane.data(), 3);
  ASSERT_TRUE(p.ok);
  EXPECT_EQ(p.x, (Vec3{0, 0, 1}));
  const std::vector<Vec3> ridge{{1, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, 1}};
  MostNormal r = most_normal(ridge.data(), 4);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.x[0], 1, 1e-15);
  EXPECT_NEAR(r.x[1], 0, 1e-15);
  EXPECT_NEAR(r.x[2], 1, 1e-15);  // every face plane offset by exactly one unit
  EXPECT_NEAR(r.visibility, std::sqrt(0.5), 1e-15);
  const std::vector<Vec3> corner{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  MostNormal c = most_normal(corner.data(), 3);
  ASSERT_TRUE(c.ok);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(c.x[d], 1, 1e-15);
}

TEST(MostNormal, EmptyConeIsReported) {
  // Normals surrounding the origin (a saddle corner): no direction sees all.
  std::vector<Vec3> n;
  for (int k = 0; k < 6; ++k) {
    const double a = 2 * M_PI * k / 6;
    n.push_back(unit({std::cos(a), std::sin(a), k % 2 ? 0.3 : -0.3}));
  }
  EXPECT_FALSE(most_normal(n.data(), static_cast<int>(n.size())).ok);
}

TEST(MostNormal, MatchesTheExhaustiveReference) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  int checked = 0, triples = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int count = 2 + trial % 9;
    const double spread = 0.1 + 0.9 * (trial % 7) / 6.0;  // cones from narrow to wide
    const Vec3 axis = unit({g(rng), g(rng), g(rng)});
    std::vector<Vec3> n;
    for (int i = 0; i < count; ++i) n.push_back(unit(add(axis, scale({g(rng), g(rng), g(rng)}, spread))));
    Vec3 ref;
    const bool has = reference(n, &ref);
    const MostNormal mn = most_normal(n.data(), count);
    ASSERT_EQ(mn.ok, has) << "trial " << trial;
    if (!has) continue;
    ++checked;
    for (int d = 0; d < 3; ++d) EXPECT_NEAR(mn.x[d], ref[d], 1e-9 * norm(ref)) << "trial " << trial;
    int active = 0;
    for (const Vec3& ni : n) active += std::abs(dot(ni, mn.x) - 1) < 1e-9;
    triples += active >= 3;
  }
  EXPECT_GT(checked, 3000);
  EXPECT_GT(triples, 100);  // the three-constraint branch is exercised
}
