// Vertex classification on generated and hand-made meshes.
#include "mesh/classify.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "base/error.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"

namespace lamina {
namespace {

// Vertex of a Kuhn box of n cubes per direction over [0,1]^3 at lattice (i,j,k).
Index find_vertex(const Mesh& m, const Vec3& p) {
  for (Index v = 0; v < m.num_verts(); ++v) {
    const Vec3 q = m.point(v);
    if (std::abs(q[0] - p[0]) < 1e-12 && std::abs(q[1] - p[1]) < 1e-12 && std::abs(q[2] - p[2]) < 1e-12) return v;
  }
  return kInvalid;
}

TEST(Classify, BoxCountsMatchTheLattice) {
  for (int n : {1, 2, 4}) {
    Mesh m = generate_box(n);
    classify_vertices(m);
    const ClassCounts c = count_classes(m);
    EXPECT_EQ(c.corner, 8) << "n=" << n;
    EXPECT_EQ(c.ridge, 12 * (n - 1)) << "n=" << n;
    EXPECT_EQ(c.surface, 6 * (n - 1) * (n - 1)) << "n=" << n;
    EXPECT_EQ(c.interior, (n - 1) * (n - 1) * (n - 1)) << "n=" << n;
    EXPECT_EQ(c.unknown, 0);
  }
  Mesh m = generate_box(4);
  classify_vertices(m);
  EXPECT_EQ(m.vert2class[find_vertex(m, {0, 0, 0})], VertexClass::Corner);
  EXPECT_EQ(m.vert2class[find_vertex(m, {0.5, 0, 0})], VertexClass::Ridge);
  EXPECT_EQ(m.vert2class[find_vertex(m, {0.5, 0.5, 0})], VertexClass::Surface);
  EXPECT_EQ(m.vert2class[find_vertex(m, {0.5, 0.5, 0.5})], VertexClass::Interior);
  // 12 box edges of n segments each.
  EXPECT_EQ(ridge_edges(m).size(), 12u * 4u);
}

// A ball: subdivided icosahedron projected to radius 1, coned to the centre.
Mesh make_ball(int levels) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> pts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<Index, 3>> faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                             {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                             {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                             {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index b) {
      auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      pts.push_back({(pts[a][0] + pts[b][0]) / 2, (pts[a][1] + pts[b][1]) / 2, (pts[a][2] + pts[b][2]) / 2});
      return mid[key] = static_cast<Index>(pts.size() - 1);
    };
    std::vector<std::array<Index, 3>> next;
    for (const auto& f : faces) {
      Index ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces = next;
  }
  Mesh m;
  for (auto& p : pts) {
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    m.add_vertex({p[0] / r, p[1] / r, p[2] / r});
  }
  const Index centre = m.add_vertex({0, 0, 0});
  // Icosahedron faces above are counter-clockwise seen from outside.
  for (const auto& f : faces) {
    m.add_tet(centre, f[0], f[1], f[2], 1);
    m.add_tri(f[0], f[1], f[2], 3);
  }
  m.build_adjacency();
  return m;
}

TEST(Classify, SingleTagSphereIsAllSurface) {
  Mesh m = make_ball(2);
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  classify_vertices(m);
  const ClassCounts c = count_classes(m);
  EXPECT_EQ(c.surface, m.num_verts() - 1);
  EXPECT_EQ(c.interior, 1);
  EXPECT_EQ(c.ridge + c.corner, 0);
  EXPECT_TRUE(ridge_edges(m).empty());
  // A feature angle below the facet angles makes every edge a ridge.
  ClassifyOptions sharp;
  sharp.feature_angle_deg = 1.0;
  classify_vertices(m, sharp);
  EXPECT_EQ(count_classes(m).surface, 0);
}

// An L-shaped block (one surface tag): [0,1]^3 minus the quarter x > 1/2, z > 1/2.
Mesh make_bent_block(int n) {
  const Mesh box = generate_box(n);
  Mesh m;
  for (Index v = 0; v < box.num_verts(); ++v) m.add_vertex(box.point(v));
  for (Index t = 0; t < box.num_tet_slots(); ++t) {
    Vec3 c{0, 0, 0};
    for (int i = 0; i < 4; ++i)
      for (int d = 0; d < 3; ++d) c[d] += box.point(box.tet(t)[i])[d] / 4;
    if (c[0] > 0.5 && c[2] > 0.5) continue;
    m.add_tet(box.tet(t)[0], box.tet(t)[1], box.tet(t)[2], box.tet(t)[3], 1);
  }
  m.build_adjacency();
  close_boundary(m, [](const Vec3&) { return Index{1}; });
  m.compact();
  return m;
}

TEST(Classify, FoldInsideOneTagIsARidgeByFeatureAngle) {
  Mesh m = make_bent_block(4);
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  classify_vertices(m);
  // The re-entrant fold x = z = 1/2: inner vertices Ridge, its ends Corner.
  for (double y : {0.25, 0.5, 0.75}) {
    const Index v = find_vertex(m, {0.5, y, 0.5});
    ASSERT_NE(v, kInvalid);
    EXPECT_EQ(m.vert2class[v], VertexClass::Ridge) << "y=" << y;
  }
  EXPECT_EQ(m.vert2class[find_vertex(m, {0.5, 0, 0.5})], VertexClass::Corner);
  EXPECT_EQ(m.vert2class[find_vertex(m, {0.25, 0.5, 0})], VertexClass::Surface);
  EXPECT_EQ(m.vert2class[find_vertex(m, {0.25, 0.5, 1})], VertexClass::Surface);
  // 90-degree folds are below a 100-degree feature angle and there is one
  // tag: no ridge at all.
  ClassifyOptions blunt;
  blunt.feature_angle_deg = 100;
  classify_vertices(m, blunt);
  EXPECT_EQ(m.vert2class[find_vertex(m, {0.5, 0.5, 0.5})], VertexClass::Surface);
  EXPECT_EQ(m.vert2class[find_vertex(m, {0, 0, 0})], VertexClass::Surface);
  EXPECT_EQ(count_classes(m).ridge + count_classes(m).corner, 0);
}

TEST(Classify, FeatureEdgesMakeRidgesEndsAndConePoints) {
  Mesh m = generate_box(4);
  // A chain on the face z = 0: (0.25,0.25) - (0.5,0.25) - (0.75,0.25) - (0.75,0.5).
  const Index a = find_vertex(m, {0.25, 0.25, 0}), b = find_vertex(m, {0.5, 0.25, 0}),
              c = find_vertex(m, {0.75, 0.25, 0}), d = find_vertex(m, {0.75, 0.5, 0});
  m.add_edge(a, b, 1);
  m.add_edge(b, c, 1);
  m.add_edge(c, d, 1);
  classify_vertices(m);
  EXPECT_EQ(m.vert2class[a], VertexClass::Corner);  // a ridge end
  EXPECT_EQ(m.vert2class[b], VertexClass::Ridge);   // straight through
  EXPECT_EQ(m.vert2class[c], VertexClass::Corner);  // turns by 90 degrees
  EXPECT_EQ(m.vert2class[d], VertexClass::Corner);
  ClassifyOptions no_edges;
  no_edges.use_feature_edges = false;
  classify_vertices(m, no_edges);
  EXPECT_EQ(m.vert2class[b], VertexClass::Surface);
}

TEST(Classify, OverridesApplyLastAndAreChecked) {
  Mesh m = generate_box(3);
  const Index s = find_vertex(m, {1.0 / 3, 1.0 / 3, 0});
  const Index r = find_vertex(m, {1.0 / 3, 0, 0});
  ASSERT_NE(s, kInvalid);
  ClassifyOptions o;
  o.overrides = {{s, VertexClass::Corner}, {r, VertexClass::Surface}};
  classify_vertices(m, o);
  EXPECT_EQ(m.vert2class[s], VertexClass::Corner);
  EXPECT_EQ(m.vert2class[r], VertexClass::Surface);
  const ClassCounts c = count_classes(m);
  EXPECT_EQ(c.corner, 9);
  EXPECT_EQ(c.ridge, 12 * 2 - 1);
  o.overrides = {{m.num_verts(), VertexClass::Corner}};
  EXPECT_THROW(classify_vertices(m, o), Error);
}

TEST(Classify, DeadVerticesStayDead) {
  Mesh m = generate_box(2);
  const Index extra = m.add_vertex({5, 5, 5});  // no tet uses it
  m.vert2class[0] = VertexClass::Dead;
  classify_vertices(m);
  EXPECT_EQ(m.vert2class[0], VertexClass::Dead);
  EXPECT_EQ(m.vert2class[extra], VertexClass::Unknown);
}

}  // namespace
}  // namespace lamina
