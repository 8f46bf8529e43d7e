// Offset levelling (level.cpp): on a curved wall the most-normal steps
// offset each face by different amounts at its three columns, so the tops
// tilt and the next layer's least possible skew grows above the wall's.
// Levelling lengthens the steps of smooth columns (at most 5 %, never below
// the height) so that growth is smaller, keeps the first layer as it is and
// the mesh valid after every layer.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "layer_test_util.hpp"
#include "layers/layers.hpp"
#include "layers/skew.hpp"
#include "mesh/vec3.hpp"

using namespace lamina;

namespace {

// bl_cyl: the cylinder of the clear-band tests (0.35 thick on a wall of
// size 0.1), without the volume improvement.
LayerOptions cylinder_options(int level_passes) {
  LayerOptions o = test::cylinder_options();
  o.level_passes = level_passes;
  o.volume_target_mean_ratio = 0;
  return o;
}

struct LevelRun {
  double growth = 0;                // largest least-possible skew above the column's wall bound (deg)
  Index levelled = 0;
  std::vector<double> first, last;  // per column: the first and the last layer's step length
  std::vector<double> stack;        // per column: the whole stack's length
};

LevelRun run_cylinder(const Mesh& input, int level_passes) {
  Mesh m = input;
  LayerBuilder b(m, cylinder_options(level_passes));
  while (b.next_layer()) test::expect_valid(m);
  test::expect_valid(m);
  LevelRun r;
  const std::vector<double> bound = wall_skew_bounds(m, b);
  for (const LateralEdgeSkew& e : lateral_edge_skews(m, b)) r.growth = std::max(r.growth, e.least_deg - bound[e.column]);
  for (const LayerStats& s : b.stats()) r.levelled += s.levelled;
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c) {
    const int n = b.column_layers()[c];
    EXPECT_EQ(n, 20) << "column " << c;
    if (n < 2) continue;
    auto length = [&](int k0, int k1) { return norm(sub(m.point(b.column_vertex(c, k1)), m.point(b.column_vertex(c, k0)))); };
    r.first.push_back(length(0, 1));
    r.last.push_back(length(n - 1, n));
    r.stack.push_back(length(0, n));
  }
  return r;
}

}  // namespace

TEST(Level, TiltGrowsLessAndHeightsStay) {
  const Mesh input = test::gmsh_case("bl_cyl");
  const LevelRun plain = run_cylinder(input, 0), level = run_cylinder(input, 3);
  EXPECT_EQ(plain.levelled, 0);
  EXPECT_GT(level.levelled, 0);
  // Measured: 0.500 deg without levelling, 0.417 with it.
  EXPECT_LT(level.growth, plain.growth - 0.05) << plain.growth << " -> " << level.growth;
  ASSERT_EQ(level.first.size(), plain.first.size());
  for (std::size_t c = 0; c < plain.first.size(); ++c) {
    // The first layer is not levelled: the requested first height.
    EXPECT_DOUBLE_EQ(level.first[c], plain.first[c]) << "column " << c;
    // Each levelled step is at most 5 % longer than the step inserted: the
    // stacks stay within 5 % of the unlevelled ones.
    EXPECT_LE(level.stack[c], 1.05 * plain.stack[c] + 1e-12) << "column " << c;
    EXPECT_GE(level.stack[c], 0.95 * plain.stack[c]) << "column " << c;
  }
}

TEST(Level, PassesOutOfRangeAreRefused) {
  Mesh m = test::gmsh_case("bl_cyl");
  LayerOptions o = cylinder_options(-1);
  EXPECT_THROW(LayerBuilder(m, o), Error);
  o.level_passes = 101;
  EXPECT_THROW(LayerBuilder(m, o), Error);
}
