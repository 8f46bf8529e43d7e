// The adaptation cycle on the built-in sphere case with boundary layers:
// twice around, valid, the layers rebuilt on the wall, the wall on the
// sphere, the solver's fields carried over, bad input refused untouched.
#include "coupling/cycle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

#include "base/error.hpp"
#include "geometry/analytic.hpp"
#include "layers/run.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"

namespace lamina::coupling {
namespace {

constexpr Index kWall = 7;

geom::AnalyticGeometry model() { return geom::sphere_in_box_model({0.5, 2.0, 8}); }

double radius(const Vec3& p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }
// A "solution" with a shear layer round the sphere.
double solution(const Vec3& p) { return std::tanh((radius(p) - 0.8) / 0.15) + 0.1 * p[0]; }

std::vector<double> sensor_of(const Mesh& m) {
  std::vector<double> u(m.num_verts(), 0.0);
  for (Index v = 0; v < m.num_verts(); ++v) u[v] = solution(m.point(v));
  return u;
}

CycleOptions options(const geom::Geometry& g) {
  CycleOptions o;
  o.geometry = &g;
  o.metric.complexity = 2000;
  o.metric.h_min = 0.02;
  o.layers.layers = 3;
  o.layers.first_height = 0.01;
  o.layers.wall_tags = {kWall};
  return o;
}

TEST(Cycle, TwiceRoundWithLayersKeepsEverythingAndCarriesTheFields) {
  const geom::AnalyticGeometry g = model();
  CycleState s;
  s.mesh = generate_sphere_in_box({0.5, 2.0, 8});
  const CycleOptions o = options(g);
  s.tet2layer = build_layers(s.mesh, o.layers, false).tet2layer;
  // The solver's fields: the solution and the position (affine: it must
  // arrive exactly wherever a new vertex is inside the old mesh).
  s.fields = {sensor_of(s.mesh), {}};
  s.components = {1, 3};
  s.fields[1] = s.mesh.vert2coords;
  for (int cycle = 0; cycle < 2; ++cycle) {
    const Index layer_tets_before = static_cast<Index>(std::count_if(s.tet2layer.begin(), s.tet2layer.end(), [](int l) { return l >= 0; }));
    std::map<Vec3, double> old_values;
    for (Index w = 0; w < s.mesh.num_verts(); ++w) old_values[s.mesh.point(w)] = s.fields[0][w];
    const double old_min = *std::min_element(s.fields[0].begin(), s.fields[0].end());
    const double old_max = *std::max_element(s.fields[0].begin(), s.fields[0].end());
    const CycleReport r = run_cycle(s, s.fields[0], o);
    std::cout << "cycle " << cycle + 1 << ":\n" << r.summary();
    const ValidityReport v = check_mesh(s.mesh);
    ASSERT_TRUE(v.ok()) << v.summary();
    EXPECT_NEAR(r.metric_complexity, 2000, 0.2 * 2000);
    EXPECT_GT(layer_tets_before, 0);
    EXPECT_GT(r.removal.removed, 0);
    // The volume follows the metric: the vertices are of the complexity's order.
    EXPECT_GT(r.adapt.after.verts, 700);
    EXPECT_LT(r.adapt.after.verts, 8000);
    EXPECT_GT(r.adapt.after.in_range, 0.6);
    // The layers are back on the wall.
    EXPECT_TRUE(r.layers.valid);
    ASSERT_TRUE(r.layers.coverage.count(kWall));
    EXPECT_GT(r.layers.coverage.at(kWall).full_fraction, 0.9);
    ASSERT_EQ(s.tet2layer.size(), static_cast<std::size_t>(s.mesh.num_tet_slots()));
    // The wall is on the sphere.
    const geom::DistanceReport d = geom::distance_report(s.mesh, g);
    EXPECT_LT(d.max, 1e-9);
    // The fields came along: the position exactly; the solution as convex
    // combinations of its old values, those of kept vertices unchanged.
    ASSERT_EQ(s.fields[1].size(), 3 * static_cast<std::size_t>(s.mesh.num_verts()));
    EXPECT_EQ(r.transfer.inside, s.mesh.num_verts());
    EXPECT_EQ(r.transfer.outside, 0);
    Index kept = 0;
    for (Index w = 0; w < s.mesh.num_verts(); ++w) {
      for (int k = 0; k < 3; ++k) ASSERT_NEAR(s.fields[1][3 * w + k], s.mesh.point(w)[k], 1e-9);
      ASSERT_GE(s.fields[0][w], old_min - 1e-12);
      ASSERT_LE(s.fields[0][w], old_max + 1e-12);
      const auto it = old_values.find(s.mesh.point(w));
      if (it == old_values.end()) continue;
      ++kept;
      EXPECT_NEAR(s.fields[0][w], it->second, 1e-12);
    }
    EXPECT_GT(kept, 100);
  }
}

TEST(Cycle, BadInputLeavesTheStateAsItWas) {
  const geom::AnalyticGeometry g = model();
  CycleState s;
  s.mesh = generate_sphere_in_box({0.5, 2.0, 6});
  s.fields = {std::vector<double>(s.mesh.num_verts(), 1.0)};
  s.components = {1};
  const Mesh before = s.mesh;
  EXPECT_THROW(run_cycle(s, std::vector<double>(3, 0.0), options(g)), Error);  // sensor size
  s.components = {2};
  EXPECT_THROW(run_cycle(s, sensor_of(s.mesh), options(g)), Error);  // field size
  s.components = {1};
  std::vector<double> flat(s.mesh.num_verts(), 0.0);
  for (Index v = 0; v < s.mesh.num_verts(); ++v) flat[v] = s.mesh.point(v)[0];
  EXPECT_THROW(run_cycle(s, flat, options(g)), Error);  // a linear sensor: no metric
  EXPECT_TRUE(s.mesh.same_content(before));
}

}  // namespace
}  // namespace lamina::coupling
