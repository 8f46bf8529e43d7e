// Boundary layers through PETSc: the layered sphere case, written as Gmsh
// MSH 4.1 (simplicial and hybrid) and as HDF5, loaded by DMPlex and passed
// through DMPlexCheckSymmetry / Skeleton / Faces / Geometry.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>

#include "io/msh.hpp"
#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "mesh/hybrid.hpp"
#include "plex/plex.hpp"
#include "plex_test_util.hpp"

namespace lamina::plex {
namespace {

namespace fs = std::filesystem;

constexpr int kLayers = 3;
constexpr Index kWallTag = 7;

std::string scratch_dir() {
  const fs::path dir = fs::path(LAMINA_BINARY_DIR) / "tests" / ("plex_layers_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir.string();
}

struct Layered {
  Mesh mesh;            // compacted
  Index wall_tris = 0;  // triangles with the wall tag
  Index prisms = 0;     // prisms built (all layers)
};

// The built-in sphere case with 3 layers (h0 1e-3) on the sphere; hybrid
// records (prisms only on a sphere) when asked. Fails the test when the
// layers did not build fully, so the PETSc checks below see real layers.
Layered layered_sphere(bool hybrid) {
  Layered out;
  out.mesh = generate_sphere_in_box();
  LayerOptions o;
  o.layers = kLayers;
  o.first_height = 1e-3;
  o.growth = 1.2;
  o.wall_tags = {kWallTag};
  LayerBuilder b(out.mesh, o);
  b.run();
  const LayerReport r = make_layer_report(out.mesh, b, o);
  EXPECT_TRUE(r.valid);
  EXPECT_EQ(r.coverage.at(kWallTag).full_fraction, 1.0);
  for (const LayerStats& s : b.stats()) out.prisms += s.prisms;
  if (hybrid) b.record_hybrids();
  out.mesh.compact();
  out.mesh.build_adjacency();
  for (Index k = 0; k < out.mesh.num_tris(); ++k) out.wall_tris += out.mesh.tri2tag[k] == kWallTag;
  EXPECT_EQ(out.prisms, kLayers * out.wall_tris);
  return out;
}

// Cells of dm by polytope type.
std::map<DMPolytopeType, PetscInt> cell_types(DM dm) {
  std::map<DMPolytopeType, PetscInt> n;
  PetscInt cStart, cEnd;
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  for (PetscInt c = cStart; c < cEnd; ++c) {
    DMPolytopeType t;
    DMPlexGetCellType(dm, c, &t);
    ++n[t];
  }
  return n;
}

PetscInt num_vertices(DM dm) {
  PetscInt vStart, vEnd;
  DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd);
  return vEnd - vStart;
}

// PETSc's Gmsh reader, errors returned instead of aborting.
PetscErrorCode load_gmsh(const std::string& path, DM* dm) {
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  const PetscErrorCode ierr = DMPlexCreateGmshFromFile(PETSC_COMM_SELF, path.c_str(), PETSC_TRUE, dm);
  PetscPopErrorHandler();
  return ierr;
}

TEST(PlexLayers, SimplicialMshLoadsInDMPlexAndPassesChecks) {
  const std::string dir = scratch_dir();
  const Layered l = layered_sphere(false);
  ASSERT_TRUE(l.mesh.hybrids.empty());
  const std::string path = dir + "/sphere_layers.msh";
  io::write_msh(l.mesh, path);
  DM dm = nullptr;
  ASSERT_EQ(load_gmsh(path, &dm), 0);
  const auto types = cell_types(dm);
  ASSERT_EQ(types.size(), 1u);
  EXPECT_EQ(types.begin()->first, DM_POLYTOPE_TETRAHEDRON);
  EXPECT_EQ(types.begin()->second, l.mesh.num_live_tets());
  EXPECT_EQ(num_vertices(dm), l.mesh.num_verts());
  // The wall keeps its tag: Face Sets 7 has every wall triangle.
  const auto faces = test::global_stratum_sizes(dm, "Face Sets");
  ASSERT_TRUE(faces.count(kWallTag));
  EXPECT_EQ(faces.at(kWallTag), l.wall_tris);
  EXPECT_EQ(test::check_dm(dm), 0);
  DMDestroy(&dm);
  fs::remove_all(dir);
}

TEST(PlexLayers, Hdf5PathLoadsAndPassesChecks) {
  const std::string dir = scratch_dir();
  const Layered l = layered_sphere(false);
  const std::string path = dir + "/sphere_layers.h5";
  write_mesh_h5(l.mesh, path);
  DM dm = nullptr;
  ASSERT_EQ(read_dmplex_h5(PETSC_COMM_SELF, path, &dm), 0);
  const auto types = cell_types(dm);
  ASSERT_EQ(types.size(), 1u);
  EXPECT_EQ(types.begin()->second, l.mesh.num_live_tets());
  EXPECT_EQ(num_vertices(dm), l.mesh.num_verts());
  EXPECT_EQ(test::global_stratum_sizes(dm, "Face Sets").at(kWallTag), l.wall_tris);
  EXPECT_EQ(test::check_dm(dm), 0);
  DMDestroy(&dm);
  // And back to a Mesh: the same layered mesh, still valid.
  const Mesh back = read_mesh_h5(path);
  EXPECT_EQ(test::canonical_difference(back, l.mesh), "");
  const ValidityReport report = check_mesh(back);
  EXPECT_TRUE(report.ok()) << report.summary();
  fs::remove_all(dir);
}

// Loads the hybrid file with PETSc's Gmsh reader, prisms as tensor prisms
// (-dm_plex_gmsh_hybrid 1, the 3.18 default) or as plain prisms, and checks
// cell counts, the wall label and DMPlexCheck*.
void expect_hybrid_loads(const std::string& path, const Layered& l, Index prisms, bool tensor) {
  PetscOptionsSetValue(nullptr, "-dm_plex_gmsh_hybrid", tensor ? "1" : "0");
  DM dm = nullptr;
  const PetscErrorCode ierr = load_gmsh(path, &dm);
  PetscOptionsClearValue(nullptr, "-dm_plex_gmsh_hybrid");
  ASSERT_EQ(ierr, 0);
  auto types = cell_types(dm);
  const DMPolytopeType prism = tensor ? DM_POLYTOPE_TRI_PRISM_TENSOR : DM_POLYTOPE_TRI_PRISM;
  EXPECT_EQ(types[prism], prisms);
  EXPECT_EQ(types[DM_POLYTOPE_TETRAHEDRON], l.mesh.num_live_tets() - 3 * prisms);
  PetscInt cStart, cEnd;
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  EXPECT_EQ(cEnd - cStart, types[prism] + types[DM_POLYTOPE_TETRAHEDRON]) << "no other cell types";
  EXPECT_EQ(num_vertices(dm), l.mesh.num_verts());
  EXPECT_EQ(test::global_stratum_sizes(dm, "Face Sets").at(kWallTag), l.wall_tris);
  EXPECT_EQ(test::check_dm(dm), 0);
  DMDestroy(&dm);
}

TEST(PlexLayers, HybridPrismMshLoadsInDMPlexAndPassesChecks) {
  const std::string dir = scratch_dir();
  const Layered l = layered_sphere(true);
  Index prisms = 0;
  for (const HybridElement& h : l.mesh.hybrids) prisms += h.type == HybridType::Prism;
  ASSERT_EQ(prisms, static_cast<Index>(l.mesh.hybrids.size())) << "the sphere case yields prisms only";
  ASSERT_EQ(prisms, l.prisms);
  const std::string path = dir + "/sphere_layers_hybrid.msh";
  io::write_msh(l.mesh, path);
  {
    SCOPED_TRACE("tensor prisms");
    expect_hybrid_loads(path, l, prisms, true);
  }
  {
    SCOPED_TRACE("plain prisms");
    expect_hybrid_loads(path, l, prisms, false);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace lamina::plex
