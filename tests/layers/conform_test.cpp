// Hybrid output (layers/conform.cpp, layers/run.cpp): which layer elements
// are written whole, and input prisms the layers re-mesh.
#include <gtest/gtest.h>

#include <string>

#include "io/msh.hpp"
#include "layer_test_util.hpp"
#include "layers/run.hpp"
#include "mesh/generate.hpp"

namespace lamina {
namespace {

LayerOptions sphere_options() {
  LayerOptions o;
  o.wall_tags = {7};
  o.layers = 6;
  o.first_height = 2e-3;
  return o;
}

// Hybrid output on sharp geometry: prisms next to the multi-normal gap cells
// (written as tets) are cut to what those tets need, so the rest of the wall
// is still written as prisms; before, one such cell cascaded to its whole
// layer (the cube: 114 of 5160 prisms). Reading the file back gives the
// same tets.
TEST(HybridOutput, MostCubePrismsAreWrittenWhole) {
  Mesh m = test::gmsh_case("bl_cube");
  LayerOptions o;
  o.wall_tags = {1};
  o.layers = 6;
  o.first_height = 5e-4;
  const LayerRun run = build_layers(m, o, true);
  ASSERT_TRUE(run.report.valid);
  Index prisms = 0;
  for (const HybridElement& h : m.hybrids) prisms += h.type == HybridType::Prism;
  Index wall = 0;
  for (Index k = 0; k < m.num_tris(); ++k) wall += m.tri2tag[k] == 1;
  EXPECT_GT(prisms, wall * 6 / 2);
  test::expect_hybrid_roundtrip(m, "conform_cube_hybrid");
}

// Layers on a mesh that already has prisms elsewhere: records the cavities
// re-meshed are dropped, and the run reports the mesh valid.
TEST(HybridOutput, PrismsOfTheInputReMeshedByTheLayersAreDropped) {
  SphereCaseOptions so;
  so.n = 8;
  Mesh layered = generate_sphere_in_box(so);
  build_layers(layered, sphere_options(), true);
  Mesh m = test::through_file(layered, "conform_relayer");
  const LayerRun run = build_layers(m, sphere_options(), true);
  EXPECT_TRUE(run.report.valid);
  test::expect_valid(m);
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) EXPECT_TRUE(hybrid_intact(m, h));
}

}  // namespace
}  // namespace lamina
