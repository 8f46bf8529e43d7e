// Point reinsertion (Algorithm 1): one fixture per branch, validity after
// every change, bit-identical meshes after every decline.
#include "operators/reinsert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/predicates.hpp"
#include "operators_test_util.hpp"

using namespace lamina;
using test::boundary_of;
using test::total_volume;

namespace {

Index lattice(int n, int i, int j, int k) { return i + (n + 1) * (j + (n + 1) * k); }

void expect_valid(const Mesh& m) {
  CheckOptions o;
  ValidityReport r = check_mesh(m, o);
  EXPECT_TRUE(r.ok()) << r.summary();
}

// Bit-identical: every array the same.
void expect_identical(const Mesh& a, const Mesh& b) {
  EXPECT_EQ(a.vert2coords, b.vert2coords);
  EXPECT_EQ(a.vert2tet, b.vert2tet);
  EXPECT_EQ(a.vert2class, b.vert2class);
  EXPECT_EQ(a.tet2verts, b.tet2verts);
  EXPECT_EQ(a.tet2tets, b.tet2tets);
  EXPECT_EQ(a.tet2tag, b.tet2tag);
  EXPECT_EQ(a.tri2verts, b.tri2verts);
  EXPECT_EQ(a.tri2tag, b.tri2tag);
  EXPECT_EQ(a.tri2face, b.tri2face);
  EXPECT_EQ(a.free_tets(), b.free_tets());
}

}  // namespace

TEST(Reinsert, PureVolumeMoveStaysInTheBall) {
  const int n = 4;
  Mesh m = generate_box(n);
  const Index p = lattice(n, 2, 2, 2);
  const double vol = total_volume(m);
  Reinserter r(m);
  Vec3 target = m.point(p);
  target[0] += 0.02;
  target[1] -= 0.01;
  ASSERT_EQ(r.move(p, target, MoveConstraint::interior()), Status::Applied);
  EXPECT_EQ(r.last_cavity_size(), 24);
  EXPECT_EQ(r.stats().enlargements, 0);
  EXPECT_EQ(m.point(p), target);
  EXPECT_EQ(m.num_live_tets(), 6 * n * n * n);
  EXPECT_NEAR(total_volume(m), vol, 1e-14);
  expect_valid(m);
}

TEST(Reinsert, LongMoveEnlargesAndSwallowsVertices) {
  const int n = 6;
  Mesh m = generate_box(n);
  const auto boundary = boundary_of(m);
  const Index p = lattice(n, 2, 3, 3);
  const double vol = total_volume(m);
  Reinserter r(m);
  // Two and a half cells along x: several layers of vertices must go.
  Vec3 target = m.point(p);
  target[0] += 2.5 / n;
  target[2] += 0.3 / n;
  ASSERT_EQ(r.move(p, target, MoveConstraint::interior()), Status::Applied);
  EXPECT_GT(r.stats().enlargements, 0);
  EXPECT_GE(r.stats().removed_vertices, 2);
  EXPECT_GT(r.last_cavity_size(), 24);
  EXPECT_NEAR(total_volume(m), vol, 1e-13);
  EXPECT_EQ(boundary_of(m), boundary) << "an interior move must not touch the boundary";
  expect_valid(m);
}

TEST(Reinsert, SlidesOnSymmetryPlane) {
  const int n = 5;
  Mesh m = generate_box(n);
  const Index p = lattice(n, 2, 2, 0);  // on z = 0, tag 5
  Reinserter r(m);
  Vec3 target = m.point(p);
  target[0] += 0.05;
  target[1] += 0.03;
  ASSERT_EQ(r.move(p, target, MoveConstraint::surface(5)), Status::Applied);
  EXPECT_EQ(m.point(p)[2], 0.0);
  expect_valid(m);
  // Every triangle with p is still tagged 5 and flat.
  for (Index k = 0; k < m.num_tris(); ++k) {
    const Index* v = m.tri(k);
    if (v[0] != p && v[1] != p && v[2] != p) continue;
    EXPECT_EQ(m.tri2tag[k], 5);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(m.point(v[i])[2], 0.0);
  }
  // A long slide across two cells re-triangulates the surface patch (type iii
  // with shell enlargements) and stays valid.
  Vec3 far = m.point(p);
  far[0] += 2.2 / n;
  ASSERT_EQ(r.move(p, far, MoveConstraint::surface(5)), Status::Applied);
  EXPECT_GT(r.stats().removed_vertices, 0);
  expect_valid(m);
  double area = 0;
  for (Index k = 0; k < m.num_tris(); ++k) {
    if (m.tri2tag[k] != 5) continue;
    Vec3 a = m.point(m.tri(k)[0]), b = m.point(m.tri(k)[1]), c = m.point(m.tri(k)[2]);
    area += 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  }
  EXPECT_NEAR(area, 1.0, 1e-12) << "the plane z = 0 must stay covered exactly once";
}

TEST(Reinsert, SurfaceVertexMayNotLeaveItsSurface) {
  Mesh m = generate_box(3);
  const Mesh before = m;
  Reinserter r(m);
  const Index p = lattice(3, 1, 1, 0);
  Vec3 target = m.point(p);
  target[2] += 0.1;
  EXPECT_EQ(r.move(p, target, MoveConstraint::interior()), Status::InvalidInput);
  EXPECT_EQ(r.move(p, target, MoveConstraint::surface(2)), Status::InvalidInput);
  expect_identical(m, before);
}

TEST(Reinsert, DeclinedMovesLeaveTheMeshBitIdentical) {
  Mesh m = generate_box(4);
  const Mesh before = m;
  Reinserter r(m);
  const Index p = lattice(4, 2, 2, 2);
  // Outside the domain: kept boundary faces cannot see the target.
  Vec3 out = m.point(p);
  out[0] = 1.7;
  Status s = r.move(p, out, MoveConstraint::interior());
  EXPECT_TRUE(s == Status::SteinerFailed || s == Status::ConstrainedFace) << to_string(s);
  expect_identical(m, before);
  // Frozen tets in the way.
  FrozenSet frozen;
  for (Index t : m.ball(lattice(4, 3, 2, 2))) frozen.insert(t);
  Vec3 far = m.point(p);
  far[0] += 0.3;
  EXPECT_EQ(r.move(p, far, MoveConstraint::interior(), &frozen), Status::Frozen);
  expect_identical(m, before);
  // The decline names the frozen tet it met, until the next call.
  ASSERT_NE(r.last_frozen_tet(), kInvalid);
  EXPECT_TRUE(frozen.contains(r.last_frozen_tet()));
  EXPECT_EQ(r.move(p, far, MoveConstraint::corner()), Status::Corner);
  EXPECT_EQ(r.last_frozen_tet(), kInvalid);
  Vec3 nan = far;
  nan[1] = std::nan("");
  EXPECT_EQ(r.move(p, nan, MoveConstraint::interior()), Status::InvalidInput);
  EXPECT_EQ(r.move(-1, far, MoveConstraint::interior()), Status::InvalidInput);
  expect_identical(m, before);
  EXPECT_EQ(r.stats().status[Status::Applied], 0);
  EXPECT_EQ(r.stats().status.declined(), 5);
}

TEST(Reinsert, SlidingFanNeverBendsAcrossARidgeOfTheSameTag) {
  // x = 1 (tag 2) retagged as y = 0 (tag 3): one tag on two planes meeting
  // at the edge x = 1, y = 0. A point inserted on y = 0 next to that edge,
  // its cavity the ball of an edge vertex, sees a tag-3 component on both
  // planes; a fan from it over that component would cut the edge off (the
  // new triangles' normals turn by 20-70 deg). Applied or declined, every
  // tag-3 triangle stays in one of the two planes.
  Mesh m = generate_box(4);
  for (Index& t : m.tri2tag)
    if (t == 2) t = 3;
  const Mesh before = m;
  Reinserter r(m, ReinsertOptions{0.0, 50000, 64, false, 5.0});
  const Index v = lattice(4, 4, 0, 2);  // (1, 0, 0.5)
  const Status s = r.insert_seeded(m.ball(v), {0.9, 0.0, 0.55}, MoveConstraint::surface(3), nullptr);
  if (s != Status::Applied) expect_identical(m, before);
  expect_valid(m);
  for (Index k = 0; k < m.num_tris(); ++k) {
    if (m.tri2tag[k] != 3) continue;
    bool on_x = true, on_y = true;
    for (int i = 0; i < 3; ++i) {
      on_x &= std::abs(m.point(m.tri(k)[i])[0] - 1) < 1e-12;
      on_y &= std::abs(m.point(m.tri(k)[i])[1]) < 1e-12;
    }
    EXPECT_TRUE(on_x || on_y) << "triangle " << k << " bends across the edge (" << to_string(s) << ")";
  }
  // Away from the edge the same bound lets a point in.
  const Index u = lattice(4, 2, 0, 2);  // (0.5, 0, 0.5)
  EXPECT_EQ(r.insert_seeded(m.ball(u), {0.45, 0.0, 0.55}, MoveConstraint::surface(3), nullptr), Status::Applied);
  expect_valid(m);
}

TEST(Reinsert, InsertPointCreatesItsBall) {
  Mesh m = generate_box(3);
  const double vol = total_volume(m);
  Reinserter r(m);
  Index v = kInvalid;
  ASSERT_EQ(r.insert({0.41, 0.52, 0.37}, kInvalid, nullptr, &v), Status::Applied);
  EXPECT_EQ(v, m.num_verts() - 1);
  EXPECT_FALSE(m.ball(v).empty());
  EXPECT_NEAR(total_volume(m), vol, 1e-14);
  expect_valid(m);
  EXPECT_EQ(r.insert({1.5, 0.5, 0.5}, kInvalid), Status::Outside);
}
