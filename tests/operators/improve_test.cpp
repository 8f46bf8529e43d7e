// Quality improvement outside a frozen set: the worst tet gets better, the
// mesh stays valid, frozen tets and the boundary stay as they were.
#include "operators/improve.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "base/error.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/quality.hpp"
#include "operators_test_util.hpp"

namespace lamina {
namespace {

// Moves v by a random step of up to `amount` in each of the coordinates
// `axes` says, unless a tet of its ball would get flat or inverted.
void shake(Mesh& m, Index v, std::mt19937& rng, double amount, const std::array<bool, 3>& axes) {
  std::uniform_real_distribution<double> d(-amount, amount);
  const Vec3 old = m.point(v);
  Vec3 p = old;
  for (int j = 0; j < 3; ++j)
    if (axes[j]) p[j] += d(rng);
  m.set_point(v, p);
  for (Index t : m.ball(v))
    if (tet_mean_ratio(m, t) <= 0.01) {
      m.set_point(v, old);
      return;
    }
}

bool on_box_boundary(const Vec3& p) {
  return std::min({p[0], p[1], p[2]}) <= 0 || std::max({p[0], p[1], p[2]}) >= 1;
}

// A box of 6 n^3 tets whose interior vertices are shaken by up to 60 % of
// the spacing: many poor tets, still valid.
Mesh shaken_box(int n, unsigned seed) {
  Mesh m = generate_box(n);
  std::mt19937 rng(seed);
  for (Index v = 0; v < m.num_verts(); ++v)
    if (!on_box_boundary(m.point(v))) shake(m, v, rng, 0.6 / n, {true, true, true});
  return m;
}

// Attack tets below 0.35 (the shaken box has few below the default 0.2).
ImproveOptions options() {
  ImproveOptions o;
  o.target_mean_ratio = 0.35;
  return o;
}

struct Measure {
  double worst = 1;
  Index below = 0;
};

Measure measure(const Mesh& m, const FrozenSet* k, double target) {
  Measure r;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t) || (k && k->contains(t))) continue;
    const double q = tet_mean_ratio(m, t);
    r.worst = std::min(r.worst, q);
    r.below += q < target;
  }
  return r;
}

TEST(Improve, ShakenBoxGetsBetterAndStaysValid) {
  Mesh m = shaken_box(6, 3);
  ASSERT_TRUE(check_mesh(m).ok());
  const Measure before = measure(m, nullptr, 0.35);
  ASSERT_GT(before.below, 50) << "the case must have poor tets";
  const double volume = test::total_volume(m);
  const auto boundary = test::boundary_of(m);
  const ImproveStats st = improve_unfrozen(m, nullptr, options());
  const Measure after = measure(m, nullptr, 0.35);
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();
  EXPECT_EQ(st.below_before, before.below);
  EXPECT_DOUBLE_EQ(st.worst_before, before.worst);
  EXPECT_EQ(st.below_after, after.below);
  EXPECT_DOUBLE_EQ(st.worst_after, after.worst);
  EXPECT_GT(after.worst, before.worst);
  EXPECT_LT(after.below * 2, before.below) << "at least half of the poor tets improved";
  EXPECT_GT(st.edge_removals + st.face_swaps, 0);
  EXPECT_GT(st.moves, 0);
  EXPECT_NEAR(test::total_volume(m), volume, 1e-12);
  EXPECT_EQ(test::boundary_of(m), boundary);
}

TEST(Improve, FrozenTetsAndTheirVerticesStay) {
  Mesh m = shaken_box(6, 5);
  FrozenSet k;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    Vec3 c{0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 3; ++j) c[j] += m.point(m.tet(t)[i])[j] / 4;
    if (c[2] < 0.4) k.insert(t);
  }
  const Mesh before = m;
  const Measure was = measure(m, &k, 0.35);
  const ImproveStats st = improve_unfrozen(m, &k, options());
  EXPECT_TRUE(check_mesh(m).ok());
  EXPECT_GT(st.worst_after, was.worst);
  for (Index t = 0; t < before.num_tet_slots(); ++t) {
    if (!k.contains(t)) continue;
    ASSERT_TRUE(m.tet_alive(t)) << "frozen tet " << t;
    for (int i = 0; i < 4; ++i) {
      const Index v = before.tet(t)[i];
      EXPECT_EQ(m.tet(t)[i], v) << "frozen tet " << t;
      EXPECT_EQ(m.point(v), before.point(v)) << "vertex " << v << " of frozen tet " << t;
    }
  }
}

TEST(Improve, BoundaryVerticesStayUnlessOnASlidingPlane) {
  Mesh m = shaken_box(5, 9);
  // Shake the vertices of the face x = 0 inside that plane.
  std::mt19937 rng(1);
  for (Index v = 0; v < m.num_verts(); ++v) {
    const Vec3 p = m.point(v);
    if (p[0] == 0 && std::min(p[1], p[2]) > 0 && std::max(p[1], p[2]) < 1) shake(m, v, rng, 0.12, {false, true, true});
  }
  ASSERT_TRUE(check_mesh(m).ok());
  Mesh fixed = m;
  improve_unfrozen(fixed, nullptr, options());
  ImproveOptions o = options();
  o.slide_tags = {1};  // generate_box: tag 1 is x = 0
  Mesh sliding = m;
  improve_unfrozen(sliding, nullptr, o);
  EXPECT_TRUE(check_mesh(fixed).ok());
  EXPECT_TRUE(check_mesh(sliding).ok());
  Index moved_fixed = 0, moved_sliding = 0;
  for (Index v = 0; v < m.num_verts(); ++v) {
    const Vec3 p = m.point(v);
    if (!on_box_boundary(p)) continue;
    moved_fixed += fixed.point(v) != p;
    if (sliding.point(v) != p) {
      ++moved_sliding;
      EXPECT_EQ(sliding.point(v)[0], 0.0) << "vertex " << v << " left its plane";
      EXPECT_EQ(p[0], 0.0) << "vertex " << v << " is not on the sliding plane";
    }
  }
  EXPECT_EQ(moved_fixed, 0);
  EXPECT_GT(moved_sliding, 0);
}

TEST(Improve, RejectsBadOptions) {
  Mesh m = generate_box(2);
  for (double target : {0.0, -0.1, 1.5, std::nan("")}) {
    ImproveOptions o;
    o.target_mean_ratio = target;
    EXPECT_THROW(improve_unfrozen(m, nullptr, o), Error) << target;
  }
  ImproveOptions o;
  o.max_passes = -1;
  EXPECT_THROW(improve_unfrozen(m, nullptr, o), Error);
}

}  // namespace
}  // namespace lamina
