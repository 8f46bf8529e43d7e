// Hybrid output (layers/conform.cpp, layers/run.cpp): which layer elements
// are written whole, and input prisms the layers re-mesh.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "io/msh.hpp"
#include "layer_test_util.hpp"
#include "layers/layers.hpp"
#include "layers/run.hpp"
#include "mesh/hybrid.hpp"
#include "mesh/quality.hpp"
#include "mesh/generate.hpp"

namespace lamina {
namespace {

// Hybrid output on sharp geometry. The multi-normal gap cells are written
// whole too: prisms in the first layer and at 3-column corners, hexahedra
// along the ridges above (the paper's Fig. 11). A ridge's top hex meets the
// volume's tets: where the two across its top quad stand on it with one apex
// they flip to its cut (never to a worse pair). Where a cell cannot be
// written whole it is re-cut as tets to what its neighbours need, so the
// prisms beside it are still written whole.
// Before hexahedra, a gap cell written as tets forced its cuts on the prisms
// around it: 3,164 of the cube's 5,160 prisms were written whole (and 114
// before prisms were re-cut as tets). Reading the file back gives the same
// tets.
TEST(HybridOutput, CubeLayersAreWrittenAsPrismsAndHexahedra) {
  Mesh m = test::gmsh_case("bl_cube");
  const LayerOptions o = test::cube_options(6);
  LayerBuilder b(m, o);
  b.run();
  // The worst tet outside the layers: the flips that let a ridge's top hex
  // be written whole must not make it worse.
  auto worst_volume_tet = [&] {
    double w = 1;
    for (Index t = 0; t < m.num_tet_slots(); ++t)
      if (m.tet_alive(t) && !b.frozen().contains(t)) w = std::min(w, tet_mean_ratio(m, t));
    return w;
  };
  const double worst_before = worst_volume_tet();
  b.record_hybrids();
  EXPECT_GE(worst_volume_tet(), worst_before);
  m.build_adjacency();
  test::expect_valid(m);
  const std::vector<Index> covered = tet2hybrid(m);
  Index face_prisms = 0, face_whole = 0, gap_hexes = 0, hexes_whole = 0, top_hexes = 0, top_whole = 0;
  for (const LayerElement& e : b.elements()) {
    if (e.is_tet || !e.complete) continue;
    const bool whole = covered[e.tets[0]] != kInvalid && m.hybrids[covered[e.tets[0]]].type == e.type;
    if (e.base == ElementBase::Face && e.type == HybridType::Prism) face_prisms += 1, face_whole += whole;
    if (e.base != ElementBase::Edge || e.type != HybridType::Hex) continue;
    gap_hexes += 1, hexes_whole += whole;
    if (e.layer == o.layers - 1) top_hexes += 1, top_whole += whole;
  }
  Index wall = 0;
  for (Index k = 0; k < m.num_tris(); ++k) wall += m.tri2tag[k] == 1;
  EXPECT_EQ(face_prisms, 6 * wall);
  EXPECT_EQ(face_whole, face_prisms);
  EXPECT_GT(gap_hexes, 0);
  EXPECT_GE(10 * hexes_whole, 9 * gap_hexes) << hexes_whole << " of " << gap_hexes;
  // The top hexes meet the volume's tets: whole only where those flip (41
  // of 48; 25 without the flips).
  EXPECT_GT(top_hexes, 0);
  EXPECT_GE(4 * top_whole, 3 * top_hexes) << top_whole << " of " << top_hexes;
  for (const HybridElement& h : m.hybrids) {
    if (h.type != HybridType::Hex) continue;
    EXPECT_TRUE(hybrid_corners_consistent(m, h.type, h.verts.data()));
  }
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
