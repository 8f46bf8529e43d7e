// Hybrid output (layers/conform.cpp, layers/run.cpp): which layer elements
// are written whole, and input prisms the layers re-mesh.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/msh.hpp"
#include "layer_test_util.hpp"
#include "layers/run.hpp"
#include "mesh/generate.hpp"

namespace lamina {
namespace {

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

// Sharp cases with thick layers (pyramids where columns stop or merge, gap
// cells, a sliding plane): what is written whole and what is written as
// re-cut tets read back as exactly these tets, and the mesh stays valid.
TEST(HybridOutput, SharpThickLayersReadBackAsWritten) {
  struct Case {
    const char* name;
    std::vector<Index> slides;
    double h0;
  };
  for (const Case& c : {Case{"bl_step", {3}, 4e-4}, Case{"bl_saddle", {}, 6e-4}}) {
    Mesh m = test::gmsh_case(c.name);
    LayerOptions o;
    o.wall_tags = {1};
    o.slide_tags = c.slides;
    o.layers = 10;
    o.growth = 1.3;
    o.first_height = c.h0 * 8;  // thicker than the wall cells: merges and stops
    const LayerRun run = build_layers(m, o, true);
    ASSERT_TRUE(run.report.valid) << c.name;
    Index prisms = 0, pyramids = 0;
    for (const HybridElement& h : m.hybrids) {
      prisms += h.type == HybridType::Prism;
      pyramids += h.type == HybridType::Pyramid;
    }
    EXPECT_GT(prisms, 0) << c.name;
    if (c.slides.empty()) {
      EXPECT_GT(pyramids, 0) << c.name;  // the saddle's stopped columns
    }
    test::expect_valid(m);
    test::expect_hybrid_roundtrip(m, std::string("conform_thick_") + c.name);
  }
}

// Layers on a mesh that already has prisms elsewhere: records the cavities
// re-meshed are dropped, and the run reports the mesh valid.
TEST(HybridOutput, PrismsOfTheInputReMeshedByTheLayersAreDropped) {
  SphereCaseOptions so;
  so.n = 8;
  Mesh layered = generate_sphere_in_box(so);
  build_layers(layered, test::sphere_wall_options(), true);
  Mesh m = test::through_file(layered, "conform_relayer");
  const LayerRun run = build_layers(m, test::sphere_wall_options(), true);
  EXPECT_TRUE(run.report.valid);
  test::expect_valid(m);
  for (Index h = 0; h < static_cast<Index>(m.hybrids.size()); ++h) EXPECT_TRUE(hybrid_intact(m, h));
}

}  // namespace
}  // namespace lamina
