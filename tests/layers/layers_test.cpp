// Layer insertion (Section 3): K1/K2/K3, planar walls, stops, validity.
#include "layers/layers.hpp"
#include "layers/report.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "base/error.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/quality.hpp"

using namespace lamina;

namespace {

void expect_valid(const Mesh& m) {
  ValidityReport r = check_mesh(m);
  EXPECT_TRUE(r.ok()) << r.summary();
}

LayerOptions planar_options(int layers, double h0, double growth) {
  LayerOptions o;
  o.layers = layers;
  o.first_height = h0;
  o.growth = growth;
  o.wall_tags = {5};            // z = 0
  o.slide_tags = {1, 2, 3, 4};  // the side planes
  return o;
}

}  // namespace

TEST(Layers, PlanarWallGivesFullPrismLayersAtExactHeights) {
  Mesh m = generate_box(6);
  const int n = 4;
  LayerBuilder b(m, planar_options(n, 0.01, 1.2));
  for (int k = 0; k < n; ++k) {
    b.next_layer();
    expect_valid(m);
  }
  ASSERT_EQ(static_cast<int>(b.stats().size()), n);
  const Index faces = static_cast<Index>(b.wall_tris().size());
  EXPECT_EQ(faces, 72);
  for (const auto& s : b.stats()) {
    EXPECT_EQ(s.inserted, s.attempted);
    EXPECT_EQ(s.prisms, faces);
    EXPECT_EQ(s.pyramids + s.tets, 0);
  }
  // Heights exact to 1e-12 relative: every column vertex sits at the sum of heights.
  double z = 0;
  for (int k = 1; k <= n; ++k) {
    z += 0.01 * std::pow(1.2, k - 1);
    for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c) {
      ASSERT_EQ(b.column_layers()[c], n);
      const Vec3 p = m.point(b.column_vertex(c, k)), w = m.point(b.column_vertex(c, 0));
      EXPECT_NEAR(p[2], z, 1e-12 * z);
      EXPECT_EQ(p[0], w[0]);
      EXPECT_EQ(p[1], w[1]);
    }
  }
  // K holds exactly 3 tets per prism.
  EXPECT_EQ(b.frozen().count(), 3 * faces * n);
  for (const auto& e : b.elements()) EXPECT_TRUE(e.complete);
  b.record_hybrids();
  EXPECT_EQ(static_cast<Index>(m.hybrids.size()), faces * n);
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) EXPECT_TRUE(hybrid_intact(m, h));
}

TEST(Layers, OneWallFaceGivesK1K2K3) {
  // A triangular prism domain: wall = its bottom triangle, sides slide.
  Mesh m;
  const Vec3 base[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  for (double z : {0.0, 1.0})
    for (const auto& p : base) m.add_vertex({p[0], p[1], z});
  add_hybrid(m, HybridType::Prism, std::array<Index, 6>{0, 1, 2, 3, 4, 5}.data(), 1);
  m.hybrids.clear();
  m.build_adjacency();
  close_boundary(m, [](const Vec3& c) -> Index {
    if (c[2] < 1e-9) return 10;      // wall
    if (c[2] > 1 - 1e-9) return 20;  // top
    if (c[1] < 1e-9) return 1;
    if (c[0] < 1e-9) return 2;
    return 3;
  });
  expect_valid(m);
  LayerOptions o;
  o.layers = 1;
  o.first_height = 0.1;
  o.wall_tags = {10};
  o.slide_tags = {1, 2, 3};
  LayerBuilder b(m, o);
  b.run();
  expect_valid(m);
  ASSERT_EQ(b.stats().size(), 1u);
  EXPECT_EQ(b.stats()[0].inserted, 3);
  EXPECT_EQ(b.stats()[0].prisms, 1);
  ASSERT_EQ(b.frozen().count(), 3);
  ASSERT_EQ(b.elements().size(), 1u);
  const LayerElement& e = b.elements()[0];
  ASSERT_TRUE(e.complete);
  // The three tets are K1 = [A,B,C,A'], K2 = [A',B',B,C], K3 = [C',A',B',C]
  // for the insertion order used: each holds the previous one's new vertex.
  std::set<std::set<Index>> tets;
  for (int k = 0; k < 3; ++k) tets.insert(std::set<Index>(m.tet(e.tets[k]), m.tet(e.tets[k]) + 4));
  EXPECT_EQ(e.tets[3], kInvalid);  // a prism has 3 parts
  const Index A = 0, B = 1, C = 2;
  std::vector<Index> order;  // columns in insertion order = new vertices by id
  for (Index c = 0; c < 3; ++c) order.push_back(b.column_vertex(c, 1));
  // Map each new vertex to its wall vertex.
  std::map<Index, Index> up;
  for (Index c = 0; c < 3; ++c) up[b.column_vertex(c, 0)] = b.column_vertex(c, 1);
  std::vector<Index> seq = {A, B, C};
  std::sort(seq.begin(), seq.end(), [&](Index x, Index y) { return up[x] < up[y]; });
  const Index a = seq[0], bb = seq[1], c = seq[2];
  std::set<std::set<Index>> expect = {{a, bb, c, up[a]}, {up[a], up[bb], bb, c}, {up[c], up[a], up[bb], c}};
  EXPECT_EQ(tets, expect);
  for (Index c2 = 0; c2 < 3; ++c2) EXPECT_NEAR(m.point(b.column_vertex(c2, 1))[2], 0.1, 1e-15);
}

TEST(Layers, RejectsBadOptions) {
  Mesh m = generate_box(2);
  LayerOptions o = planar_options(3, 0.01, 1.2);
  o.first_height = -1;
  EXPECT_THROW(LayerBuilder(m, o), Error);
  o = planar_options(0, 0.01, 1.2);
  EXPECT_THROW(LayerBuilder(m, o), Error);
  o = planar_options(3, 0.01, std::nan(""));
  EXPECT_THROW(LayerBuilder(m, o), Error);
  o = planar_options(3, 0.01, 1.2);
  o.wall_tags = {42};
  EXPECT_THROW(LayerBuilder(m, o), Error);
  o = planar_options(3, 0.01, 1.2);
  o.slide_tags = {1, 42};  // a typo in a sliding tag is not silently ignored
  EXPECT_THROW(LayerBuilder(m, o), Error);
  for (double h0 : {2.0, 1e-14}) {  // the box's diagonal is 1.73
    o = planar_options(3, h0, 1.2);
    EXPECT_THROW(LayerBuilder(m, o), Error) << "first height " << h0;
  }
  for (double bad : {-0.1, 1.0, std::nan("")}) {
    o = planar_options(3, 0.01, 1.2);
    o.merge_min_top_area = bad;
    EXPECT_THROW(LayerBuilder(m, o), Error) << "merge_min_top_area " << bad;
    o = planar_options(3, 0.01, 1.2);
    o.volume_target_mean_ratio = bad == 1.0 ? 1.5 : bad;
    EXPECT_THROW(LayerBuilder(m, o), Error) << "volume_target_mean_ratio " << bad;
  }
  for (double bad : {5.0, 181.0, std::nan("")}) {
    o = planar_options(3, 0.01, 1.2);
    o.fan_angle_deg = bad;
    EXPECT_THROW(LayerBuilder(m, o), Error) << "fan_angle_deg " << bad;
  }
}

TEST(Layers, ColumnsOnANonSlidingSideStopAndNameItsTag) {
  // The side y = 1 (tag 4) is not a slide: the 7 wall vertices on it
  // (6 x 6 cells) cannot move, and the report says which surface held them.
  Mesh m = generate_box(6);
  LayerOptions o = planar_options(3, 0.01, 1.2);
  o.slide_tags = {1, 2, 3};
  LayerBuilder b(m, o);
  b.run();
  expect_valid(m);
  Index held = 0;
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c) {
    const bool on_side = m.point(b.column_vertex(c, 0))[1] == 1.0;
    EXPECT_EQ(b.column_stops()[c] == ColumnStop::NonSlidingSurface, on_side) << "column " << c;
    EXPECT_EQ(b.column_blocking_tag()[c], on_side ? 4 : kInvalid) << "column " << c;
    EXPECT_EQ(b.column_layers()[c], on_side ? 0 : 3) << "column " << c;
    held += on_side;
  }
  EXPECT_EQ(held, 7);
  const LayerReport r = make_layer_report(m, b, o);
  EXPECT_EQ(r.non_sliding_tags, (std::map<Index, Index>{{4, 7}}));
  EXPECT_EQ(r.column_stops.at("touches-non-sliding-surface"), 7);
}

TEST(Layers, YPlusEstimate) {
  // Re = 1e6, L = 1, y+ = 1: cf = 0.026 / 1e6^(1/7), h = 1 / (1e6 sqrt(cf/2)).
  const double cf = 0.026 * std::pow(1e6, -1.0 / 7.0);
  EXPECT_NEAR(first_height_from_yplus(1, 1e6, 1), 1.0 / (1e6 * std::sqrt(cf / 2)), 1e-18);
  EXPECT_GT(first_height_from_yplus(1, 1e6, 1), 1e-6);
  EXPECT_LT(first_height_from_yplus(1, 1e6, 1), 1e-4);
  EXPECT_THROW(first_height_from_yplus(-1, 1e6, 1), Error);
}

TEST(Layers, DiagonalSwapsKeepPrismsValidAndImproveQuality) {
  // A sphere wall: neighbouring prisms' diagonals follow the insertion order;
  // swaps must leave every prism intact, K exact and the mesh valid.
  SphereCaseOptions so;
  so.n = 10;
  Mesh with = generate_sphere_in_box(so), without = with;
  LayerOptions o;
  o.layers = 2;
  o.first_height = 2e-3;
  o.growth = 1.2;
  o.wall_tags = {7};
  o.swap_diagonals = false;
  LayerBuilder plain(without, o);
  plain.run();
  o.swap_diagonals = true;
  LayerBuilder swapped(with, o);
  swapped.run();
  expect_valid(with);
  Index swaps = 0;
  for (const auto& s : swapped.stats()) swaps += s.swaps;
  EXPECT_GT(swaps, 0);
  EXPECT_EQ(swapped.frozen().count(), plain.frozen().count());
  // The worst tet of the layers is no worse with swaps.
  auto worst = [](const Mesh& m, const FrozenSet& k) {
    double w = 1;
    for (Index t = 0; t < m.num_tet_slots(); ++t)
      if (k.contains(t) && m.tet_alive(t)) w = std::min(w, tet_quality(m, t).mean_ratio);
    return w;
  };
  EXPECT_GE(worst(with, swapped.frozen()), worst(without, plain.frozen()) * (1 - 1e-9));
  // Every element is still a prism of three tets (the swaps re-cut pairs).
  for (const auto& e : swapped.elements()) EXPECT_TRUE(e.complete);
  swapped.record_hybrids();
  expect_valid(with);
  for (Index h = 0; h < static_cast<Index>(with.hybrids.size()); ++h) ASSERT_TRUE(hybrid_intact(with, h));
  EXPECT_EQ(with.hybrids.size(), swapped.elements().size());
}
