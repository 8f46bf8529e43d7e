// Shared checks of the layer tests.
#pragma once

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>

#include "base/error.hpp"
#include "io/mesh_io.hpp"
#include "io/msh.hpp"
#include "layers/features.hpp"
#include "layers/layers.hpp"
#include "layers/skew.hpp"
#include "mesh/check.hpp"
#include "mesh/hybrid.hpp"

namespace lamina::test {

inline void expect_valid(const Mesh& m) {
  const ValidityReport r = check_mesh(m);
  EXPECT_TRUE(r.ok()) << r.summary();
}

// The skew targets as the closing notes propose to restate them: max(45,
// b + 1) deg at ridges and corners and max(10, b + 1) on smooth parts, b
// the wall vertex's bound (wall_skew_bounds). Returns the largest margin
// (skew - target) over the prism lateral edges, the edge in *at and their
// number in *edges.
inline double worst_restated_skew_margin(const Mesh& m, const LayerBuilder& b, const LayerOptions& o,
                                         LateralEdgeSkew* at, Index* edges) {
  const InterfaceSurface s = wall_interface(m, o.wall_tags);
  const FeatureReport f = detect_features(m, s);
  const std::vector<double> bound = wall_skew_bounds(m, b);
  double worst = -INFINITY;
  *edges = 0;
  for (const LateralEdgeSkew& e : lateral_edge_skews(m, b)) {
    EXPECT_NE(e.column, kInvalid);
    if (e.column == kInvalid) continue;
    const FeatureVertex* fv = f.find(b.wall_verts()[e.column]);
    const bool feature = fv && (fv->ridge || fv->corner || fv->saddle);
    const double margin = e.skew_deg - std::max(feature ? 45.0 : 10.0, bound[e.column] + 1.0);
    if (margin > worst) worst = margin, *at = e;
    ++*edges;
  }
  return worst;
}

// Runs gmsh -3 on tests/data/<name>.geo (with gmsh arguments `args`) into
// the build dir and reads the mesh (adjacency built, boundary triangles
// oriented outward).
inline Mesh gmsh_case(const std::string& name, const std::string& args = "") {
  const std::string out =
      std::string(LAMINA_BINARY_DIR) + "/tests/case_" + std::to_string(::getpid()) + "_" + name + ".msh";
  const std::string cmd = "gmsh -3 " + std::string(LAMINA_SOURCE_DIR) + "/tests/data/" + name + ".geo " + args +
                          " -o " + out + " -format msh41 > " + out + ".log 2>&1";
  if (std::system(cmd.c_str()) != 0) throw_error("gmsh failed: ", cmd);
  Mesh m = io::read_mesh(out);
  std::remove(out.c_str());
  std::remove((out + ".log").c_str());
  return m;
}

// Thick layers on the cylinder of tests/data/bl_cyl.geo (wall 1, symmetry
// plane 3; wall size 0.1): 20 layers from h0 = 1e-3 at growth 1.3.
inline LayerOptions cylinder_options() {
  LayerOptions o;
  o.layers = 20;
  o.growth = 1.3;
  o.first_height = 1e-3;
  o.wall_tags = {1};
  o.slide_tags = {3};
  return o;
}

// Layers on the cube body of tests/data/bl_cube.geo (wall 1) from issue 5's
// first height 5e-4, growth 1.2.
inline LayerOptions cube_options(int layers) {
  LayerOptions o;
  o.wall_tags = {1};
  o.layers = layers;
  o.first_height = 5e-4;
  o.growth = 1.2;
  return o;
}

// Layers on the sphere of generate_sphere_in_box (tag 7).
inline LayerOptions sphere_wall_options(int layers = 6, double first_height = 2e-3) {
  LayerOptions o;
  o.wall_tags = {7};
  o.layers = layers;
  o.first_height = first_height;
  return o;
}

// m written as MSH and read back as every command reads it (adjacency
// built): a layered mesh as a user's file has it.
inline Mesh through_file(const Mesh& m, const std::string& name) {
  const std::string path = std::string(LAMINA_BINARY_DIR) + "/" + name + "_" + std::to_string(::getpid()) + ".msh";
  io::write_msh(m, path);
  Mesh back = io::read_mesh(path);
  std::remove(path.c_str());
  return back;
}

// Writes m (hybrids recorded) as MSH, reads it back and expects the same
// mesh at element level: valid, the same coordinates, the same hybrids (as
// vertex lists), the same tets outside them, the same boundary triangles.
inline void expect_hybrid_roundtrip(const Mesh& m, const std::string& name) {
  Mesh compact = m;
  compact.compact();
  const std::string path = std::string(LAMINA_BINARY_DIR) + "/" + name + ".msh";
  io::write_msh(compact, path);
  Mesh back = io::read_msh(path);
  std::remove(path.c_str());
  back.build_adjacency();
  expect_valid(back);
  EXPECT_EQ(back.vert2coords, compact.vert2coords);
  auto hybrids = [](const Mesh& x) {
    std::multiset<std::array<Index, kMaxHybridVerts>> s;
    for (const auto& h : x.hybrids) s.insert(h.verts);
    return s;
  };
  EXPECT_EQ(hybrids(back), hybrids(compact));
  auto plain_tets = [](const Mesh& x) {
    std::multiset<std::set<Index>> s;
    const std::vector<Index> covered = tet2hybrid(x);
    for (Index t = 0; t < x.num_tet_slots(); ++t)
      if (x.tet_alive(t) && covered[t] == kInvalid) s.insert(std::set<Index>(x.tet(t), x.tet(t) + 4));
    return s;
  };
  EXPECT_EQ(plain_tets(back), plain_tets(compact));
  EXPECT_EQ(back.num_tris(), compact.num_tris());
}

}  // namespace lamina::test
