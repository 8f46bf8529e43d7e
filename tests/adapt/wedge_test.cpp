// The moving-bottom demo (paper Fig. 5): validity, removed layers, exact targets.
#include "adapt/wedge.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include "mesh/check.hpp"

namespace lamina {
namespace {

TEST(Wedge, ProfilesVanishAtTheEndsAndPeakInTheMiddle) {
  for (WedgeProfile p : {WedgeProfile::Sine, WedgeProfile::Parabola}) {
    EXPECT_EQ(wedge_profile(p, 0.3, 0, 0, 3), 0.0);
    EXPECT_EQ(wedge_profile(p, 0.3, 3, 0, 3), 0.0);
    EXPECT_DOUBLE_EQ(wedge_profile(p, 0.3, 1.5, 0, 3), 0.3);
  }
  EXPECT_DOUBLE_EQ(wedge_profile(WedgeProfile::Sine, 0.3, 0.5, 0, 3), 0.15);
  EXPECT_NEAR(wedge_profile(WedgeProfile::Parabola, 0.3, 0.5, 0, 3), 4 * 0.3 * 5.0 / 36, 1e-15);
  EXPECT_EQ(wedge_profile(WedgeProfile::Sine, -0.3, 1.5, 0, 3), -0.3);
}

TEST(Wedge, InwardSineRemovesLayersInOneShot) {
  WedgeOptions o;
  Mesh m = make_wedge_box(o);
  const Index verts_before = m.num_verts();
  const WedgeStepReport r = move_bottom(m, WedgeProfile::Sine, 0.3, o);
  std::cout << r.summary() << "\n";
  EXPECT_TRUE(r.valid) << r.validity;
  EXPECT_TRUE(check_mesh(m).ok());
  // Bottom vertices off the x ends: (nx - 1) columns of (ny + 1) vertices.
  EXPECT_EQ(r.bottom_vertices, (o.nx - 1) * (o.ny + 1));
  EXPECT_GE(r.applied_fraction(), 0.95) << r.status.summary();
  EXPECT_EQ(r.on_profile, r.applied);
  // The peak reaches z = 0.3: the layers at z = 0.1 and 0.2 under it go.
  EXPECT_GT(r.removed_vertices, 2 * (o.ny + 1));
  EXPECT_LT(r.tets_after, r.tets_before);
  m.compact();
  EXPECT_EQ(m.num_verts(), verts_before - r.removed_vertices);
  EXPECT_TRUE(check_mesh(m).ok());
}

TEST(Wedge, ParabolaInwardThenOutward) {
  WedgeOptions o;
  o.nx = 15;
  o.ny = 5;
  o.nz = 5;
  Mesh m = make_wedge_box(o);
  const WedgeStepReport in = move_bottom(m, WedgeProfile::Parabola, 0.3, o, "in");
  std::cout << in.summary() << "\n";
  EXPECT_TRUE(in.valid) << in.validity;
  EXPECT_GT(in.removed_vertices, 0);
  EXPECT_GE(in.applied_fraction(), 0.9);
  const WedgeStepReport out = move_bottom(m, WedgeProfile::Parabola, -0.3, o, "out");
  std::cout << out.summary() << "\n";
  EXPECT_TRUE(out.valid) << out.validity;
  EXPECT_EQ(out.on_profile, out.applied);
  EXPECT_GE(out.applied_fraction(), 0.5) << out.status.summary();
  EXPECT_TRUE(check_mesh(m).ok());
}

TEST(Wedge, DemoRunsAreValidAndCompacted) {
  WedgeOptions o;
  o.nx = 12;
  o.ny = 4;
  o.nz = 4;
  const auto runs = run_wedge_demo(o, 0.3);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[1].steps.size(), 2u);
  for (const auto& run : runs) {
    EXPECT_TRUE(check_mesh(run.mesh).ok()) << run.name;
    for (VertexClass k : run.mesh.vert2class) EXPECT_NE(k, VertexClass::Dead);
    for (const auto& s : run.steps) EXPECT_TRUE(s.valid) << s.summary();
  }
}

}  // namespace
}  // namespace lamina
