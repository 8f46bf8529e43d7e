// Shared helpers of the adapt tests: gmsh fixtures made at test time into the
// build directory, and the analytic model of the sphere-in-box case.
#pragma once

#include <cmath>
#include <cstdlib>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "geometry/analytic.hpp"
#include "io/mesh_io.hpp"
#include "mesh/classify.hpp"
#include "mesh/mesh.hpp"
#include "operators/reinsert.hpp"

namespace lamina::test {

inline std::string fixture_dir() { return std::string(LAMINA_BINARY_DIR) + "/tests/adapt_fixtures"; }
inline std::string data_dir() { return std::string(LAMINA_SOURCE_DIR) + "/tests/data"; }

// Runs a shell command; fails the test (returns false) when it does not exit 0.
inline bool run(const std::string& command) {
  const int rc = std::system((command + " > /dev/null 2>&1").c_str());
  EXPECT_EQ(rc, 0) << "command failed: " << command;
  return rc == 0;
}

// The sphere-in-box case of tests/data/proj_sphere_box.geo at size h: the
// coarse gmsh mesh and its linear refinement. `name` keeps the files of
// test cases that ctest runs in parallel apart.
struct SphereCase {
  std::string coarse, fine;
};
inline SphereCase sphere_case(double h, const std::string& name) {
  const std::string dir = fixture_dir();
  const std::string stem = dir + "/" + name + "_h" + std::to_string(static_cast<int>(std::lround(1000 * h)));
  SphereCase c{stem + "_coarse.msh", stem + "_fine.msh"};
  run("mkdir -p " + dir);
  run(std::string(LAMINA_GMSH) + " -3 " + data_dir() + "/proj_sphere_box.geo -setnumber h " + std::to_string(h) +
      " -o " + c.coarse + " -format msh41");
  run(std::string(LAMINA_GMSH) + " " + c.coarse + " -refine -o " + c.fine + " -format msh41");
  return c;
}

constexpr double kSphereRadius = 0.5;
constexpr Index kSphereTag = 7;

// Box faces 1..6 as planes, the box edges as lines (curves 101..112, with
// the ridge map filled), the sphere (tag 7) of radius 0.5.
inline geom::AnalyticGeometry sphere_box_model(std::map<std::pair<Index, Index>, Index>* ridge_curves = nullptr) {
  geom::AnalyticGeometry g;
  for (int d = 0; d < 3; ++d)
    for (int s = 0; s < 2; ++s) {
      Vec3 p{0, 0, 0}, n{0, 0, 0};
      p[d] = s ? 1 : -1;
      n[d] = s ? 1 : -1;
      g.add_plane(2 * d + 1 + s, p, n);
    }
  g.add_sphere(kSphereTag, {0, 0, 0}, kSphereRadius, false);
  Index curve = 101;
  for (int d0 = 0; d0 < 3; ++d0)
    for (int d1 = d0 + 1; d1 < 3; ++d1)
      for (int s0 = 0; s0 < 2; ++s0)
        for (int s1 = 0; s1 < 2; ++s1) {
          Vec3 p{0, 0, 0}, dir{0, 0, 0};
          p[d0] = s0 ? 1 : -1;
          p[d1] = s1 ? 1 : -1;
          dir[3 - d0 - d1] = 1;
          g.add_line(curve, p, dir);
          if (ridge_curves) (*ridge_curves)[{2 * d0 + 1 + s0, 2 * d1 + 1 + s1}] = curve;
          ++curve;
        }
  return g;
}

inline double radius(const Vec3& p) { return std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]); }

// Inserts a point at r_v + h radially above every sphere vertex (a thin
// layer of cells on the wall); returns how many insertions applied.
inline Index add_wall_layer(Mesh& m, double h, StatusCounts& counts) {
  classify_vertices(m);
  Reinserter ins(m);
  Index applied = 0;
  for (Index v : surface_vertices(m, kSphereTag)) {
    const Vec3 p = m.point(v);
    const double r = radius(p);
    const Vec3 q{p[0] * (r + h) / r, p[1] * (r + h) / r, p[2] * (r + h) / r};
    const Status s = ins.insert(q, m.vert2tet[v]);
    counts.add(s);
    applied += s == Status::Applied;
  }
  return applied;
}

}  // namespace lamina::test
