// Reprojection onto the ONERA M6 STEP (OpenCASCADE) through a boundary layer
// of aspect ratio ~1e4 on the wing: the construction of the sphere test (b)
// on a real CAD model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>

#include "adapt/reproject.hpp"
#include "adapt_test_util.hpp"
#include "geometry/mapping.hpp"
#include "geometry/occ.hpp"
#include "mesh/check.hpp"
#include "mesh/classify.hpp"
#include "mesh/quality.hpp"

namespace lamina {
namespace {

bool is_wing(Index tag) { return tag >= 3; }  // 1: far field, 2: symmetry plane

// Area-weighted normal of the wing triangles at each vertex, pointing into
// the domain (triangles are oriented outward); zero off the wing.
std::vector<Vec3> inward_normals(const Mesh& m) {
  std::vector<Vec3> vert2normal(m.num_verts(), Vec3{0, 0, 0});
  for (Index k = 0; k < m.num_tris(); ++k) {
    if (!is_wing(m.tri2tag[k])) continue;
    const Vec3 a = m.point(m.tri(k)[0]), b = m.point(m.tri(k)[1]), c = m.point(m.tri(k)[2]);
    const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3 n{u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < 3; ++d) vert2normal[m.tri(k)[i]][d] -= n[d];
  }
  for (Vec3& n : vert2normal) {
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len > 0)
      for (double& x : n) x /= len;
  }
  return vert2normal;
}

double mean_wing_edge(const Mesh& m) {
  double sum = 0;
  Index n = 0;
  for (Index k = 0; k < m.num_tris(); ++k) {
    if (!is_wing(m.tri2tag[k])) continue;
    for (int i = 0; i < 3; ++i) {
      const Vec3 a = m.point(m.tri(k)[i]), b = m.point(m.tri(k)[(i + 1) % 3]);
      sum += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
      ++n;
    }
  }
  return sum / n;
}

TEST(ReprojectCad, OneraM6ThroughALayerOfAspectRatio1e4) {
  if (!std::ifstream(LAMINA_M6_STEP)) GTEST_SKIP() << "no model at " << LAMINA_M6_STEP;
  const std::string dir = test::fixture_dir();
  const std::string coarse = dir + "/m6_layer_coarse.msh", fine = dir + "/m6_layer_fine.msh";
  ASSERT_TRUE(test::run("mkdir -p " + dir));
  ASSERT_TRUE(test::run(std::string(LAMINA_GMSH) + " -3 " + test::data_dir() + "/proj_m6.geo -setstring cad " +
                        LAMINA_M6_STEP + " -setnumber h 0.1 -o " + coarse + " -format msh41"));
  ASSERT_TRUE(test::run(std::string(LAMINA_GMSH) + " " + coarse + " -refine -o " + fine + " -format msh41"));
  Mesh m = io::read_mesh(fine);

  // The layer: one point at height h along the inward normal over every wing vertex.
  classify_vertices(m);
  const std::vector<Vec3> normals = inward_normals(m);
  const double h = 1e-4 * mean_wing_edge(m);
  Reinserter inserter(m);
  StatusCounts inserted;
  const Index nv = m.num_verts();
  for (Index v = 0; v < nv; ++v) {
    const Vec3& n = normals[v];
    if (n == Vec3{0, 0, 0}) continue;
    const Vec3 p = m.point(v);
    inserted.add(inserter.insert({p[0] + h * n[0], p[1] + h * n[1], p[2] + h * n[2]}, m.vert2tet[v]));
  }
  std::cout << "layer of height " << h << ": " << inserted.summary() << "\n";
  EXPECT_GE(inserted[Status::Applied], inserted.total() * 9 / 10);
  ASSERT_TRUE(check_mesh(m).ok());
  EXPECT_GE(quality_report(m).all.aspect_ratio.max, 1e3);

  const geom::OccGeometry cad(LAMINA_M6_STEP);
  geom::MapOptions map_options;
  map_options.tolerance = 1e-2;
  geom::TagMapping mapping = geom::map_tags_to_faces(m, cad, geom::MapMode::GmshEntityTags, map_options);
  ASSERT_TRUE(mapping.complete()) << mapping.report();
  const geom::MappedGeometry model(cad, std::move(mapping));
  const ReprojectReport r = reproject_surface(m, model);
  std::cout << r.summary();
  EXPECT_GT(r.before.max, 1e-3);
  double wing_before = 0;
  for (const auto& [tag, d] : r.before.max_by_tag)
    if (is_wing(tag)) wing_before = std::max(wing_before, d);
  EXPECT_GT(wing_before, 100 * h);  // wall moves much larger than the layer
  EXPECT_LT(r.after.max, 1e-4);      // the STEP's edge tolerances remain
  EXPECT_LE(r.final_status.declined(), r.candidates / 100) << r.final_status.summary();
  const ValidityReport check = check_mesh(m);
  EXPECT_TRUE(check.ok()) << check.summary();
}

}  // namespace
}  // namespace lamina
