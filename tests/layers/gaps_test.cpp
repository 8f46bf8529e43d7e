// Layers fitted into gaps between walls that face each other (gaps.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "base/error.hpp"
#include "layer_test_util.hpp"
#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/generate.hpp"
#include "mesh/vec3.hpp"

using namespace lamina;

namespace {

constexpr double kGap = 0.2;  // the channel's height: walls z = 0 (tag 5) and z = kGap (tag 6)

Mesh channel() { return generate_box(8, 8, 4, {0, 0, 0}, {1, 1, kGap}); }

LayerOptions channel_options(double h0, std::vector<Index> walls = {5, 6}) {
  LayerOptions o;
  o.layers = 20;
  o.first_height = h0;
  o.growth = 1.2;
  o.wall_tags = std::move(walls);
  o.slide_tags = {1, 2, 3, 4};
  o.gap_fraction = 0.4;
  return o;
}

// Per column: its wall vertex's distance to its top.
struct Stack {
  double thickness;
  int layers;
  ColumnStop stop;
};

std::vector<Stack> run(Mesh& m, const LayerOptions& o, LayerReport* report = nullptr) {
  LayerBuilder b(m, o);
  while (b.next_layer()) test::expect_valid(m);
  test::expect_valid(m);
  std::vector<Stack> s;
  for (Index c = 0; c < static_cast<Index>(b.column_stops().size()); ++c) {
    const int k = b.column_layers()[c];
    s.push_back({dist(m.point(b.column_vertex(c, 0)), m.point(b.column_vertex(c, k))), k, b.column_stops()[c]});
  }
  if (report) *report = make_layer_report(m, b, o);
  return s;
}

}  // namespace

TEST(Gaps, ChannelStacksFitIntoTheirShareOfTheGapWithAllLayers) {
  // 20 layers from 0.002 at growth 1.2 are 0.37 thick: without fitting, the
  // two stacks meet after 13 layers (facing_test.cpp). Fitted, each side
  // gets all 20 layers within its 0.4 of the gap, the first height unchanged.
  Mesh m = channel();
  LayerOptions o = channel_options(0.002);
  LayerReport r;
  const std::vector<Stack> stacks = run(m, o, &r);
  for (const Stack& s : stacks) {
    EXPECT_EQ(s.layers, 20);
    EXPECT_EQ(s.stop, ColumnStop::Active);
    EXPECT_LE(s.thickness, o.gap_fraction * kGap * (1 + 1e-6));
    EXPECT_GT(s.thickness, 0.9 * o.gap_fraction * kGap);  // the gap is used, not wasted
  }
  EXPECT_EQ(r.gap_columns, static_cast<Index>(stacks.size()));
  EXPECT_LT(r.gap_min_growth, o.growth);
  EXPECT_GT(r.gap_min_growth, 1.0);
  EXPECT_NEAR(r.gap_min_thickness_ratio, o.gap_fraction * kGap / 0.3733, 0.01);
  EXPECT_NEAR(r.first_height_ratio.min, 1.0, 1e-6);
  EXPECT_NEAR(r.first_height_ratio.max, 1.0, 1e-6);
  EXPECT_EQ(r.column_stops.size(), 0u);
  // Each layer reports the fitted height asked of its columns beside the
  // nominal one: equal in layer 1, below it from then on.
  ASSERT_EQ(r.per_layer.size(), 20u);
  for (const LayerStats& s : r.per_layer) {
    EXPECT_NEAR(s.height_min, 0.002 * std::pow(r.gap_min_growth, s.layer), 1e-12);
    if (s.layer > 0) {
      EXPECT_LT(s.height_min, s.height);
    }
  }
}

TEST(Gaps, TooNarrowForNFirstHeightsStopsAtTheFittedThickness) {
  // 20 first heights of 0.006 (0.12) exceed 0.4 of the gap (0.08): growth 1
  // and 13 layers (0.078), then a gap-limit stop.
  Mesh m = channel();
  LayerReport r;
  for (const Stack& s : run(m, channel_options(0.006), &r)) {
    EXPECT_EQ(s.stop, ColumnStop::GapLimit);
    EXPECT_EQ(s.layers, 13);
    EXPECT_NEAR(s.thickness, 13 * 0.006, 1e-9);
  }
  EXPECT_EQ(r.gap_min_growth, 1.0);
  EXPECT_EQ(r.column_stops.count("gap-limit"), 1u);
}

TEST(Gaps, ThinningLayersStopAtTheFittedThickness) {
  // Growth 0.95 from 0.008: 20 layers are 0.103, over 0.4 of the gap
  // (0.08); lowering the growth further would make the layers vanish, so
  // the columns keep it and stop after 13 layers (0.0780).
  Mesh m = channel();
  LayerOptions o = channel_options(0.008);
  o.growth = 0.95;
  for (const Stack& s : run(m, o)) {
    EXPECT_EQ(s.stop, ColumnStop::GapLimit);
    EXPECT_EQ(s.layers, 13);
    EXPECT_LE(s.thickness, o.gap_fraction * kGap);
  }
}

TEST(Gaps, HalfChannelUnderASymmetryPlaneFillsTwiceTheFraction) {
  // Only z = 0 is a wall; z = kGap is a symmetry plane, which grows no
  // stack: the wall's stack gets 2 x 0.4 of the distance, all 20 layers.
  Mesh m = channel();
  LayerOptions o = channel_options(0.002, {5});
  o.slide_tags = {1, 2, 3, 4, 6};
  LayerReport r;
  for (const Stack& s : run(m, o, &r)) {
    EXPECT_EQ(s.layers, 20);
    EXPECT_LE(s.thickness, 2 * o.gap_fraction * kGap * (1 + 1e-6));
    EXPECT_GT(s.thickness, 0.9 * 2 * o.gap_fraction * kGap);
  }
  EXPECT_GT(r.gap_columns, 0);
  EXPECT_EQ(r.column_stops.size(), 0u);
}

TEST(Gaps, AWallFacingNothingWithinReachIsLeftAsItWas) {
  // Only z = 0 is a wall and its 8 layers (0.033) are far from the top
  // boundary: nothing to fit, the same mesh as with fitting off.
  Mesh fitted = channel(), plain = channel();
  LayerOptions o = channel_options(0.002, {5});
  o.layers = 8;
  LayerReport r;
  run(fitted, o, &r);
  o.gap_fraction = 0;
  run(plain, o);
  EXPECT_EQ(r.gap_columns, 0);
  for (const LayerStats& s : r.per_layer) EXPECT_EQ(s.height_min, s.height);
  EXPECT_EQ(fitted.vert2coords, plain.vert2coords);
  EXPECT_EQ(fitted.tet2verts, plain.tet2verts);
}

TEST(Gaps, RejectsAGapFractionOutOfRange) {
  for (double f : {-0.1, 0.6, std::nan("")}) {
    Mesh m = channel();
    LayerOptions o = channel_options(0.002);
    o.gap_fraction = f;
    EXPECT_THROW(LayerBuilder(m, o), Error) << f;
  }
}
