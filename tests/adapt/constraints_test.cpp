// Move constraints from the vertex classification.
#include "adapt/constraints.hpp"

#include <gtest/gtest.h>

#include "mesh/classify.hpp"
#include "mesh/generate.hpp"

namespace lamina {
namespace {

Index find_vertex(const Mesh& m, const Vec3& p) {
  for (Index v = 0; v < m.num_verts(); ++v)
    if (m.point(v) == p) return v;
  return kInvalid;
}

TEST(Constraints, BoxVerticesGetTheirTags) {
  Mesh m = generate_box(2);
  classify_vertices(m);
  const auto c = vertex_constraints(m);
  ASSERT_EQ(static_cast<Index>(c.size()), m.num_verts());
  const MoveConstraint centre = c[find_vertex(m, {0.5, 0.5, 0.5})];
  EXPECT_EQ(centre.motion, Motion::Interior);
  const MoveConstraint bottom = c[find_vertex(m, {0.5, 0.5, 0})];
  EXPECT_EQ(bottom.motion, Motion::Surface);
  EXPECT_EQ(bottom.tag, 5);
  const MoveConstraint edge = c[find_vertex(m, {0.5, 0, 0})];  // ymin (3) and zmin (5)
  EXPECT_EQ(edge.motion, Motion::Ridge);
  EXPECT_EQ(edge.tag, 3);
  EXPECT_EQ(edge.tag2, 5);
  EXPECT_EQ(c[find_vertex(m, {0, 0, 0})].motion, Motion::Corner);
}

TEST(Constraints, FeatureRidgeInsideOneTagSlidesOnThatTag) {
  Mesh m = generate_box(4);
  const Index a = find_vertex(m, {0.25, 0.5, 0}), b = find_vertex(m, {0.5, 0.5, 0}),
              c = find_vertex(m, {0.75, 0.5, 0});
  m.add_edge(a, b, 1);
  m.add_edge(b, c, 1);
  classify_vertices(m);
  const auto k = vertex_constraints(m);
  EXPECT_EQ(k[b].motion, Motion::Ridge);
  EXPECT_EQ(k[b].tag, 5);
  EXPECT_EQ(k[b].tag2, 5);
  EXPECT_EQ(k[a].motion, Motion::Corner);
  // Unclassified vertices never move.
  m.vert2class.assign(m.num_verts(), VertexClass::Unknown);
  for (const auto& x : vertex_constraints(m)) EXPECT_EQ(x.motion, Motion::Corner);
}

}  // namespace
}  // namespace lamina
