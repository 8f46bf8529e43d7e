// Bvh (geometry/bvh.hpp): closest() and visit_if() against brute force.
#include "geometry/bvh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

using namespace lamina;
using geom::Box;

namespace {

// 500 small random boxes in the unit cube.
std::vector<Box> random_boxes(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), s(0, 0.05);
  std::vector<Box> boxes(500);
  for (Box& b : boxes)
    for (int k = 0; k < 3; ++k) {
      b.lo[k] = u(rng);
      b.hi[k] = b.lo[k] + s(rng);
    }
  return boxes;
}

double box_dist2(const Box& b, const Vec3& p) {
  double d2 = 0;
  for (int k = 0; k < 3; ++k) {
    const double e = std::max({b.lo[k] - p[k], p[k] - b.hi[k], 0.0});
    d2 += e * e;
  }
  return d2;
}

}  // namespace

TEST(Bvh, ClosestFindsTheNearestBox) {
  const std::vector<Box> boxes = random_boxes(1);
  geom::Bvh bvh;
  bvh.build(boxes);
  for (const Vec3& p : {Vec3{0.5, 0.5, 0.5}, Vec3{-1, 0.2, 2}, Vec3{0.1, 0.9, 0.3}}) {
    double best2 = 1e300;
    Index best = kInvalid;
    bvh.closest(p, best2, [&](Index slot) {
      const double d2 = box_dist2(boxes[bvh.order()[slot]], p);
      if (d2 < best2) best2 = d2, best = bvh.order()[slot];
    });
    double brute = 1e300;
    for (const Box& b : boxes) brute = std::min(brute, box_dist2(b, p));
    ASSERT_NE(best, kInvalid);
    EXPECT_EQ(best2, brute);
  }
}

TEST(Bvh, VisitIfReachesExactlyTheLeavesOfKeptBoxes) {
  // Keep: boxes meeting the slab x < 0.3. Every box in the slab is visited
  // (its ancestors hold it, so they are kept), none far outside it.
  const std::vector<Box> boxes = random_boxes(2);
  geom::Bvh bvh;
  bvh.build(boxes);
  std::set<Index> seen;
  bvh.visit_if([](const double* lo, const double*) { return lo[0] < 0.3; },
               [&](Index slot) { seen.insert(bvh.order()[slot]); });
  Index in_slab = 0;
  for (Index i = 0; i < static_cast<Index>(boxes.size()); ++i)
    if (boxes[i].lo[0] < 0.3) {
      ++in_slab;
      EXPECT_TRUE(seen.count(i)) << i;
    }
  EXPECT_GT(in_slab, 50);
  // Subtrees wholly beyond the slab are not entered (a leaf's neighbours in
  // the slab may be visited with it, so this is not the slab count).
  EXPECT_LT(static_cast<Index>(seen.size()), static_cast<Index>(boxes.size()) / 2);
  bool none = true;
  bvh.visit_if([](const double*, const double*) { return false; }, [&](Index) { none = false; });
  EXPECT_TRUE(none);
}
