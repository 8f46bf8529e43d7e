// Metric-based adaptation: unit edges in uniform and anisotropic metrics,
// valid after every pass, the boundary kept (tags, areas, the model's curved
// wall and ridges), an interpolated field without an analytic function, and
// bad input refused with the mesh untouched.
#include "adapt/metric_adapt.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>

#include "adapt/analytic_metric.hpp"
#include "base/error.hpp"
#include "geometry/analytic.hpp"
#include "io/mesh_io.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/vec3.hpp"
#include "operators/frozen.hpp"

namespace lamina {
namespace {

std::map<Index, double> area_by_tag(const Mesh& m) {
  std::map<Index, double> area;
  for (Index k = 0; k < m.num_tris(); ++k) {
    const Index* t = m.tri(k);
    area[m.tri2tag[k]] += 0.5 * norm(cross(sub(m.point(t[1]), m.point(t[0])), sub(m.point(t[2]), m.point(t[0]))));
  }
  return area;
}

// Adapts with the analytic metric; every pass must leave a valid mesh.
MetricAdaptReport adapt(Mesh& m, const AnalyticMetricSpec& spec, bool analytic, MetricAdaptOptions o = {}) {
  std::vector<double> f = evaluate_metric(m, spec);
  if (analytic) o.metric_function = [spec](const Vec3& p) { return spec.at(p); };
  Index invalid_passes = 0;
  o.on_pass = [&](int pass, const MetricMeasures&) {
    const ValidityReport v = check_mesh(m);
    EXPECT_TRUE(v.ok()) << "after pass " << pass + 1 << ":\n" << v.summary();
    invalid_passes += !v.ok();
  };
  MetricAdaptReport r = adapt_to_metric(m, f, o);
  EXPECT_EQ(invalid_passes, 0);
  EXPECT_EQ(f.size(), 6 * static_cast<std::size_t>(m.num_verts()));
  const ValidityReport v = check_mesh(m);
  EXPECT_TRUE(v.ok()) << v.summary();
  return r;
}

TEST(MetricAdapt, UniformMetricGivesUnitEdgesAndKeepsTheBox) {
  Mesh m = generate_box(2);
  const auto area = area_by_tag(m);
  const MetricAdaptReport r = adapt(m, {AnalyticMetric::Uniform, 0.2}, true);
  std::cout << r.summary();
  EXPECT_EQ(r.before.in_range, 0);
  EXPECT_GT(r.after.in_range, 0.85);
  EXPECT_GT(r.after.min_quality, 0.2);
  EXPECT_GT(r.passes.front().splits, 0);
  // About 1 / (0.2^3 sqrt(2) / 12) = 1061 unit tets fill the box.
  EXPECT_GT(r.after.tets, 600);
  EXPECT_LT(r.after.tets, 2000);
  const auto after = area_by_tag(m);
  ASSERT_EQ(after.size(), area.size());
  for (const auto& [tag, a] : area) EXPECT_NEAR(after.at(tag), a, 1e-12) << "tag " << tag;
}

TEST(MetricAdapt, LinearMetricRefinesTowardsTheMidPlane) {
  Mesh m = generate_box(3);
  const AnalyticMetricSpec spec{AnalyticMetric::Linear, 0.02};
  const MetricAdaptReport r = adapt(m, spec, true);
  std::cout << r.summary();
  EXPECT_GT(r.after.in_range, 0.85);
  EXPECT_GT(r.after.min_quality, 0.1);
  // h_z is 0.02 at z = 0.5 and 0.088 at z = 0.075: a slab there holds ~4.4x
  // the vertices of one as thick at the wall.
  Index mid = 0, wall = 0;
  for (Index v = 0; v < m.num_verts(); ++v) {
    const double z = m.point(v)[2];
    mid += std::abs(z - 0.5) < 0.025;
    wall += std::abs(z - 0.075) < 0.025;
  }
  EXPECT_GT(mid, 3 * wall) << mid << " vs " << wall;
  // The passes settled before the limit.
  EXPECT_LT(r.passes.size(), 12u);
}

TEST(MetricAdapt, AFieldWithoutAFunctionIsInterpolated) {
  // The linear metric given on the coarse vertices only: new vertices get
  // log-Euclidean interpolation. Measured against the analytic metric on
  // the result, most edges are still near unit.
  Mesh m = generate_box(4);
  const AnalyticMetricSpec spec{AnalyticMetric::Linear, 0.04};
  const MetricAdaptReport r = adapt(m, spec, false);
  EXPECT_GT(r.after.in_range, 0.8);  // in the interpolated field
  const MetricMeasures exact = measure_in_metric(m, evaluate_metric(m, spec));
  EXPECT_GT(exact.in_range, 0.5);
  EXPECT_GT(exact.verts, 10 * r.before.verts);
}

// A metric asking for far more tets than the mesh has (sizes 0.06: about
// 39,000 unit tets, above kStageMinCells and 27 times the box's 162) gets a
// first stage towards it 3 times coarser, valid after every pass as the
// rest; one near the mesh, stage_scale 1, or frozen tets get none.
TEST(MetricAdapt, AFineMetricIsApproachedInAStage) {
  const AnalyticMetricSpec fine{AnalyticMetric::Uniform, 0.06};
  Mesh m = generate_box(3);
  const MetricAdaptReport r = adapt(m, fine, true);
  std::cout << r.summary();
  EXPECT_EQ(r.stage_scale, 3);
  EXPECT_GT(r.stage_passes, 0);
  ASSERT_GT(r.passes.size(), static_cast<std::size_t>(r.stage_passes));
  // The stage's last pass, in the metric 3 times coarser, has a fraction
  // of the tets the end has: 1/27 in the bulk, more where the box's faces
  // hold it (about 1/9 here, ~1,000 tets at the stage).
  const double ratio = static_cast<double>(r.after.tets) / r.passes[r.stage_passes - 1].after.tets;
  EXPECT_GT(ratio, 5);
  EXPECT_LT(ratio, 27.0 * 3);
  EXPECT_GT(r.after.in_range, 0.85);
  EXPECT_GT(r.after.min_quality, 0.2);
  Mesh near = generate_box(3);
  EXPECT_EQ(adapt(near, {AnalyticMetric::Uniform, 0.3}, true).stage_scale, 1);
  MetricAdaptOptions off;
  off.stage_scale = 1;
  Mesh direct = generate_box(3);
  const MetricAdaptReport d = adapt(direct, fine, true, off);
  EXPECT_EQ(d.stage_scale, 1);
  EXPECT_EQ(d.stage_passes, 0);
  Mesh frozen_box = generate_box(3);
  const FrozenSet frozen(std::vector<char>(frozen_box.num_tet_slots(), 0));
  MetricAdaptOptions with_frozen;
  with_frozen.frozen = &frozen;
  EXPECT_EQ(adapt(frozen_box, fine, true, with_frozen).stage_scale, 1);
}

// Smoothing moves surface vertices within their face's plane and ridge
// vertices along the box's edges: more moves than with interior vertices
// only, every vertex near a face exactly on it (so every vertex near an
// edge exactly on both faces), and the faces' areas kept.
TEST(MetricAdapt, SurfaceVerticesAreSmoothedWithinTheirPlane) {
  const AnalyticMetricSpec spec{AnalyticMetric::Linear, 0.02};
  auto moves = [](const MetricAdaptReport& r) {
    Index n = 0;
    for (const MetricAdaptPass& p : r.passes) n += p.moves;
    return n;
  };
  Mesh m = generate_box(3);
  const auto area = area_by_tag(m);
  const MetricAdaptReport on = adapt(m, spec, true);
  for (Index v = 0; v < m.num_verts(); ++v)
    for (int d = 0; d < 3; ++d) {
      const double x = m.point(v)[d];
      if (std::abs(x) < 1e-6 || std::abs(x - 1) < 1e-6) {
        EXPECT_TRUE(x == 0 || x == 1) << "vertex " << v << ": " << x;
      }
    }
  const auto after = area_by_tag(m);
  for (const auto& [tag, a] : area) EXPECT_NEAR(after.at(tag), a, 1e-12) << "tag " << tag;
  MetricAdaptOptions interior_only;
  interior_only.smooth_surface = false;
  Mesh n = generate_box(3);
  const MetricAdaptReport off = adapt(n, spec, true, interior_only);
  std::cout << "moves with surface smoothing " << moves(on) << ", without " << moves(off) << "\n";
  EXPECT_GT(moves(on), moves(off));
}

// Without a function the field itself is scaled for the stage and back:
// the box's corners (which no operator moves) end with their metric as
// given, to rounding.
TEST(MetricAdapt, AStagedFieldComesBackAsGiven) {
  const AnalyticMetricSpec spec{AnalyticMetric::Uniform, 0.06};
  Mesh again = generate_box(3);
  std::vector<double> g = evaluate_metric(again, spec);
  const MetricAdaptReport r = adapt_to_metric(again, g, MetricAdaptOptions());
  EXPECT_EQ(r.stage_scale, 3);
  EXPECT_TRUE(check_mesh(again).ok());
  Index corners = 0;
  for (Index v = 0; v < again.num_verts(); ++v) {
    const Vec3 p = again.point(v);
    if ((p[0] != 0 && p[0] != 1) || (p[1] != 0 && p[1] != 1) || (p[2] != 0 && p[2] != 1)) continue;
    ++corners;
    const Metric want = spec.at(p), got = metric_at(g, v);
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(got[k], want[k], 1e-9 * want[5]) << "corner " << v;
  }
  EXPECT_EQ(corners, 8);
}

// The UGAWG cube-cylinder mesh and its exact model: the planes x = 0, y = 0,
// z = 0, x = 1, y = 1, z = 1 and the cylinder r = 0.5 about z, matched to
// the mesh's tags by where their vertices are.
geom::AnalyticGeometry cube_cylinder_model(const Mesh& m) {
  geom::AnalyticGeometry g;
  std::map<Index, std::array<double, 2>> bounds;  // per tag: min and max of r
  for (Index k = 0; k < m.num_tris(); ++k) {
    auto& b = bounds.try_emplace(m.tri2tag[k], std::array<double, 2>{INFINITY, -INFINITY}).first->second;
    for (int i = 0; i < 3; ++i) {
      const Vec3 p = m.point(m.tri(k)[i]);
      const double r = std::hypot(p[0], p[1]);
      b = {std::min(b[0], r), std::max(b[1], r)};
    }
  }
  for (const auto& [tag, b] : bounds) {
    if (std::abs(b[0] - 0.5) < 1e-9 && std::abs(b[1] - 0.5) < 1e-9) {
      g.add_cylinder(tag, {0, 0, 0}, {0, 0, 1}, 0.5, false);
      continue;
    }
    // A plane: the coordinate all its vertices share.
    for (int d = 0; d < 3; ++d) {
      double lo = INFINITY, hi = -INFINITY;
      for (Index k = 0; k < m.num_tris(); ++k)
        if (m.tri2tag[k] == tag)
          for (int i = 0; i < 3; ++i) lo = std::min(lo, m.point(m.tri(k)[i])[d]), hi = std::max(hi, m.point(m.tri(k)[i])[d]);
      if (hi - lo < 1e-9) {
        Vec3 p{0, 0, 0}, n{0, 0, 0};
        p[d] = lo;
        n[d] = lo > 0.5 ? 1 : -1;
        g.add_plane(tag, p, n);
      }
    }
  }
  return g;
}

TEST(MetricAdapt, CurvedWallAndItsRidgesStayOnTheModel) {
  Mesh m = io::read_mesh(std::string(LAMINA_UGAWG_DIR) + "/cube-cylinder.meshb");
  const geom::AnalyticGeometry g = cube_cylinder_model(m);
  ASSERT_EQ(g.surfaces().size(), 7u);
  const Index features = m.num_edges();
  MetricAdaptOptions o;
  o.geometry = &g;
  const MetricAdaptReport r = adapt(m, {AnalyticMetric::Polar1, 0.01}, true, o);
  std::cout << r.summary();
  EXPECT_GT(r.after.in_range, 0.75);
  EXPECT_GT(r.after.min_quality, 0.05);
  Index projected = 0;
  for (const auto& p : r.passes) projected += p.projection_status[Status::Applied];
  EXPECT_GT(projected, 10);
  // Every boundary vertex on the surfaces of its tags (ridge vertices on
  // both: the arcs where the cylinder meets z = 0 and z = 1).
  const geom::DistanceReport d = geom::distance_report(m, g);
  EXPECT_LT(d.max, 1e-9);
  EXPECT_EQ(d.unprojected, 0);
  // The feature edges were split with their edges, none lost.
  EXPECT_GT(m.num_edges(), features);
  for (Index e = 0; e < m.num_edges(); ++e)
    for (int i = 0; i < 2; ++i) ASSERT_TRUE(m.vert_alive(m.edge2verts[2 * e + i]));
}

TEST(MetricAdapt, BadInputIsRefusedAndTheMeshUntouched) {
  Mesh m = generate_box(2);
  const Mesh before = m;
  std::vector<double> f = evaluate_metric(m, {AnalyticMetric::Uniform, 0.2});
  f[6 * 4] = std::nan("");
  try {
    adapt_to_metric(m, f, {}, "case.solb");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("case.solb: vertex 5:"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(m.same_content(before));
  f = evaluate_metric(m, {AnalyticMetric::Uniform, 0.2});
  MetricAdaptOptions o;
  o.split_length = 1.2;  // below twice the collapse length: the two would undo each other
  EXPECT_THROW(adapt_to_metric(m, f, o), Error);
  o = {};
  o.max_passes = -1;
  EXPECT_THROW(adapt_to_metric(m, f, o), Error);
  o = {};
  o.stage_scale = 0.5;
  EXPECT_THROW(adapt_to_metric(m, f, o), Error);
  EXPECT_TRUE(m.same_content(before));
}

}  // namespace
}  // namespace lamina
