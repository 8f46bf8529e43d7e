// Merged normals at a closed (concave) ridge: the paper's Fig. 10 case, two
// faces of a cube growing layers into it.
#include <gtest/gtest.h>

#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"

using namespace lamina;

namespace {

// Walls x = 0 (tag 1) and z = 0 (tag 5) meet at a concave ridge; the other
// faces slide. Ten cells across: the layers' total height (0.2) exceeds the
// width of the cells next to the ridge (0.1), so mono-normals cross.
LayerOptions ridge_options(bool merge) {
  LayerOptions o;
  o.layers = 6;
  o.first_height = 0.02;
  o.growth = 1.2;
  o.wall_tags = {1, 5};
  o.slide_tags = {2, 3, 4, 6};
  o.merge_normals = merge;
  return o;
}

struct RidgeRun {
  LayerReport report;
  Index merged = 0, stopped = 0;
};

RidgeRun run_ridge(bool merge) {
  Mesh m = generate_box(10);
  const LayerOptions o = ridge_options(merge);
  LayerBuilder b(m, o);
  while (b.next_layer()) {
    const ValidityReport v = check_mesh(m);
    EXPECT_TRUE(v.ok()) << v.summary();
  }
  RidgeRun r;
  r.report = make_layer_report(m, b, o);
  for (const auto& s : b.stats()) r.merged += s.merged;
  for (const auto& [why, n] : r.report.column_stops) r.stopped += n;
  return r;
}

}  // namespace

TEST(MergedNormals, ConcaveRidgeMergesInsteadOfStopping) {
  const RidgeRun mono = run_ridge(false), merged = run_ridge(true);
  EXPECT_TRUE(mono.report.valid);
  EXPECT_TRUE(merged.report.valid);
  EXPECT_EQ(mono.merged, 0);
  EXPECT_GT(merged.merged, 0) << "crossing normals at the ridge must be merged";
  // Merging keeps the ridge columns going where mono-normals stop.
  EXPECT_LT(merged.stopped, mono.stopped);
  EXPECT_GE(merged.report.coverage.at(5).mean_layers, mono.report.coverage.at(5).mean_layers);
}
