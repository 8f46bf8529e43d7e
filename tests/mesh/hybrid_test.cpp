// Hybrid elements: conforming splits, records, recovery.
#include "mesh/hybrid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <vector>

#include "base/error.hpp"
#include "mesh/predicates.hpp"

using namespace lamina;

namespace {

Mesh prism_vertices() {
  Mesh m;
  for (double z : {0.0, 1.0}) {
    m.add_vertex({0, 0, z});
    m.add_vertex({1, 0, z});
    m.add_vertex({0, 1, z});
  }
  return m;
}

// The diagonal each tet set uses on quad (a,b,c,d): true for a-c.
int quad_diagonal(const Mesh& m, Index a, Index b, Index c, Index d) {
  bool ac = false, bd = false;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    int n_ac = (m.local_vertex(t, a) >= 0) + (m.local_vertex(t, c) >= 0);
    int n_bd = (m.local_vertex(t, b) >= 0) + (m.local_vertex(t, d) >= 0);
    ac |= n_ac == 2;
    bd |= n_bd == 2;
  }
  return ac && !bd ? 0 : (bd && !ac ? 1 : -1);
}

// The points of base placed at vertex ids `order` (verts[i] = order[i]).
Mesh relabelled(const Mesh& base, const std::vector<Index>& order, Index* verts) {
  Mesh m;
  for (std::size_t i = 0; i < order.size(); ++i) m.add_vertex({0, 0, 0});
  for (std::size_t i = 0; i < order.size(); ++i) {
    verts[i] = order[i];
    m.set_point(order[i], base.point(static_cast<Index>(i)));
  }
  return m;
}

// Sum of the first n tet volumes, each positive.
double positive_volume(const Mesh& m, Index n) {
  double vol = 0;
  for (Index t = 0; t < n; ++t) {
    EXPECT_GT(tet_volume(m, t), 0);
    vol += tet_volume(m, t);
  }
  return vol;
}

// Each listed quad (local corners) is cut from its smallest vertex.
template <int N>
void expect_rule_cuts(const Mesh& m, const Index* verts, const int (&quads)[N][4]) {
  for (auto& q : quads) {
    Index v[4] = {verts[q[0]], verts[q[1]], verts[q[2]], verts[q[3]]};
    const int k = static_cast<int>(std::min_element(v, v + 4) - v);
    EXPECT_EQ(quad_diagonal(m, v[0], v[1], v[2], v[3]), k % 2);
  }
}

}  // namespace

TEST(Hybrid, PrismSplitIsPositiveForEveryRotation) {
  std::vector<Index> order(6);
  std::iota(order.begin(), order.end(), 0);
  // All vertex numberings: relabel the same geometric prism.
  int cases = 0;
  do {
    Index verts[6];
    Mesh m = relabelled(prism_vertices(), order, verts);
    Index h = add_hybrid(m, HybridType::Prism, verts, 3);
    ASSERT_EQ(m.num_live_tets(), 3);
    EXPECT_NEAR(positive_volume(m, 3), 0.5, 1e-15);
    EXPECT_TRUE(hybrid_intact(m, h));
    const int quads[3][4] = {{0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
    expect_rule_cuts(m, verts, quads);
    ++cases;
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(cases, 720);
}

TEST(Hybrid, PyramidAndQuadSplits) {
  Mesh m;
  m.add_vertex({-1, -1, 0});
  m.add_vertex({1, -1, 0});
  m.add_vertex({1, 1, 0});
  m.add_vertex({-1, 1, 0});
  m.add_vertex({0, 0, 1});
  const Index base[5][5] = {{0, 1, 2, 3, 4}, {1, 2, 3, 0, 4}, {2, 3, 0, 1, 4}, {3, 0, 1, 2, 4}, {3, 2, 1, 0, 4}};
  for (int c = 0; c < 4; ++c) {
    Mesh p = m;
    add_hybrid(p, HybridType::Pyramid, base[c], 1);
    p.build_adjacency();
    ASSERT_EQ(p.num_live_tets(), 2);
    EXPECT_GT(tet_volume(p, 0), 0);
    EXPECT_GT(tet_volume(p, 1), 0);
    EXPECT_NEAR(tet_volume(p, 0) + tet_volume(p, 1), 4.0 / 3.0, 1e-14);
    // The base diagonal starts at vertex 0, the smallest id.
    EXPECT_EQ(p.shell(0, 2).size() + p.shell(1, 3).size(), 2u);
    EXPECT_EQ(p.shell(0, 2).size(), 2u);
  }
  Mesh q = m;
  Index h = add_hybrid(q, HybridType::Quad, base[1], 5);  // 1,2,3,0: smallest at position 3
  ASSERT_EQ(q.num_tris(), 2);
  std::set<Index> t0(q.tri(0), q.tri(0) + 3), t1(q.tri(1), q.tri(1) + 3);
  EXPECT_TRUE(t0.count(0) && t1.count(0));
  EXPECT_EQ(tri2hybrid(q)[1], h);
  EXPECT_EQ(q.tri2tag[0], 5);
}

TEST(Hybrid, RecordChecksPartsAndDetectsBreakage) {
  Mesh m = prism_vertices();
  Index verts[6] = {0, 1, 2, 3, 4, 5};
  add_hybrid(m, HybridType::Prism, verts, 1);
  Index parts[3] = {0, 1, 2};
  EXPECT_NO_THROW(record_hybrid(m, HybridType::Prism, verts, parts, 1, 0));
  Index wrong[3] = {0, 1, 1};
  EXPECT_THROW(record_hybrid(m, HybridType::Prism, verts, wrong, 1, 0), Error);
  EXPECT_EQ(tet2hybrid(m)[2], 1);  // the later record covers it
  m.remove_tet(1);
  EXPECT_FALSE(hybrid_intact(m, 0));
  EXPECT_EQ(drop_broken_hybrids(m), 2);
  EXPECT_TRUE(m.hybrids.empty());
}

TEST(Hybrid, NeighbouringPrismsAgreeOnSharedQuad) {
  // Two prisms sharing quad face (1,2,5,4)/(1,2,5,4) with arbitrary ids.
  Mesh m;
  for (double z : {0.0, 1.0}) {
    m.add_vertex({0, 0, z});
    m.add_vertex({1, 0, z});
    m.add_vertex({0, 1, z});
    m.add_vertex({1, 1, z});
  }
  // Prism A: 0,1,2 / 4,5,6 ; prism B: 1,3,2 / 5,7,6. Shared quad: 1,2,6,5.
  Index a[6] = {0, 1, 2, 4, 5, 6}, b[6] = {1, 3, 2, 5, 7, 6};
  add_hybrid(m, HybridType::Prism, a, 1);
  add_hybrid(m, HybridType::Prism, b, 1);
  for (Index t = 0; t < 6; ++t) EXPECT_GT(tet_volume(m, t), 0);
  m.build_adjacency();
  // Conforming: every interior face has a neighbour (the shared quad matched).
  int internal = 0;
  for (Index t = 0; t < 6; ++t)
    for (int i = 0; i < 4; ++i) internal += link_is_tet(m.mirror(t, i));
  // 2 internal faces per prism (8 half-faces) + the 2 triangles of the shared
  // quad (4 half-faces); a non-conforming split would leave those 4 open.
  EXPECT_EQ(internal, 12);
}

// A sheared prism can have a positive split and still an inverted corner:
// its top vertex over vertex 0 moved to (0, 0.9, 0.5), under the top face's
// other corner. Readers taking the prism whole would see that corner.
TEST(Hybrid, CornerCheckFindsShearedPrismsWithAPositiveSplit) {
  Mesh m = prism_vertices();
  const Index v[6] = {0, 1, 2, 3, 4, 5};
  EXPECT_TRUE(hybrid_corners_consistent(m, HybridType::Prism, v));
  m.set_point(3, {0, 0.9, 0.5});
  bool some_split_positive = false;
  for (int rotation = 0; rotation < 6; ++rotation)
    for (bool diag15 : {false, true}) {
      Index t[3][4];
      prism_split(v, rotation, diag15, t);
      bool positive = true;
      for (auto& tet : t)
        positive = positive && orient3d_sign(m.point(tet[0]), m.point(tet[1]), m.point(tet[2]), m.point(tet[3])) > 0;
      some_split_positive |= positive;
    }
  EXPECT_TRUE(some_split_positive);
  EXPECT_FALSE(hybrid_corners_consistent(m, HybridType::Prism, v));

  // Pyramid: unit square base, apex above; on the base plane it has no volume.
  Mesh p;
  for (const Vec3& x : std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, 0.7}}) p.add_vertex(x);
  const Index q[5] = {0, 1, 2, 3, 4};
  EXPECT_TRUE(hybrid_corners_consistent(p, HybridType::Pyramid, q));
  p.set_point(4, {0.5, 0.5, 0});
  EXPECT_FALSE(hybrid_corners_consistent(p, HybridType::Pyramid, q));
  // A base folded so far (corner 2 lifted above the apex) that corners 1 and
  // 3 see the apex on the wrong side.
  p.set_point(4, {0.5, 0.5, 0.7});
  p.set_point(2, {1, 1, 1.5});
  EXPECT_FALSE(hybrid_corners_consistent(p, HybridType::Pyramid, q));
  p.set_point(2, {1, 1, 0.5});  // folded less: still consistent
  EXPECT_TRUE(hybrid_corners_consistent(p, HybridType::Pyramid, q));
  EXPECT_FALSE(hybrid_corners_consistent(p, HybridType::Quad, q));
}

namespace {

Mesh cube_vertices(double x0 = 0) {
  Mesh m;
  for (double z : {0.0, 1.0}) {
    m.add_vertex({x0, 0, z});
    m.add_vertex({x0 + 1, 0, z});
    m.add_vertex({x0 + 1, 1, z});
    m.add_vertex({x0, 1, z});
  }
  return m;
}

}  // namespace

// Every numbering of the unit cube: 6 positive tets filling it, each face cut
// from its smallest vertex, corners consistent, the record intact.
TEST(Hybrid, HexSplitIsPositiveForEveryNumbering) {
  std::vector<Index> order(8);
  std::iota(order.begin(), order.end(), 0);
  const Mesh base = cube_vertices();
  const int faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  int cases = 0;
  do {
    Index verts[8];
    Mesh m = relabelled(base, order, verts);
    const Index h = add_hybrid(m, HybridType::Hex, verts, 2);
    ASSERT_EQ(m.num_live_tets(), 6);
    ASSERT_NEAR(positive_volume(m, 6), 1.0, 1e-14);
    ASSERT_TRUE(hybrid_intact(m, h));
    ASSERT_TRUE(split_matches(m, HybridType::Hex, verts, m.hybrids[h].parts.data()));
    ASSERT_TRUE(hybrid_corners_consistent(m, HybridType::Hex, verts));
    expect_rule_cuts(m, verts, faces);
    ++cases;
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(cases, 40320);
}

TEST(Hybrid, NeighbouringHexesAndPrismsConform) {
  // Hex 0-7 on [0,1]^3, hex on [1,2] x [0,1]^2 sharing the face x = 1, and
  // two prisms splitting [2,3] x [0,1]^2 diagonally; ids scattered.
  Mesh m = cube_vertices();
  Mesh b = cube_vertices(2);
  for (Index v = 0; v < 8; ++v) m.add_vertex(b.point(v));  // 8-15 at x in {2, 3}
  const Index a[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  const Index h[8] = {1, 8, 11, 2, 5, 12, 15, 6};
  const Index p1[6] = {8, 9, 10, 12, 13, 14}, p2[6] = {8, 10, 11, 12, 14, 15};
  add_hybrid(m, HybridType::Hex, a, 1);
  add_hybrid(m, HybridType::Hex, h, 1);
  add_hybrid(m, HybridType::Prism, p1, 1);
  add_hybrid(m, HybridType::Prism, p2, 1);
  ASSERT_EQ(m.num_live_tets(), 18);
  for (Index t = 0; t < 18; ++t) EXPECT_GT(tet_volume(m, t), 0);
  m.build_adjacency();
  // Half-faces with a tet across: 2 per interior face of each element's
  // split (hex 6: the edges inside its three far faces; prism 2) plus 4 per
  // shared quad (hex-hex, hex-prism, prism-prism); an unmatched cut leaves 4
  // open.
  int internal = 0;
  for (Index t = 0; t < 18; ++t)
    for (int i = 0; i < 4; ++i) internal += link_is_tet(m.mirror(t, i));
  EXPECT_EQ(internal, 2 * (6 + 6 + 2 + 2) + 4 * 3);
}

TEST(Hybrid, HexCornerCheckFindsInvertedCorners) {
  Mesh m = cube_vertices();
  const Index v[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_TRUE(hybrid_corners_consistent(m, HybridType::Hex, v));
  m.set_point(6, {1, 1, -0.5});  // a top corner pushed below the bottom
  EXPECT_FALSE(hybrid_corners_consistent(m, HybridType::Hex, v));
  m.set_point(6, {1.2, 1.1, 1.3});  // moved, not inverted
  EXPECT_TRUE(hybrid_corners_consistent(m, HybridType::Hex, v));
}

// Every one of the 64 ways to cut a cube's faces: each split found is 6
// positive tets filling the cube with exactly those cuts. The cube has 74
// triangulations without an added point (De Loera, Rambau, Santos); they
// realise 46 of the 64 cut patterns (counted by brute force over all sets
// of corner tets), so 18 patterns have none.
TEST(Hybrid, HexSplitsWithPrescribedCuts) {
  const Mesh m = cube_vertices();
  const Index v[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  const auto& faces = hex_faces();
  int none = 0;
  for (int code = 0; code < 64; ++code) {
    std::array<bool, 6> d{};
    for (int k = 0; k < 6; ++k) d[k] = (code >> k) & 1;
    const std::vector<HexSplit> splits = hex_splits_with(v, d);
    none += splits.empty();
    for (const HexSplit& s : splits) {
      Mesh x = m;
      double vol = 0;
      for (const auto& t : s) {
        ASSERT_GT(orient3d_sign(x.point(t[0]), x.point(t[1]), x.point(t[2]), x.point(t[3])), 0) << code;
        const Index id = x.add_tet(t[0], t[1], t[2], t[3], 1);
        vol += tet_volume(x, id);
      }
      ASSERT_NEAR(vol, 1.0, 1e-14) << code;
      for (int k = 0; k < 6; ++k) {
        const int* f = faces[k];
        ASSERT_EQ(quad_diagonal(x, f[0], f[1], f[2], f[3]), d[k] ? 0 : 1) << "config " << code << " face " << k;
      }
    }
  }
  EXPECT_EQ(none, 18);
  // The rule's cuts: the canonical split is among them.
  Index t[kMaxHybridParts][4];
  canonical_split(HybridType::Hex, v, t);
  std::array<bool, 6> rule{};
  for (int k = 0; k < 6; ++k) rule[k] = std::min({faces[k][0], faces[k][1], faces[k][2], faces[k][3]}) == faces[k][0] ||
                                        std::min({faces[k][0], faces[k][1], faces[k][2], faces[k][3]}) == faces[k][2];
  EXPECT_FALSE(hex_splits_with(v, rule).empty());
}

TEST(Hybrid, ScaledJacobianOfCorners) {
  Mesh c = cube_vertices();
  const Index h[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  EXPECT_NEAR(hybrid_scaled_jacobian(c, HybridType::Hex, h), 1.0, 1e-15);
  // Corner 6 raised to (1, 1, 2): its edges to 5 and 7 tilt 45 deg, det 1/2.
  c.set_point(6, {1, 1, 2});
  EXPECT_NEAR(hybrid_scaled_jacobian(c, HybridType::Hex, h), 0.5, 1e-12);
  c.set_point(6, {1, 1, -0.5});  // pushed below the bottom: inverted
  EXPECT_LT(hybrid_scaled_jacobian(c, HybridType::Hex, h), 0.0);
  // A right prism on a right triangle: 1 at the right angle, sin 45 deg at the others.
  Mesh p = prism_vertices();
  const Index v[6] = {0, 1, 2, 3, 4, 5};
  EXPECT_NEAR(hybrid_scaled_jacobian(p, HybridType::Prism, v), std::sqrt(0.5), 1e-15);
  p.set_point(3, {0, 0.9, 0.5});  // the sheared prism of CornerCheckFinds...: an inverted corner
  EXPECT_LT(hybrid_scaled_jacobian(p, HybridType::Prism, v), 0.0);
  EXPECT_EQ(hybrid_scaled_jacobian(p, HybridType::Quad, v), 0.0);
}
