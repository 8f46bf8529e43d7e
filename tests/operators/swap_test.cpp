// Face swaps, edge removal and the star of a new point: applied only where
// the worst tet gets better, valid out, and never through frozen tets or
// the boundary.
#include "operators/swap.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/predicates.hpp"
#include "mesh/quality.hpp"
#include "operators_test_util.hpp"

namespace lamina {
namespace {

// Tets (positive) plus a boundary triangle on every free face, tag 1.
Mesh closed_mesh(const std::vector<Vec3>& pts, std::vector<std::array<Index, 4>> tets) {
  Mesh m;
  for (const Vec3& p : pts) m.add_vertex(p);
  for (auto& t : tets) {
    if (orient3d_sign(pts[t[0]], pts[t[1]], pts[t[2]], pts[t[3]]) < 0) std::swap(t[2], t[3]);
    m.add_tet(t[0], t[1], t[2], t[3], 1);
  }
  m.build_adjacency();
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    for (int i = 0; i < 4; ++i)
      if (m.mirror(t, i) == kNoLink) {
        const auto f = m.face_verts(t, i);
        m.add_tri(f[0], f[1], f[2], 1);
      }
  m.build_adjacency();
  return m;
}

double worst(const Mesh& m) {
  double w = 1;
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t)) w = std::min(w, tet_mean_ratio(m, t));
  return w;
}

// Three tets around the edge (a, b) = (0, 0, +-half) that pierces the unit
// triangle r0 r1 r2. Worst mean ratio of the three / of the two tets over
// the triangle: 0.63 / 0.52 at half = 0.3, 0.57 / 1.00 at 1.5.
Mesh three_around(double half) {
  const double s = std::sqrt(3.0) / 2;
  return closed_mesh({{0, 0, half}, {0, 0, -half}, {1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}},
                     {{0, 1, 2, 3}, {0, 1, 3, 4}, {0, 1, 4, 2}});
}

// generate_box(4) with its interior vertices moved by up to `amplitude` per
// coordinate.
Mesh perturbed_box(unsigned seed, double amplitude) {
  Mesh m = generate_box(4);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-amplitude, amplitude);
  for (Index v = 0; v < m.num_verts(); ++v) {
    Vec3 p = m.point(v);
    if (std::min({p[0], p[1], p[2]}) <= 0 || std::max({p[0], p[1], p[2]}) >= 1) continue;  // boundary
    for (double& x : p) x += d(rng);
    m.set_point(v, p);
  }
  return m;
}

void expect_valid(const Mesh& m) {
  const ValidityReport r = check_mesh(m);
  EXPECT_TRUE(r.ok()) << r.summary();
}

TEST(Swap, ThreeToTwoRemovesAShortEdgeAndKeepsTheRegion) {
  Mesh m = three_around(1.5);
  const double before = worst(m), volume = test::total_volume(m);
  const auto boundary = test::boundary_of(m);
  ASSERT_EQ(remove_edge(m, 0, 1), Status::Applied);
  EXPECT_EQ(m.num_live_tets(), 2);
  EXPECT_TRUE(m.shell(0, 1).empty());
  EXPECT_GT(worst(m), before);
  EXPECT_NEAR(test::total_volume(m), volume, 1e-12);
  EXPECT_EQ(test::boundary_of(m), boundary);
  expect_valid(m);
}

TEST(Swap, EdgeRemovalDeclinesWhereTheEdgeIsBetter) {
  // Close to the triangle, a and b make two flat tets over it.
  Mesh m = three_around(0.3);
  const Mesh before = m;
  EXPECT_EQ(remove_edge(m, 0, 1), Status::NoGain);
  std::string why;
  EXPECT_TRUE(m.same_content(before, &why)) << why;
}

TEST(Swap, EdgeRemovalNeverTouchesAFrozenTet) {
  Mesh m = three_around(1.5);
  const Mesh before = m;
  FrozenSet k;
  k.insert(1);
  EXPECT_EQ(remove_edge(m, 0, 1, &k), Status::Frozen);
  EXPECT_TRUE(m.same_content(before));
}

TEST(Swap, BoundaryEdgesAreNotRemoved) {
  Mesh m = three_around(1.5);
  const Mesh before = m;
  EXPECT_EQ(remove_edge(m, 0, 2), Status::ConstrainedFace);  // a ring edge: on the hull
  EXPECT_TRUE(m.same_content(before));
}

TEST(Swap, TwoToThreeAcrossAFlatFace) {
  // Two flat tets on the triangle r0 r1 r2, their apexes close to it
  // (three_around(0.3) the other way round).
  const double s = std::sqrt(3.0) / 2;
  Mesh m = closed_mesh({{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}, {0, 0, 0.3}, {0, 0, -0.3}},
                       {{0, 1, 2, 3}, {0, 2, 1, 4}});
  const double before = worst(m), volume = test::total_volume(m);
  Index t = 0;
  int face = -1;
  for (int i = 0; i < 4; ++i)
    if (link_is_tet(m.mirror(t, i))) face = i;
  ASSERT_GE(face, 0);
  ASSERT_EQ(swap_face(m, t, face), Status::Applied);
  EXPECT_EQ(m.num_live_tets(), 3);
  EXPECT_EQ(m.shell(3, 4).size(), 3u);
  EXPECT_GT(worst(m), before);
  EXPECT_NEAR(test::total_volume(m), volume, 1e-12);
  expect_valid(m);
  // And back: the three tets around the new edge go to two only if better.
  EXPECT_EQ(remove_edge(m, 3, 4), Status::NoGain);
}

TEST(Swap, FaceSwapOfANonConvexPairIsDeclined) {
  // The apexes' segment misses the shared triangle: a new tet would invert.
  const double s = std::sqrt(3.0) / 2;
  Mesh m = closed_mesh({{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}, {3, 0, 0.5}, {3, 0, -0.5}},
                       {{0, 1, 2, 3}, {0, 2, 1, 4}});
  const Mesh before = m;
  int face = -1;
  for (int i = 0; i < 4; ++i)
    if (link_is_tet(m.mirror(0, i))) face = i;
  EXPECT_EQ(swap_face(m, 0, face), Status::Inverted);
  EXPECT_TRUE(m.same_content(before));
  EXPECT_EQ(swap_face(m, 0, face == 0 ? 1 : 0), Status::ConstrainedFace);  // a hull face
}

// The mean ratio after stretching z by `factor`: what a metric with a small
// size along z sees.
class StretchedZ final : public TetMeasure {
 public:
  explicit StretchedZ(double factor) : factor_(factor) {}
  double operator()(const Mesh& m, const std::array<Index, 4>& t) const override {
    Vec3 p[4];
    for (int i = 0; i < 4; ++i) {
      p[i] = m.point(t[i]);
      p[i][2] *= factor_;
    }
    return tet_mean_ratio(p[0], p[1], p[2], p[3]);
  }

 private:
  double factor_;
};

TEST(Swap, TheMeasureDecidesBothSwaps) {
  // three_around(0.3) seen with z stretched 5 times is three_around(1.5):
  // the edge removal the mean ratio declines is a gain in that measure.
  const StretchedZ stretched(5);
  Mesh m = three_around(0.3);
  ASSERT_EQ(remove_edge(m, 0, 1), Status::NoGain);
  ASSERT_EQ(remove_edge(m, 0, 1, nullptr, &stretched), Status::Applied);
  EXPECT_EQ(m.num_live_tets(), 2);
  expect_valid(m);
  // And the 2 -> 3 swap of two flat tets, a gain in the mean ratio, is not
  // one when they are tall in the measure.
  const double s = std::sqrt(3.0) / 2;
  Mesh flat = closed_mesh({{1, 0, 0}, {-0.5, s, 0}, {-0.5, -s, 0}, {0, 0, 0.3}, {0, 0, -0.3}},
                          {{0, 1, 2, 3}, {0, 2, 1, 4}});
  const Mesh before = flat;
  int face = -1;
  for (int i = 0; i < 4; ++i)
    if (link_is_tet(flat.mirror(0, i))) face = i;
  EXPECT_EQ(swap_face(flat, 0, face, nullptr, &stretched), Status::NoGain);
  EXPECT_TRUE(flat.same_content(before));
  EXPECT_EQ(swap_face(flat, 0, face), Status::Applied);
}

TEST(Swap, EdgeRemovalOnAPerturbedBoxStaysValidAndOnlyImproves) {
  Mesh m = perturbed_box(7, 0.1);
  expect_valid(m);
  const double volume = test::total_volume(m);
  int applied = 0;
  StatusCounts seen;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t) || tet_mean_ratio(m, t) > 0.4) continue;
    for (const auto& e : kEdgeVerts) {
      const Index a = m.tet(t)[e[0]], b = m.tet(t)[e[1]];
      const std::vector<Index> shell = m.shell(a, b);
      double old_worst = 1;
      for (Index s : shell) old_worst = std::min(old_worst, tet_mean_ratio(m, s));
      const Mesh before = m;
      const Status st = remove_edge(m, a, b);
      seen.add(st);
      if (st != Status::Applied) {
        ASSERT_TRUE(m.same_content(before)) << to_string(st);
        continue;
      }
      ++applied;
      // Every new tet (a slot that was dead or held other vertices) beats the shell's old worst.
      for (Index s = 0; s < m.num_tet_slots(); ++s) {
        if (!m.tet_alive(s)) continue;
        const bool same = s < before.num_tet_slots() && before.tet_alive(s) &&
                          std::equal(m.tet(s), m.tet(s) + 4, before.tet(s));
        if (!same) {
          EXPECT_GT(tet_mean_ratio(m, s), old_worst);
        }
      }
      break;  // t may be gone
    }
  }
  EXPECT_GT(applied, 0) << seen.summary();
  EXPECT_NEAR(test::total_volume(m), volume, 1e-9);
  expect_valid(m);
}

// A perturbed box: the tets below 0.4 get the star of a new point where one
// is better; the mesh is valid, the volume and boundary the same, each new
// tet better than the worst of the tets it replaced, and a declined split
// leaves the mesh as it was.
TEST(Swap, SplitReplacesPoorTetsByABetterStar) {
  Mesh m = perturbed_box(11, 0.12);
  expect_valid(m);
  const double volume = test::total_volume(m);
  const auto boundary = test::boundary_of(m);
  int applied = 0;
  StatusCounts seen;
  const Index slots = m.num_tet_slots();
  for (Index t = 0; t < slots; ++t) {
    if (!m.tet_alive(t) || tet_mean_ratio(m, t) > 0.4) continue;
    const Mesh before = m;
    const Index verts = m.num_verts();
    Index x = kInvalid;
    const Status st = split_tet_region(m, t, nullptr, &x);
    seen.add(st);
    if (st != Status::Applied) {
      ASSERT_TRUE(m.same_content(before)) << to_string(st);
      continue;
    }
    ++applied;
    EXPECT_EQ(x, verts);
    ASSERT_EQ(m.num_verts(), verts + 1);
    // The replaced tets: alive before, not the same now.
    double old_worst = 1;
    for (Index s = 0; s < before.num_tet_slots(); ++s) {
      if (!before.tet_alive(s)) continue;
      if (s < m.num_tet_slots() && m.tet_alive(s) && std::equal(m.tet(s), m.tet(s) + 4, before.tet(s))) continue;
      old_worst = std::min(old_worst, tet_mean_ratio(before, s));
    }
    EXPECT_LE(old_worst, tet_mean_ratio(before, t));
    const std::vector<Index> ball = m.ball(x);
    EXPECT_GE(ball.size(), 4u);
    for (Index s : ball) EXPECT_GT(tet_mean_ratio(m, s), old_worst);
    expect_valid(m);
  }
  EXPECT_GT(applied, 0) << seen.summary();
  EXPECT_NEAR(test::total_volume(m), volume, 1e-9);
  EXPECT_EQ(test::boundary_of(m), boundary);
  expect_valid(m);
}

TEST(Swap, SplitNeverTakesAFrozenTet) {
  Mesh m = generate_box(3);
  FrozenSet k;
  k.insert(0);
  const Mesh before = m;
  EXPECT_EQ(split_tet_region(m, 0, &k), Status::Frozen);
  EXPECT_TRUE(m.same_content(before));
  // Every neighbour of tet 1 frozen: nothing to take in.
  FrozenSet around;
  for (int i = 0; i < 4; ++i)
    if (link_is_tet(m.mirror(1, i))) around.insert(link_tet(m.mirror(1, i)));
  EXPECT_EQ(split_tet_region(m, 1, &around), Status::NoGain);
  EXPECT_TRUE(m.same_content(before));
}

}  // namespace
}  // namespace lamina
