// Surface reprojection through the reinsertion operator: a refined sphere
// (new wall vertices on the flat facets) goes back onto the sphere, with and
// without a thin layer of cells on the wall; discrete-geometry reprojection.
#include "adapt/reproject.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "adapt/constraints.hpp"
#include "adapt_test_util.hpp"
#include "geometry/discrete.hpp"
#include "io/mesh_io.hpp"
#include "mesh/check.hpp"
#include "mesh/classify.hpp"
#include "mesh/generate.hpp"
#include "mesh/quality.hpp"

namespace lamina {
namespace {

// Largest |r - R| / R over the sphere's vertices.
double sphere_error(const Mesh& m) {
  double worst = 0;
  for (Index v : surface_vertices(m, test::kSphereTag))
    worst = std::max(worst, std::abs(test::radius(m.point(v)) - test::kSphereRadius) / test::kSphereRadius);
  return worst;
}

double mean_edge_length(const Mesh& m, Index tag) {
  double sum = 0;
  Index n = 0;
  for (Index k = 0; k < m.num_tris(); ++k) {
    if (m.tri2tag[k] != tag) continue;
    for (int i = 0; i < 3; ++i) {
      const Vec3 a = m.point(m.tri(k)[i]), b = m.point(m.tri(k)[(i + 1) % 3]);
      sum += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
      ++n;
    }
  }
  return n ? sum / n : 0;
}

void expect_valid(const Mesh& m) {
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();
}

TEST(Reproject, RefinedSphereGoesBackOntoTheSphere) {
  const auto files = test::sphere_case(0.25, "refined");
  Mesh m = io::read_mesh(files.fine);
  expect_valid(m);
  // The linear refinement put new wall vertices on the flat facets: inside the ball.
  Index inside = 0;
  for (Index v : surface_vertices(m, test::kSphereTag))
    inside += test::radius(m.point(v)) < test::kSphereRadius * (1 - 1e-6);
  ASSERT_GT(inside, 100);
  ASSERT_GT(sphere_error(m), 1e-3);

  ReprojectOptions o;
  const geom::AnalyticGeometry g = test::sphere_box_model(&o.ridge_curves);
  const ReprojectReport r = reproject_surface(m, g, o);
  std::cout << r.summary();
  EXPECT_GT(r.before.max, 1e-3);
  EXPECT_LT(r.after.max, 1e-12);
  EXPECT_LE(sphere_error(m), 1e-12);
  EXPECT_GE(r.moved, inside);
  EXPECT_EQ(r.final_status.declined(), 0);
  EXPECT_EQ(r.ridges_left, 0);  // every box edge has its line
  expect_valid(m);
}

TEST(Reproject, ThroughAThinLayerOfAspectRatio1e4) {
  const auto files = test::sphere_case(0.25, "layer");
  Mesh m = io::read_mesh(files.fine);
  const Index wall = static_cast<Index>(surface_vertices(m, test::kSphereTag).size());
  const double h = 1e-4 * mean_edge_length(m, test::kSphereTag);
  StatusCounts inserted;
  const Index applied = test::add_wall_layer(m, h, inserted);
  std::cout << "layer insertion (h = " << h << "): " << inserted.summary() << "\n";
  EXPECT_GE(applied, wall * 9 / 10) << inserted.summary();
  expect_valid(m);
  const QualityReport q = quality_report(m);
  EXPECT_GE(q.all.aspect_ratio.max, 1e3);

  ReprojectOptions o;
  const geom::AnalyticGeometry g = test::sphere_box_model(&o.ridge_curves);
  const ReprojectReport r = reproject_surface(m, g, o);
  std::cout << r.summary();
  // The moves are much larger than the layer.
  EXPECT_GT(r.before.max, 100 * h);
  EXPECT_LE(sphere_error(m), 1e-12) << r.summary();
  EXPECT_EQ(r.final_status.declined(), 0);
  EXPECT_GT(r.removed_vertices, 0);  // layer points in the way were swallowed
  expect_valid(m);
}

TEST(Reproject, DiscreteGeometryPullsPerturbedVerticesBack) {
  const auto files = test::sphere_case(0.25, "discrete");
  const Mesh coarse = io::read_mesh(files.coarse);
  const geom::DiscreteGeometry g(coarse);
  Mesh m = io::read_mesh(files.fine);
  // The refined wall lies on the coarse facets already.
  EXPECT_LT(geom::distance_report(m, g).max, 1e-12);
  // Push every sphere vertex 1e-3 radially into the domain, one valid move each.
  classify_vertices(m);
  const auto vert2constraint = vertex_constraints(m);
  Reinserter mover(m);
  Index pushed = 0;
  for (Index v : surface_vertices(m, test::kSphereTag)) {
    if (m.vert2class[v] != VertexClass::Surface) continue;
    const Vec3 p = m.point(v);
    const double s = (test::radius(p) + 1e-3) / test::radius(p);
    pushed += mover.move(v, {p[0] * s, p[1] * s, p[2] * s}, vert2constraint[v]) == Status::Applied;
  }
  ASSERT_GT(pushed, 200);
  expect_valid(m);
  ReprojectOptions o;
  const ReprojectReport r = reproject_surface(m, g, o);
  std::cout << r.summary();
  EXPECT_GT(r.before.max, 5e-4);
  EXPECT_LT(r.after.max, 1e-12);
  EXPECT_EQ(r.final_status.declined(), 0);
  expect_valid(m);
}

TEST(Reproject, AWrongCurveMapLeavesAMeshOnItsModelUntouched) {
  // A box on its model, but every ridge mapped to the next box edge's line
  // (as when a model numbers its curves unlike the mesh's feature edges):
  // the curve points are not on the ridge, so the vertices go where their
  // two planes meet, which is where they are.
  Mesh m = generate_box(3, {-1, -1, -1}, {1, 1, 1});
  const Mesh before = m;
  ReprojectOptions o;
  const geom::AnalyticGeometry g = test::sphere_box_model(&o.ridge_curves);
  for (auto& kv : o.ridge_curves) kv.second = 101 + (kv.second - 101 + 1) % 12;
  // The wrong curves are far from the ridge vertices (the test can fail).
  classify_vertices(m);
  const auto vert2constraint = vertex_constraints(m);
  double farthest = 0;
  for (Index v = 0; v < m.num_verts(); ++v) {
    const MoveConstraint& c = vert2constraint[v];
    if (c.motion != Motion::Ridge) continue;
    const Index curve = o.ridge_curves.at({std::min(c.tag, c.tag2), std::max(c.tag, c.tag2)});
    const geom::Projection q = g.project_curve(curve, m.point(v));
    farthest = std::max(farthest, q.distance);
  }
  ASSERT_GT(farthest, 1);
  const ReprojectReport r = reproject_surface(m, g, o);
  std::cout << r.summary();
  EXPECT_EQ(r.moved, 0);
  EXPECT_EQ(r.removed_vertices, 0);
  EXPECT_LT(r.after.max, 1e-12);
  std::string why;
  EXPECT_TRUE(m.same_content(before, &why)) << why;
}

TEST(Reproject, CornersNeverMoveAndMissingEntitiesAreCounted) {
  const auto files = test::sphere_case(0.25, "corners");
  Mesh m = io::read_mesh(files.fine);
  // A model with the sphere only: box vertices have no entity.
  geom::AnalyticGeometry g;
  g.add_sphere(test::kSphereTag, {0, 0, 0}, test::kSphereRadius, false);
  std::vector<Vec3> corners;
  classify_vertices(m);
  for (Index v = 0; v < m.num_verts(); ++v)
    if (m.vert2class[v] == VertexClass::Corner) corners.push_back(m.point(v));
  EXPECT_EQ(corners.size(), 8u);
  ReprojectOptions o;
  const ReprojectReport r = reproject_surface(m, g, o);
  EXPECT_GT(r.no_entity, 0);
  EXPECT_GT(r.ridges_left, 0);
  EXPECT_LE(sphere_error(m), 1e-12);
  Index k = 0;
  for (Index v = 0; v < m.num_verts(); ++v)
    if (m.vert2class[v] == VertexClass::Corner) {
      EXPECT_EQ(m.point(v), corners[k++]);
    }
  expect_valid(m);
}

}  // namespace
}  // namespace lamina
