// Layer insertion on curved walls, symmetry planes and narrow gaps; the
// hybrid output read back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "io/msh.hpp"
#include "layer_test_util.hpp"
#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/hybrid.hpp"

using namespace lamina;

namespace {

using test::expect_valid;

double radius(const Vec3& p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }

LayerOptions sphere_options(int layers, double h0) {
  LayerOptions o;
  o.layers = layers;
  o.first_height = h0;
  o.growth = 1.3;
  o.wall_tags = {7};
  return o;
}

// The sphere case cut by the symmetry plane y = 0 (tag 8), keeping y >= 0.
Mesh half_sphere_case(int n) {
  SphereCaseOptions so;
  so.n = n;
  Mesh m = generate_sphere_in_box(so);
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    double y = 0;
    for (int i = 0; i < 4; ++i) y += m.point(m.tet(t)[i])[1];
    if (y < 0) m.remove_tet(t);
  }
  Mesh half;
  half.vert2coords = m.vert2coords;
  for (Index v = 0; v < m.num_verts(); ++v) {
    half.vert2ref.push_back(0);
    half.vert2class.push_back(VertexClass::Unknown);
    half.vert2tet.push_back(kInvalid);
  }
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t)) half.add_tet(m.tet(t)[0], m.tet(t)[1], m.tet(t)[2], m.tet(t)[3], 1);
  for (Index k = 0; k < m.num_tris(); ++k) {
    double y = 0;
    for (int i = 0; i < 3; ++i) y += m.point(m.tri(k)[i])[1];
    if (y >= 0) half.add_tri(m.tri(k)[0], m.tri(k)[1], m.tri(k)[2], m.tri2tag[k]);
  }
  half.build_adjacency();
  close_boundary(half, [](const Vec3&) { return Index{8}; });
  half.compact();
  half.build_adjacency();
  return half;
}

}  // namespace

TEST(LayerCases, SphereWallFullCoverageThinFirstLayer) {
  SphereCaseOptions so;
  so.n = 16;
  Mesh m = generate_sphere_in_box(so);
  const double h0 = 5e-6;
  const int n = 3;
  LayerOptions o = sphere_options(n, h0);
  LayerBuilder b(m, o);
  while (b.next_layer()) expect_valid(m);
  expect_valid(m);
  ASSERT_EQ(static_cast<int>(b.stats().size()), n);
  const LayerReport r = make_layer_report(m, b, o);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.coverage.at(7).full_fraction, 1.0);
  // The height reached is the offset of the incident face planes.
  EXPECT_NEAR(r.first_height_ratio.min, 1.0, 0.01);
  EXPECT_NEAR(r.first_height_ratio.max, 1.0, 0.01);
  // First-layer prisms: base edge over height reaches 1e4.
  double max_aspect = 0;
  for (const LayerElement& e : b.elements()) {
    if (e.layer != 0 || e.is_tet) continue;
    double edge = 0;
    for (int i = 0; i < 3; ++i) {
      Vec3 a = m.point(e.verts[i]), c = m.point(e.verts[(i + 1) % 3]);
      edge = std::max(edge, std::sqrt((a[0] - c[0]) * (a[0] - c[0]) + (a[1] - c[1]) * (a[1] - c[1]) +
                                      (a[2] - c[2]) * (a[2] - c[2])));
    }
    max_aspect = std::max(max_aspect, edge / h0);
  }
  EXPECT_GE(max_aspect, 1e4);
  // Every column point lies outside the sphere, layer above layer.
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c)
    for (int k = 1; k <= n; ++k)
      EXPECT_GT(radius(m.point(b.column_vertex(c, k))), radius(m.point(b.column_vertex(c, k - 1))));
}

TEST(LayerCases, HybridOutputReadBackMatches) {
  SphereCaseOptions so;
  so.n = 10;
  Mesh m = generate_sphere_in_box(so);
  LayerOptions o = sphere_options(2, 1e-3);
  LayerBuilder b(m, o);
  b.run();
  b.record_hybrids();
  ASSERT_FALSE(m.hybrids.empty());
  test::expect_hybrid_roundtrip(m, "layers_hybrid_roundtrip");
}

TEST(LayerCases, SymmetryPlaneVerticesStayInThePlane) {
  Mesh m = half_sphere_case(12);
  expect_valid(m);
  LayerOptions o = sphere_options(3, 1e-3);
  o.slide_tags = {8};
  LayerBuilder b(m, o);
  b.run();
  expect_valid(m);
  int on_plane = 0;
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c) {
    if (m.point(b.column_vertex(c, 0))[1] != 0.0) continue;
    ++on_plane;
    EXPECT_EQ(b.column_layers()[c], 3);
    for (int k = 1; k <= b.column_layers()[c]; ++k) EXPECT_EQ(m.point(b.column_vertex(c, k))[1], 0.0);
  }
  EXPECT_GT(on_plane, 10);
  const LayerReport r = make_layer_report(m, b, o);
  EXPECT_EQ(r.coverage.at(7).full_fraction, 1.0);
}

TEST(LayerCases, NarrowGapStopsColumnsAndStaysValid) {
  // Two walls 0.1 apart; 10 layers from each side would need 0.26, and even
  // 10 first heights (0.05) exceed each side's share of the gap (0.3 of it,
  // gaps.cpp): the columns stop there (gap-limit), before the stacks meet.
  Mesh m = generate_box(6, 6, 2, {0, 0, 0}, {1, 1, 0.1});
  LayerOptions o;
  o.layers = 10;
  o.first_height = 0.005;
  o.growth = 1.2;
  o.wall_tags = {5, 6};
  o.slide_tags = {1, 2, 3, 4};
  LayerBuilder b(m, o);
  b.run();
  expect_valid(m);
  const LayerReport r = make_layer_report(m, b, o);
  EXPECT_TRUE(r.valid);
  Index stopped = 0;
  for (const auto& [why, count] : r.column_stops) stopped += count;
  EXPECT_GT(stopped, 0);
  EXPECT_GT(r.column_stops.count("gap-limit"), 0u);
  EXPECT_LT(r.coverage.at(5).full_fraction, 1.0);
  EXPECT_GT(r.coverage.at(5).mean_layers, 1.0) << "the first layers fit";
}

TEST(LayerCases, HybridOutputWithSlidingPlanesAndMergesReadsBackValid) {
  // Prisms on sliding planes and next to merged columns are re-cut (with
  // their boundary triangles) to the smallest-vertex rule readers use, or
  // left as tets: the file read back must be valid either way.
  struct Case {
    Mesh mesh;
    LayerOptions options;
  };
  LayerOptions sym = sphere_options(3, 1e-3);
  sym.slide_tags = {8};
  LayerOptions ridge;
  ridge.layers = 6;
  ridge.first_height = 0.02;
  ridge.growth = 1.2;
  ridge.wall_tags = {1, 5};
  ridge.slide_tags = {2, 3, 4, 6};
  std::vector<Case> cases;
  cases.push_back({half_sphere_case(12), sym});
  cases.push_back({generate_box(10), ridge});
  for (auto& c : cases) {
    LayerBuilder b(c.mesh, c.options);
    b.run();
    b.record_hybrids();
    expect_valid(c.mesh);
    Index prisms = 0, complete = 0;
    for (const auto& h : c.mesh.hybrids) prisms += h.type == HybridType::Prism;
    for (const auto& e : b.elements()) complete += !e.is_tet && e.type == HybridType::Prism && e.complete;
    EXPECT_GT(prisms, complete / 2) << "most prisms must survive as prisms";
    Mesh compact = c.mesh;
    compact.compact();
    const std::string path = std::string(LAMINA_BINARY_DIR) + "/layers_hybrid_sliding.msh";
    io::write_msh(compact, path);
    Mesh back = io::read_msh(path);
    std::remove(path.c_str());
    back.build_adjacency();
    expect_valid(back);
    EXPECT_EQ(back.num_live_tets(), compact.num_live_tets());
  }
}

TEST(LayerCases, M6SharpTrailingEdgeEveryColumnGetsItsTwentyLayers) {
  // Issue 5's M6 case (tests/data/bl_m6.geo, benchmarks/sharp_cases.sh):
  // 20 layers of growth 1.2 from 8e-5, multi-normals. The single-face
  // sub-columns at the tip's trailing-edge corner, where the wall faces are
  // smaller than the layers, may take a quarter step (insert_thinning):
  // no column stops, at least 97 % of the faces get all 20 prisms.
  const std::string step = std::string(LAMINA_SOURCE_DIR) + "/../shared/cases/onera-m6-sharp-te.stp";
  if (std::FILE* f = std::fopen(step.c_str(), "rb")) std::fclose(f);
  else GTEST_SKIP() << "no " << step;
  Mesh m = test::gmsh_case("bl_m6", "-setstring cad " + step);
  Mesh mono_mesh = m;
  LayerOptions o;
  o.layers = 20;
  o.first_height = 8e-5;
  o.growth = 1.2;
  o.wall_tags = {1};
  o.slide_tags = {3};
  LayerBuilder b(m, o);
  b.run();
  expect_valid(m);
  const LayerReport r = make_layer_report(m, b, o);
  EXPECT_EQ(r.column_stops.size(), 0u) << r.column_stops.begin()->first;
  EXPECT_GE(r.coverage.at(1).full_fraction, 0.97);
  EXPECT_NEAR(r.first_height_ratio.min, 1.0, 0.05);
  // Columns on the symmetry plane take the best direction within it: at
  // the swept root leading edge, the projection of the best one in space
  // leaned 3.5 deg more (mono) than the faces needed.
  EXPECT_LE(r.column_skew_excess_deg.max, 0.5);
  // The restated skew targets (as in LayerReportSkew.SharpCasesMeet...):
  // met since offset levelling (level.cpp); before it, the wing-tip
  // junction's column 158 reached 12.59 deg in layer 20 against 12.47
  // (wall bound 11.47 + 1). Now 12.26.
  LateralEdgeSkew at;
  Index edges = 0;
  const double worst = test::worst_restated_skew_margin(m, b, o, &at, &edges);
  EXPECT_GT(edges, 40000);
  EXPECT_LE(worst, 0) << "column " << at.column << " layer " << at.layer << ": skew " << at.skew_deg;
  o.multi_normals = o.merge_normals = false;
  LayerBuilder mono(mono_mesh, o);
  mono.run();
  expect_valid(mono_mesh);
  EXPECT_LE(make_layer_report(mono_mesh, mono, o).column_skew_excess_deg.max, 0.5);
}
