// layers/skew: the least possible column skew, and the report's skew above it.
#include "layers/skew.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "layer_test_util.hpp"
#include "layers/features.hpp"
#include "layers/report.hpp"
#include "mesh/vec3.hpp"

using namespace lamina;
using lamina::test::expect_valid;
using lamina::test::gmsh_case;

namespace {

double deg(double rad) { return rad * 180.0 / M_PI; }

Vec3 unit_of(double x, double y, double z) { return unit(Vec3{x, y, z}); }

double least(const std::vector<Vec3>& normals, const std::vector<Vec3>& planes = {}) {
  bool ok = false;
  const double d = least_skew_deg(normals, planes, &ok);
  EXPECT_TRUE(ok);
  return d;
}

// Layers on wall tag 1 with the given sliding tags.
LayerOptions wall_options(int layers, double h0, double growth, std::vector<Index> slide = {}) {
  LayerOptions o;
  o.layers = layers;
  o.first_height = h0;
  o.growth = growth;
  o.wall_tags = {1};
  o.slide_tags = std::move(slide);
  return o;
}

}  // namespace

TEST(LeastSkew, RidgesAndCornersInSpace) {
  EXPECT_NEAR(least({unit_of(0, 0, 1)}), 0.0, 1e-6);
  EXPECT_NEAR(least({unit_of(1, 0, 0), unit_of(0, 1, 0)}), 45.0, 1e-6);  // a 90 deg ridge
  // The concave trihedral corner of an L-step: acos(1 / sqrt 3).
  EXPECT_NEAR(least({unit_of(1, 0, 0), unit_of(0, 1, 0), unit_of(0, 0, 1)}), deg(std::acos(1 / std::sqrt(3.0))), 1e-6);
  // A saddle: the normals surround the origin, no direction sees them all.
  bool ok = true;
  least_skew_deg({unit_of(1, 0, 0.1), unit_of(-1, 0, 0.1), unit_of(0, 1, -0.1), unit_of(0, -1, -0.1)}, {}, &ok);
  EXPECT_FALSE(ok);
  least_skew_deg({}, {}, &ok);
  EXPECT_FALSE(ok);
}

// A swept leading edge at a symmetry plane y = 0: its normal leans 30 deg
// out of the plane, so a column in the plane has at least 30 deg of skew,
// although the face alone allows none.
TEST(LeastSkew, ASlidingColumnIsBoundWithinItsPlane) {
  const Vec3 n = unit_of(-std::cos(M_PI / 6), std::sin(M_PI / 6), 0);
  EXPECT_NEAR(least({n}), 0.0, 1e-6);
  EXPECT_NEAR(least({n}, {unit_of(0, 1, 0)}), 30.0, 1e-6);
  // Two faces of a roof meeting on the plane: the best in-plane direction
  // is where their angles cross (z, by symmetry), not at either face's
  // projection. (normals_test checks the in-plane optimum against sampling.)
  const Vec3 a = unit_of(1, 0.3, 1), b = unit_of(-1, 0.3, 1), y = unit_of(0, 1, 0);
  EXPECT_NEAR(least({a, b}, {y}), deg(std::acos(1 / std::sqrt(2.09))), 1e-6);
  EXPECT_GT(least({a, b}, {y}), least({a, b}) + 1.0);
  // On two planes the column runs along their line.
  EXPECT_NEAR(least({unit_of(0.6, 0, 0.8)}, {unit_of(1, 0, 0), unit_of(0, 1, 0)}), deg(std::acos(0.8)), 1e-6);
}

// The L-step (tests/data/bl_step.geo) at the settings: the largest
// skew is the concave corner's 54.7 deg, and every lateral edge is within
// 1 deg of the least its bases allow. Thick layers (growth 1.3) lean the
// columns next to merged points well beyond it: the measure sees that.
TEST(LayerReportSkew, StepColumnsSitAtTheirBoundUnlessThickLayersMerge) {
  for (double growth : {1.2, 1.3}) {
    SCOPED_TRACE(growth);
    Mesh m = gmsh_case("bl_step");
    const LayerOptions o = wall_options(20, 4e-4, growth, {3});
    LayerBuilder b(m, o);
    b.run();
    expect_valid(m);
    const LayerReport r = make_layer_report(m, b, o);
    ASSERT_GT(r.column_skew_excess_deg.count, 0);
    EXPECT_EQ(r.column_skew_excess_deg.count, r.column_skew_least_deg.count);
    EXPECT_GE(r.column_skew_excess_deg.min, 0.0);
    // The concave corner is one sector: the wall itself forces its 54.7 deg.
    EXPECT_NEAR(r.column_skew_wall_bound_deg.max, deg(std::acos(1 / std::sqrt(3.0))), 0.5);
    if (growth == 1.2) {
      EXPECT_NEAR(r.column_skew_deg.max, deg(std::acos(1 / std::sqrt(3.0))), 0.5);
      EXPECT_NEAR(r.column_skew_least_deg.max, r.column_skew_deg.max, 1.0);
      EXPECT_LE(r.column_skew_excess_deg.max, 1.0);
      EXPECT_LE(r.column_skew_above_wall_bound_deg.max, 1.0);
    } else {
      EXPECT_GT(r.column_skew_excess_deg.max, 10.0);
    }
  }
}

// The bl_cube body: every ridge and corner is open, so split columns can
// stand square on each face (wall bound 0). Mono-normal columns follow the
// bisectors, at their own faces' bound but 54.7 deg above the wall's;
// multi-normal columns are at both.
TEST(LayerReportSkew, CubeMonoNormalsAreAboveWhatSplitColumnsReach) {
  for (bool multi : {false, true}) {
    SCOPED_TRACE(multi ? "multi" : "mono");
    Mesh m = gmsh_case("bl_cube");
    LayerOptions o = wall_options(3, 5e-4, 1.2);
    o.multi_normals = multi;
    o.merge_normals = multi;
    LayerBuilder b(m, o);
    b.run();
    expect_valid(m);
    const std::vector<double> bound = wall_skew_bounds(m, b);
    ASSERT_EQ(bound.size(), b.wall_verts().size());
    for (double x : bound) EXPECT_NEAR(x, 0.0, 1e-3);
    const LayerReport r = make_layer_report(m, b, o);
    EXPECT_LE(r.column_skew_excess_deg.max, 1e-3);
    EXPECT_NEAR(r.column_skew_wall_bound_deg.max, 0.0, 1e-3);
    if (multi) {
      EXPECT_LE(r.column_skew_above_wall_bound_deg.max, 1e-3);
    } else {
      EXPECT_NEAR(r.column_skew_above_wall_bound_deg.max, deg(std::acos(1 / std::sqrt(3.0))), 0.1);
      EXPECT_NEAR(r.column_skew_least_deg.max, deg(std::acos(1 / std::sqrt(3.0))), 0.1);
    }
  }
}

// Issue 5's sharp cases at its settings (N = 20, growth 1.2, multi-normals;
// meshes and first heights as benchmarks/sharp_cases.sh): every prism
// lateral edge meets the skew targets as the closing notes propose to
// restate them, max(45, b + 1) deg at ridges and corners and max(10, b + 1)
// on smooth parts, with b its wall vertex's bound (wall_skew_bounds).
TEST(LayerReportSkew, SharpCasesMeetTheRestatedTargets) {
  struct Case {
    const char* geo;
    std::vector<Index> slide;
    double h0;
  };
  for (const Case& k : {Case{"bl_cube", {}, 5e-4}, Case{"bl_step", {3}, 4e-4}, Case{"bl_fins", {}, 2.4e-4},
                        Case{"bl_saddle", {}, 6e-4}}) {
    SCOPED_TRACE(k.geo);
    Mesh m = gmsh_case(k.geo);
    const LayerOptions o = wall_options(20, k.h0, 1.2, k.slide);
    LayerBuilder b(m, o);
    b.run();
    expect_valid(m);
    LateralEdgeSkew at;
    Index edges = 0;
    const double worst = test::worst_restated_skew_margin(m, b, o, &at, &edges);
    EXPECT_GT(edges, 1000);
    EXPECT_LE(worst, 0.05) << "column " << at.column << " layer " << at.layer << ": skew " << at.skew_deg
                           << " deg, least possible " << at.least_deg;
  }
}
