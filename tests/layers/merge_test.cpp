// Merged normals at a closed (concave) ridge: the paper's Fig. 10 case, two
// faces of a cube growing layers into it.
#include <gtest/gtest.h>

#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/vec3.hpp"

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

namespace {

// The paper's Fig. 10: the surface is adapted to the layers, cells shrinking
// towards the concave ridge (x, z -> x^2, z^2: first cells 0.01 wide), so the
// ridge column and its neighbours cross within a few layers.
struct AdaptedRun {
  LayerReport report;
  std::vector<int> column_layers;
  Index merged_points = 0, prisms = 0, merged_elements = 0, unstructured = 0;
};

AdaptedRun run_adapted(bool merge) {
  Mesh m = generate_box(10);
  for (Index v = 0; v < m.num_verts(); ++v) {
    Vec3 p = m.point(v);
    p[0] *= p[0];
    p[2] *= p[2];
    m.set_point(v, p);
  }
  LayerOptions o = ridge_options(merge);
  o.first_height = 0.003;  // 6 layers: 0.030 in total, three times the first cell
  LayerBuilder b(m, o);
  while (b.next_layer()) {
    const ValidityReport v = check_mesh(m);
    EXPECT_TRUE(v.ok()) << v.summary();
  }
  AdaptedRun r;
  r.report = make_layer_report(m, b, o);
  r.column_layers = b.column_layers();
  for (const auto& s : b.stats()) r.merged_points += s.merged;
  for (const auto& e : b.elements()) {
    if (e.merged) ++r.merged_elements;
    else if (!e.is_tet && e.type == HybridType::Prism) ++r.prisms;
    else ++r.unstructured;  // a pyramid or tet where a column stopped
  }
  return r;
}

}  // namespace

TEST(MergedNormals, AdaptedConcaveRidgeGivesStructuredColumns) {
  const AdaptedRun merged = run_adapted(true);
  EXPECT_TRUE(merged.report.valid);
  EXPECT_GT(merged.merged_points, 0);
  // Every column, on the walls and along the sliding planes, reaches all
  // layers; every layer element is a prism or a collapsed prism of merged
  // columns (the structured corner of Fig. 10), none a stop's pyramid or tet.
  EXPECT_TRUE(merged.report.column_stops.empty());
  for (int layers : merged.column_layers) EXPECT_EQ(layers, 6);
  EXPECT_GT(merged.merged_elements, 0);
  EXPECT_EQ(merged.unstructured, 0);
  EXPECT_GT(merged.prisms, 10 * merged.merged_elements);
}

TEST(MergedNormals, AdaptedConcaveRidgeStopsColumnsWithoutMerging) {
  const AdaptedRun mono = run_adapted(false);  // mono-normal with direction smoothing
  EXPECT_TRUE(mono.report.valid);
  EXPECT_EQ(mono.merged_points, 0);
  EXPECT_FALSE(mono.report.column_stops.empty());
  EXPECT_GT(mono.unstructured, 0);
}
