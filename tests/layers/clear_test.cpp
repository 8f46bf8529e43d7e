// Volume vertices in the next layer's way (clear.cpp): on a cylinder whose
// volume mesh grows fast off the wall (tests/data/bl_cyl.geo, wall size
// 0.1, 20 layers from h0 = 1e-3 at growth 1.3: 0.35 thick), the layers
// reach the first volume vertices off the wall, some of them on the
// symmetry plane. Moved out of the way first, every column gets its 20
// layers (without the move, 9 columns stopped: their cavities had to
// swallow such a vertex next to neighbours already extruded).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <vector>

#include "layer_test_util.hpp"
#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/generate.hpp"
#include "mesh/vec3.hpp"
#include "operators/reinsert.hpp"

using namespace lamina;

namespace {

// Every wall face still names a wall triangle with its columns' vertices
// (boundary triangles removed in sliding planes renumber others).
void expect_wall_faces_consistent(const Mesh& m, const LayerBuilder& b, Index wall_tag) {
  for (std::size_t f = 0; f < b.wall_tris().size(); ++f) {
    const Index t = b.wall_tris()[f];
    ASSERT_LT(t, m.num_tris()) << "wall face " << f;
    EXPECT_EQ(m.tri2tag[t], wall_tag) << "wall face " << f << " names triangle " << t;
    std::set<Index> tri(m.tri(t), m.tri(t) + 3), cols;
    for (Index c : b.face_columns()[f]) cols.insert(b.wall_verts()[c]);
    EXPECT_EQ(tri, cols) << "wall face " << f;
  }
}

}  // namespace

TEST(ClearBand, ThickLayersOnACylinderGetEveryColumn) {
  Mesh m = test::gmsh_case("bl_cyl");
  const LayerOptions o = test::cylinder_options();
  LayerBuilder b(m, o);
  Index cleared = 0;
  for (int k = 0; k < o.layers; ++k) {
    b.next_layer();
    const ValidityReport v = check_mesh(m);
    ASSERT_TRUE(v.ok()) << "layer " << k << ": " << v.summary();
    cleared += b.stats().back().cleared;
  }
  EXPECT_GT(cleared, 0);  // the layers did reach volume vertices
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c)
    EXPECT_EQ(b.column_layers()[c], o.layers) << "column " << c << ": " << to_string(b.column_stops()[c]);
  expect_wall_faces_consistent(m, b, 1);
  const LayerReport r = make_layer_report(m, b, o);
  EXPECT_TRUE(r.valid);
  EXPECT_GE(r.first_height_ratio.min, 0.95);
  ASSERT_EQ(r.coverage.count(1), 1u);
  EXPECT_DOUBLE_EQ(r.coverage.at(1).full_fraction, 1.0);
}

// The wall triangles moved to the end of the triangle list: removing a
// symmetry-plane triangle (fans re-cut there when columns and volume
// vertices slide) then moves a wall triangle into the freed slot.
void wall_last(Mesh& m, Index wall_tag) {
  std::vector<Index> order;
  for (int pass = 0; pass < 2; ++pass)
    for (Index k = 0; k < m.num_tris(); ++k)
      if ((m.tri2tag[k] == wall_tag) == (pass == 1)) order.push_back(k);
  std::vector<Index> verts, tags;
  for (Index k : order) {
    verts.insert(verts.end(), m.tri(k), m.tri(k) + 3);
    tags.push_back(m.tri2tag[k]);
  }
  m.tri2verts = verts;
  m.tri2tag = tags;
  m.build_adjacency();
}

// The record of triangle renames keeps the wall faces right through the
// layers, a vertex move before them that swallows side-face vertices
// (its fan replaces more triangles than it adds: the last triangles, the
// wall's here, are renumbered) and the hybrid re-cut (conform_hybrids
// removes and re-adds side triangles).
TEST(ClearBand, WallFacesFollowTriangleRenames) {
  Mesh m = generate_box(6);  // tags 1-6: x = 0, 1, y = 0, 1, z = 0, 1
  wall_last(m, 5);
  LayerOptions o;
  o.layers = 3;
  o.first_height = 0.01;
  o.wall_tags = {5};
  o.slide_tags = {1, 2, 3, 4};
  LayerBuilder b(m, o);
  // The side x = 0: its vertex nearest (0, 0.5, 0.5) goes to (0, 0.5, 0.2).
  Index w = kInvalid;
  for (Index v = 0; v < m.num_verts(); ++v)
    if (m.point(v)[0] == 0 && (w == kInvalid || dist(m.point(v), Vec3{0, 0.5, 0.5}) < dist(m.point(w), Vec3{0, 0.5, 0.5})))
      w = v;
  ASSERT_NE(w, kInvalid);
  const Index tris = m.num_tris();
  Reinserter r(m);
  ASSERT_EQ(r.move(w, Vec3{0, 0.5, 0.2}, MoveConstraint::surface(1), &b.frozen()), Status::Applied);
  ASSERT_LT(m.num_tris(), tris);  // it swallowed side vertices
  test::expect_valid(m);
  while (b.next_layer()) {
  }
  expect_wall_faces_consistent(m, b, 5);
  b.record_hybrids();
  expect_wall_faces_consistent(m, b, 5);
  test::expect_valid(m);
}

// Vertices moved in the symmetry plane keep its new triangles above 1
// degree: without that, several fell on one line of the plane and the volume
// outside K had tets of no volume (mean ratio 3.5e-21 on this case). Then
// the volume improvement after the last layer (improve_volume) raises the
// worst tet outside K and leaves K as it was.
//
// With h0 = 1.005e-3 (and on this case without offset levelling, level.cpp,
// at 1e-3) the worst tet outside K is flat on four column tops of the last
// layer, which no swap or move mends (0.017 deg; 0.25 deg). The improvement
// then splits it with a new vertex (split_tet_region): 4.5 and 4.8 deg.
class ClearBandImprove : public ::testing::TestWithParam<double> {};

TEST_P(ClearBandImprove, VolumeOutsideTheLayersHasNoFlatTetsAndGetsImproved) {
  const Mesh input = test::gmsh_case("bl_cyl");
  LayerOptions o = test::cylinder_options();
  o.first_height = GetParam();
  o.volume_target_mean_ratio = 0;  // no improvement
  Mesh plain = input;
  LayerBuilder bp(plain, o);
  bp.run();
  const LayerReport rp = make_layer_report(plain, bp, o);
  EXPECT_TRUE(rp.valid);
  EXPECT_EQ(rp.volume_improvement.passes, 0);
  EXPECT_GT(rp.volume_mean_ratio.min, 1e-4);

  o.volume_target_mean_ratio = 0.2;
  Mesh improved = input;
  LayerBuilder bi(improved, o);
  bi.run();
  const LayerReport ri = make_layer_report(improved, bi, o);
  EXPECT_TRUE(ri.valid);
  const ImproveStats& st = ri.volume_improvement;
  EXPECT_DOUBLE_EQ(st.worst_before, rp.volume_mean_ratio.min);
  EXPECT_DOUBLE_EQ(st.worst_after, ri.volume_mean_ratio.min);
  EXPECT_GT(ri.volume_mean_ratio.min, 10 * rp.volume_mean_ratio.min);
  EXPECT_GT(ri.volume_min_dihedral_deg.min, 2.0);
  EXPECT_LT(st.below_after * 10, st.below_before);
  // K is the same: every layer element has the same tets with the same vertices and points.
  ASSERT_EQ(bi.elements().size(), bp.elements().size());
  for (std::size_t e = 0; e < bi.elements().size(); ++e)
    for (int k = 0; k < 3; ++k) {
      const Index t = bi.elements()[e].tets[k];
      ASSERT_EQ(t, bp.elements()[e].tets[k]) << "element " << e;
      if (t == kInvalid) continue;
      for (int i = 0; i < 4; ++i) {
        ASSERT_EQ(improved.tet(t)[i], plain.tet(t)[i]) << "element " << e;
        EXPECT_EQ(improved.point(improved.tet(t)[i]), plain.point(plain.tet(t)[i])) << "element " << e;
      }
    }
  EXPECT_EQ(ri.coverage.at(1).full_fraction, rp.coverage.at(1).full_fraction);
  EXPECT_GT(st.insertions, 0);
}

INSTANTIATE_TEST_SUITE_P(FirstHeights, ClearBandImprove, ::testing::Values(1e-3, 1.005e-3));
