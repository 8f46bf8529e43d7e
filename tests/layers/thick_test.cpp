// Thick layers at concave ridges and corners (issue 5): on the L-shaped step
// (tests/data/bl_step.geo, wall size 0.2) 20 layers at growth 1.3 are 1.26 x
// the wall size, so the columns of the floor and the step's walls meet at
// the concave ridges and merge. A merged point whose mean target lies
// behind an earlier layer element is tried at its columns' own targets
// (merge.cpp, insert_group), and the fictive extrusion predicts faces whose
// columns go in with different merged points in their insertion order.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "layer_test_util.hpp"
#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/hybrid.hpp"

using namespace lamina;

namespace {

struct ThickRun {
  LayerReport report;
  Index columns = 0, stopped = 0, merged = 0;
  Index sheared = 0;  // complete layer elements record_hybrids kept as tets (an inverted corner)
  bool valid_every_layer = true;
};

ThickRun run_case(const std::string& name, double h0, std::vector<Index> slides, bool multi, double growth = 1.3,
                  double merge_min_top_area = LayerOptions{}.merge_min_top_area) {
  Mesh m = test::gmsh_case(name);
  LayerOptions o;
  o.layers = 20;
  o.growth = growth;
  o.merge_min_top_area = merge_min_top_area;
  o.first_height = h0;
  o.wall_tags = {1};
  o.slide_tags = std::move(slides);
  o.merge_normals = true;
  o.multi_normals = multi;
  LayerBuilder b(m, o);
  ThickRun r;
  while (b.next_layer()) {
    const ValidityReport v = check_mesh(m);
    EXPECT_TRUE(v.ok()) << "layer " << b.stats().size() << ": " << v.summary();
    r.valid_every_layer &= v.ok();
  }
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();
  r.report = make_layer_report(m, b, o);
  // The hybrid output: every element written whole has no inverted corner.
  r.sheared = b.record_hybrids();
  for (const HybridElement& h : m.hybrids) {
    if (h.type == HybridType::Quad) continue;
    EXPECT_TRUE(hybrid_corners_consistent(m, h.type, h.verts.data())) << "layer " << h.layer;
  }
  const ValidityReport after = check_mesh(m);
  EXPECT_TRUE(after.ok()) << "after record_hybrids: " << after.summary();
  r.columns = static_cast<Index>(b.column_stops().size());
  for (ColumnStop s : b.column_stops()) r.stopped += s != ColumnStop::Active;
  for (const auto& s : b.stats()) r.merged += s.merged;
  return r;
}

}  // namespace

// Merged normals: the columns meeting at the concave ridges merge, and the
// merged points go in: at most 2 % of the columns stop (before the
// own-target retry and the order-aware prediction, 15 of 405 did; 1 before
// faces about to collapse merged too, 7 since: they are next to the
// concave corner, where the early merges meet in the last two layers,
// while the other cases and the multi-normal step lose fewer columns).
TEST(ThickLayers, StepMergedPointsGoInAtConcaveRidges) {
  const ThickRun r = run_case("bl_step", 4e-4, {3}, false);
  EXPECT_TRUE(r.valid_every_layer);
  EXPECT_TRUE(r.report.valid);
  EXPECT_GT(r.merged, 0) << "the layers are thicker than the wall cells: columns must merge";
  EXPECT_LE(r.stopped * 50, r.columns) << r.stopped << " of " << r.columns << " columns stopped";
  // The columns that merged still have every layer: mean layers near N.
  EXPECT_GT(r.report.coverage.at(1).mean_layers, 19.0);
}

// Multi-normals on the same case: split columns at the step's convex edges
// and gap cells; still valid after every layer, and fewer than 5 % of the
// columns stop (before: 45 of 465).
TEST(ThickLayers, StepMultiNormalsStayValidAndMostColumnsFinish) {
  const ThickRun r = run_case("bl_step", 4e-4, {3}, true);
  EXPECT_TRUE(r.valid_every_layer);
  EXPECT_TRUE(r.report.valid);
  EXPECT_GT(r.merged, 0);
  EXPECT_LT(r.stopped * 20, r.columns) << r.stopped << " of " << r.columns << " columns stopped";
}

// The cube body (tests/data/bl_cube.geo, wall size 0.25) with multi-normals:
// at layer 19 one column's target lay behind its neighbour's element of the
// same layer and it stopped. A column whose cavity needs a frozen tet is now
// tried at 0.75 and 0.5 of its step (the layer gets locally thinner there):
// every column has all 20 layers, valid after every layer.
TEST(ThickLayers, CubeColumnsThinInsteadOfStopping) {
  const ThickRun r = run_case("bl_cube", 5e-4, {}, true);
  EXPECT_TRUE(r.valid_every_layer);
  EXPECT_TRUE(r.report.valid);
  EXPECT_EQ(r.stopped, 0) << r.stopped << " of " << r.columns << " columns stopped";
  EXPECT_EQ(r.report.coverage.at(1).full_fraction, 1.0);
}

// Faces whose top would shrink below a fifth of their bottom merge one
// layer early (merge.cpp, shrinks). On the fins (tests/data/bl_fins.geo,
// wall size 0.12) 20 layers from h0 1e-3 are 1.6 x the wall size thick and
// close in at the fin-body junctions: without it 36 columns stopped there,
// with it 18.
TEST(ThickLayers, FinJunctionsLoseFewerColumnsWhenCollapsingFacesMergeEarly) {
  const ThickRun late = run_case("bl_fins", 1e-3, {}, true, 1.2, 0.0);
  const ThickRun early = run_case("bl_fins", 1e-3, {}, true, 1.2);
  EXPECT_TRUE(late.report.valid);
  EXPECT_TRUE(early.report.valid);
  EXPECT_GT(late.stopped, 20);
  EXPECT_LT(early.stopped * 3, late.stopped * 2) << early.stopped << " against " << late.stopped;
  EXPECT_GE(early.report.coverage.at(1).full_fraction, late.report.coverage.at(1).full_fraction);
  // Layers this thick shear a few prisms until a corner inverts (their tets
  // stay positive): those are written as tets (14 here).
  EXPECT_GT(early.sheared, 0);
}

// The step's four sides are one sliding tag on four planes. Mono-normal
// layers 2.5 x the wall size thick (40 layers of growth 1.3 from 0.01) climb
// the sides until a column's cavity on one side reaches the next side
// across the box's vertical edge: a fan of new side triangles from its
// point would bend across that edge, leaving an edge in three boundary
// triangles. The inserter bounds the turn of new sliding triangles (5 deg,
// LayerOptions::insert), so the column is declined there instead.
TEST(ThickLayers, SidePlanesOfOneTagStayPlanesAtTheBoxEdges) {
  Mesh m = test::gmsh_case("bl_step");
  LayerOptions o;
  o.layers = 40;
  o.growth = 1.3;
  o.first_height = 0.01;
  o.wall_tags = {1};
  o.slide_tags = {3};
  o.merge_normals = false;
  o.multi_normals = false;
  LayerBuilder b(m, o);
  while (b.next_layer()) {
    const ValidityReport v = check_mesh(m);
    ASSERT_TRUE(v.ok()) << "layer " << b.stats().size() << ": " << v.summary();
  }
  // Every side triangle lies in one of the four planes x, y = 0 or 4.
  for (Index k = 0; k < m.num_tris(); ++k) {
    if (m.tri2tag[k] != 3) continue;
    bool planar = false;
    for (int d = 0; d < 2; ++d)
      for (double side : {0.0, 4.0}) {
        bool on = true;
        for (int i = 0; i < 3; ++i) on &= std::abs(m.point(m.tri(k)[i])[d] - side) < 1e-9;
        planar |= on;
      }
    std::ostringstream where;
    for (int i = 0; i < 3; ++i)
      where << " (" << m.point(m.tri(k)[i])[0] << " " << m.point(m.tri(k)[i])[1] << " " << m.point(m.tri(k)[i])[2] << ")";
    EXPECT_TRUE(planar) << "side triangle " << k << where.str();
  }
}
