// Columns declined on the layers of a wall that faces them (facing.cpp):
// a channel whose two walls are closer than their two layer stacks, with
// the gap fitting (gaps.cpp, gaps_test.cpp) off so that the stacks meet.
#include <gtest/gtest.h>

#include "layer_test_util.hpp"
#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/generate.hpp"

using namespace lamina;

namespace {

constexpr double kGap = 0.2;  // the channel's height

// 20 layers of growth 1.2 from 0.002 are 0.37 thick, so those of the two
// walls meet at the mid-plane z = 0.1 after about 13 layers.
struct ChannelRun {
  Index columns = 0, facing = 0, other_stops = 0;
  int fewest_layers = 1 << 30;
  bool crossed_mid_plane = false;
  LayerReport report;
};

ChannelRun run_channel(std::vector<Index> walls, std::vector<Index> slides) {
  Mesh m = generate_box(8, 8, 4, {0, 0, 0}, {1, 1, kGap});
  LayerOptions o;
  o.layers = 20;
  o.first_height = 0.002;
  o.growth = 1.2;
  o.wall_tags = std::move(walls);
  o.slide_tags = std::move(slides);
  o.gap_fraction = 0;
  LayerBuilder b(m, o);
  while (b.next_layer()) test::expect_valid(m);
  test::expect_valid(m);
  ChannelRun r;
  r.columns = static_cast<Index>(b.column_stops().size());
  for (Index c = 0; c < r.columns; ++c) {
    const ColumnStop s = b.column_stops()[c];
    r.facing += s == ColumnStop::FacingLayers;
    r.other_stops += s != ColumnStop::FacingLayers && s != ColumnStop::Active;
    const int k = b.column_layers()[c];
    r.fewest_layers = std::min(r.fewest_layers, k);
    const double z0 = m.point(b.column_vertex(c, 0))[2], z = m.point(b.column_vertex(c, k))[2];
    r.crossed_mid_plane |= z0 < 0.5 * kGap ? z > 0.5 * kGap : z < 0.5 * kGap;
  }
  r.report = make_layer_report(m, b, o);
  return r;
}

}  // namespace

TEST(Facing, ChannelColumnsStopWhereTheTwoStacksMeet) {
  const ChannelRun r = run_channel({5, 6}, {1, 2, 3, 4});
  ASSERT_GT(r.columns, 0);
  // Nearly every column of both walls is declined on the other wall's
  // layers, and says so (all 162 here; on an unstructured channel a few
  // are declined on their own neighbours' layers of the same step first).
  EXPECT_GE(r.facing, r.columns * 9 / 10) << r.facing << " of " << r.columns;
  EXPECT_EQ(r.report.column_stops.count("meets-facing-layers"), 1u);
  EXPECT_EQ(r.report.column_stops.at("meets-facing-layers"), r.facing);
  // They went as far as the gap allows (13 layers are 0.097 thick) and no
  // column crossed the mid-plane into the other stack's half.
  EXPECT_GE(r.fewest_layers, 10);
  EXPECT_FALSE(r.crossed_mid_plane);
}

TEST(Facing, OneWallFacingAPlainBoundaryIsNotFacingLayers) {
  // Only z = 0 is a wall: its columns reach the top boundary (not a wall,
  // not a sliding plane) and stop there for another reason.
  const ChannelRun r = run_channel({5}, {1, 2, 3, 4});
  EXPECT_EQ(r.facing, 0);
  EXPECT_GT(r.other_stops, 0);
}
