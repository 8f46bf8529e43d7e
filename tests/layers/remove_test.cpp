// Removing old layers (layers/remove.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "io/msh.hpp"
#include "layer_test_util.hpp"
#include "layers/layers.hpp"
#include "layers/remove.hpp"
#include "layers/run.hpp"
#include "mesh/generate.hpp"
#include "operators/reinsert.hpp"

namespace lamina {
namespace {

Index live_verts(const Mesh& m) {
  Index n = 0;
  for (Index v = 0; v < m.num_verts(); ++v) n += m.vert_alive(v);
  return n;
}

// The layered mesh written as the .msh output writes it (the layer index
// of run) and read back, the index in tet2layer.
Mesh with_layer_index(const Mesh& layered, const LayerRun& run, const std::string& name, std::vector<int>& tet2layer) {
  const std::string path = std::string(LAMINA_BINARY_DIR) + "/" + name + ".msh";
  io::MshWriteOptions wo;
  wo.tet2layer = &run.tet2layer;
  io::write_msh(layered, path, wo);
  Mesh m = io::read_mesh(path, &tet2layer);
  std::remove(path.c_str());
  return m;
}

// The step of tests/data with its sliding side, 5 thin layers.
LayerOptions step_options() {
  LayerOptions o;
  o.wall_tags = {1};
  o.slide_tags = {3};
  o.layers = 5;
  o.first_height = 4e-4;
  return o;
}

// Smooth wall: every layer point is in a recorded prism, so all go, the
// mesh has the original vertex count again, and layers built anew on it are
// as complete as on the original.
TEST(RemoveLayers, SphereLayersComeOutAndGoBackIn) {
  SphereCaseOptions so;
  so.n = 8;
  const Mesh original = generate_sphere_in_box(so);
  Mesh layered = original;
  build_layers(layered, test::sphere_wall_options(), true);
  ASSERT_GT(layered.num_verts(), original.num_verts());
  Mesh m = test::through_file(layered, "remove_sphere");
  const std::vector<int> depth = layer_depths(m, {7});
  EXPECT_EQ(*std::max_element(depth.begin(), depth.end()), 6);

  const LayerRemoval r = remove_layers(m, {7}, {});
  EXPECT_EQ(r.depth, 6);
  EXPECT_EQ(r.points, layered.num_verts() - original.num_verts());
  EXPECT_EQ(r.removed, r.points);
  EXPECT_EQ(r.kept.total(), 0);
  EXPECT_GT(r.prisms, 0);
  EXPECT_TRUE(m.hybrids.empty());
  test::expect_valid(m);
  EXPECT_EQ(live_verts(m), original.num_verts());
  EXPECT_EQ(m.num_tris(), original.num_tris());

  m.compact();
  const LayerRun again = build_layers(m, test::sphere_wall_options(), true);
  EXPECT_TRUE(again.report.valid);
  EXPECT_EQ(again.report.coverage.at(7).full_fraction, 1.0);
}

// Sharp wall with a sliding plane: the points of recorded prisms go (those
// on the plane collapse within it), every step keeps the mesh valid, the
// points only in tets stay and the layers can be built again.
TEST(RemoveLayers, StepWithASlidingPlane) {
  Mesh layered = test::gmsh_case("bl_step");
  const LayerOptions o = step_options();
  const Index before = layered.num_verts();
  build_layers(layered, o, true);
  Mesh m = test::through_file(layered, "remove_step");
  Index on_plane = 0;
  const std::vector<int> depth = layer_depths(m, {1});
  for (Index k = 0; k < m.num_tris(); ++k)
    if (m.tri2tag[k] == 3)
      for (int i = 0; i < 3; ++i) on_plane += depth[m.tri(k)[i]] > 0;
  EXPECT_GT(on_plane, 0);
  const LayerRemoval r = remove_layers(m, {1}, {3});
  test::expect_valid(m);
  EXPECT_GT(r.points, (layered.num_verts() - before) / 2);
  EXPECT_EQ(r.removed + r.kept.total(), r.points);
  EXPECT_GT(r.removed, r.points * 9 / 10);
  m.compact();
  const LayerRun again = build_layers(m, o, true);
  EXPECT_TRUE(again.report.valid);
}

// The same with the layer index the .msh output carries: every layer point
// is found, also those next to gap cells and merged columns that no prism
// record holds, and all of them go.
TEST(RemoveLayers, StepWithTheLayerIndexGoesWhole) {
  Mesh layered = test::gmsh_case("bl_step");
  const LayerOptions o = step_options();
  const Index before = layered.num_verts();
  const LayerRun run = build_layers(layered, o, false);
  std::vector<int> tet2layer;
  Mesh m = with_layer_index(layered, run, "remove_step_index", tet2layer);
  ASSERT_EQ(tet2layer.size(), static_cast<std::size_t>(m.num_tet_slots()));
  EXPECT_TRUE(m.hybrids.empty());  // tets only: the index alone finds them
  const LayerRemoval r = remove_layers(m, {1}, {3}, &tet2layer);
  test::expect_valid(m);
  EXPECT_EQ(r.depth, 5);
  // The new vertices are the layer points and those the volume improvement
  // added above the layers (split_tet_region), which stay.
  const Index added = run.report.volume_improvement.insertions;
  EXPECT_EQ(r.points, layered.num_verts() - before - added);
  EXPECT_EQ(r.removed, r.points);
  EXPECT_EQ(live_verts(m), before + added);
  m.compact();
  const LayerRun again = build_layers(m, o, false);
  EXPECT_TRUE(again.report.valid);
  EXPECT_EQ(again.report.coverage.at(1).full_fraction, run.report.coverage.at(1).full_fraction);
}

// Issue 5's cube (N = 20, growth 1.2, multi-normals) from the layer index:
// 3 of its 3,660 layer points could go into no lower neighbour (each such
// collapse inverts a tet); they go into a neighbour of their own layer or
// the volume, so every point goes, and layers built again are as complete.
TEST(RemoveLayers, CubePointsNoLowerNeighbourTakesGoSideways) {
  Mesh layered = test::gmsh_case("bl_cube");
  const LayerOptions o = test::cube_options(20);
  const Index before = layered.num_verts();
  const LayerRun run = build_layers(layered, o, false);
  std::vector<int> tet2layer;
  Mesh m = with_layer_index(layered, run, "remove_cube_index", tet2layer);
  const LayerRemoval r = remove_layers(m, {1}, {}, &tet2layer);
  test::expect_valid(m);
  EXPECT_EQ(r.depth, 20);
  EXPECT_EQ(r.points, layered.num_verts() - before - run.report.volume_improvement.insertions);
  EXPECT_EQ(r.kept.total(), 0) << r.kept.summary();
  EXPECT_EQ(r.removed, r.points);
  EXPECT_GT(r.sideways, 0);
  EXPECT_LT(r.sideways * 100, r.points);
  m.compact();
  const LayerRun again = build_layers(m, o, false);
  EXPECT_TRUE(again.report.valid);
  EXPECT_EQ(again.report.coverage.at(1).full_fraction, run.report.coverage.at(1).full_fraction);
}

// Across a reinsertion move (what `lamina project` does): the tets the move
// did not create keep their index, the cavity's new tets lose theirs unless
// they are an old tet again, and the carried index still removes the layers.
TEST(RemoveLayers, LayerIndexIsCarriedAcrossAMove) {
  SphereCaseOptions so;
  so.n = 8;
  Mesh m = generate_sphere_in_box(so);
  const LayerRun run = build_layers(m, test::sphere_wall_options(), false);
  const LayerIndexByVertices before(m, run.tet2layer);
  // A wall vertex slides a little on the sphere, through its thin layers.
  // Far enough (most of the way to a neighbour) for the cavity to grow.
  Index w = kInvalid, q = kInvalid;
  for (Index k = 0; k < m.num_tris() && w == kInvalid; ++k)
    if (m.tri2tag[k] == 7) w = m.tri(k)[0], q = m.tri(k)[1];
  ASSERT_NE(w, kInvalid);
  const Vec3 p = m.point(w), pq = m.point(q);
  Vec3 target;
  for (int d = 0; d < 3; ++d) target[d] = p[d] + 0.45 * (pq[d] - p[d]);
  const double radius = std::sqrt(target[0] * target[0] + target[1] * target[1] + target[2] * target[2]);
  for (double& x : target) x *= 0.5 / radius;  // back onto the sphere
  Reinserter reinserter(m);
  ASSERT_EQ(reinserter.move(w, target, MoveConstraint::surface(7)), Status::Applied);
  test::expect_valid(m);
  const std::vector<int> after = before.after(m);
  std::vector<char> created(m.num_tet_slots(), 0);
  for (Index t : reinserter.last_new_tets()) created[t] = 1;
  Index kept = 0, lost = 0;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t)) continue;
    if (!created[t] && t < static_cast<Index>(run.tet2layer.size())) {
      EXPECT_EQ(after[t], run.tet2layer[t]) << "tet " << t;
      kept += after[t] >= 0;
    }
    lost += created[t] && after[t] < 0;
  }
  EXPECT_GT(kept, 1000);
  EXPECT_GT(lost, 0);
  const LayerRemoval r = remove_layers(m, {7}, {}, &after);
  test::expect_valid(m);
  EXPECT_GT(r.removed, r.points * 9 / 10);
}

// The index finds only the layers of the walls asked for: layers on the
// sphere are no layers of a box side, and nothing is removed there.
TEST(RemoveLayers, AnotherWallsLayersAreLeftAlone) {
  SphereCaseOptions so;
  so.n = 8;
  Mesh m = generate_sphere_in_box(so);
  const Index before = m.num_verts();
  const LayerRun run = build_layers(m, test::sphere_wall_options(), false);
  const std::vector<int> sphere = layer_depths(m, {7}, {}, &run.tet2layer);
  EXPECT_EQ(std::count_if(sphere.begin(), sphere.end(), [](int d) { return d > 0; }), m.num_verts() - before);
  const std::vector<int> side = layer_depths(m, {1}, {}, &run.tet2layer);
  EXPECT_EQ(std::count_if(side.begin(), side.end(), [](int d) { return d > 0; }), 0);
  const LayerRemoval r = remove_layers(m, {1}, {}, &run.tet2layer);
  EXPECT_EQ(r.points, 0);
  EXPECT_EQ(live_verts(m), m.num_verts());
}

// Trailing-edge fans (bl_tip): the fan columns stand on no prism, only in
// the ridge gaps' hexahedra. From the element records alone (no layer
// index) every fan column point is found at its own layer through them.
TEST(RemoveLayers, FanColumnsAreFoundThroughHexahedra) {
  Mesh m = test::gmsh_case("bl_tip");
  LayerOptions o;
  o.wall_tags = {1};
  o.slide_tags = {3};
  o.layers = 4;
  o.first_height = 0.08 / 500;
  LayerBuilder b(m, o);
  b.run();
  b.record_hybrids();
  std::vector<std::pair<Index, int>> fan_points;  // (vertex, its layer)
  for (Index c = 0; c < static_cast<Index>(b.wall_verts().size()); ++c)
    for (int k = 1; b.is_fan_column(c) && k <= b.column_layers()[c]; ++k) fan_points.emplace_back(b.column_vertex(c, k), k);
  ASSERT_GT(fan_points.size(), 50u);
  const std::vector<int> depth = layer_depths(m, {1}, {3});
  Index at_layer = 0;
  for (const auto& [v, k] : fan_points) at_layer += depth[v] == k;
  EXPECT_EQ(at_layer, static_cast<Index>(fan_points.size()));
}

// A mesh without prisms has no layers to remove and is left as it is.
TEST(RemoveLayers, NothingOnATetMesh) {
  SphereCaseOptions so;
  so.n = 6;
  Mesh m = generate_sphere_in_box(so);
  const Mesh before = m;
  const LayerRemoval r = remove_layers(m, {7}, {});
  EXPECT_EQ(r.points, 0);
  EXPECT_EQ(r.prisms, 0);
  EXPECT_TRUE(m.same_content(before));
}

}  // namespace
}  // namespace lamina
