// A new point on a ridge of two sliding surfaces (a layer column at the
// corner of a wall and two symmetry planes) may pass a mesh vertex of that
// ridge: the vertex is swallowed, the ridge stays the same line
// (Reinserter::on_ridge_line, make_plan's feature check).
#include <gtest/gtest.h>

#include <cmath>

#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/check.hpp"
#include "mesh/classify.hpp"
#include "mesh/generate.hpp"

using namespace lamina;

namespace {

// Unit box, cells graded in z (z -> z^2): the first vertex above the wall
// z = 0 sits at 1/16, below the layers' total height.
Mesh graded_box(bool classify) {
  Mesh m = generate_box(4);
  for (Index v = 0; v < m.num_verts(); ++v) {
    Vec3 p = m.point(v);
    p[2] = p[2] * p[2];
    m.set_point(v, p);
  }
  if (classify) classify_vertices(m);
  return m;
}

LayerOptions wall_options() {
  LayerOptions o;
  o.layers = 4;
  o.first_height = 0.02;
  o.growth = 1.2;  // total 0.107 > 1/16
  o.wall_tags = {5};
  o.slide_tags = {1, 2, 3, 4};
  return o;
}

bool on_box_edge(const Vec3& p) {
  auto at_side = [](double x) { return x == 0.0 || x == 1.0; };
  return at_side(p[0]) && at_side(p[1]);
}

}  // namespace

// classify: vertices carry their feature class (ridge vertices may only
// disappear on the line of a new ridge point); otherwise all are interior.
void pass_ridge_vertices(bool classify) {
  Mesh m = graded_box(classify);
  ASSERT_TRUE(check_mesh(m).ok());
  // The vertices of the four vertical box edges just above the wall.
  std::vector<Index> passed;
  for (Index v = 0; v < m.num_verts(); ++v)
    if (on_box_edge(m.point(v)) && m.point(v)[2] == 1.0 / 16) passed.push_back(v);
  ASSERT_EQ(passed.size(), 4u);
  if (classify) {
    for (Index v : passed) ASSERT_EQ(m.vert2class[v], VertexClass::Ridge);
  }

  const LayerOptions o = wall_options();
  LayerBuilder b(m, o);
  while (b.next_layer()) {
    const ValidityReport r = check_mesh(m);
    ASSERT_TRUE(r.ok()) << r.summary();
  }
  const LayerReport report = make_layer_report(m, b, o);
  EXPECT_TRUE(report.valid);
  EXPECT_EQ(report.coverage.at(5).full_fraction, 1.0);
  EXPECT_TRUE(report.column_stops.empty());
  int corners = 0;
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c) {
    if (!on_box_edge(m.point(b.wall_verts()[c]))) continue;
    ++corners;
    EXPECT_EQ(b.column_layers()[c], o.layers);
    for (int k = 1; k <= b.column_layers()[c]; ++k) {
      const Vec3 p = m.point(b.column_vertex(c, k));
      EXPECT_TRUE(on_box_edge(p)) << "column " << c << " layer " << k << " left its edge";
    }
  }
  EXPECT_EQ(corners, 4);
  for (Index v : passed) EXPECT_FALSE(m.vert_alive(v) && m.vert2tet[v] != kInvalid) << "ridge vertex " << v;
}

TEST(RidgeLine, CornerColumnsPassTheRidgeVerticesOfTheirEdge) { pass_ridge_vertices(false); }

TEST(RidgeLine, CornerColumnsPassClassifiedRidgeVertices) { pass_ridge_vertices(true); }
