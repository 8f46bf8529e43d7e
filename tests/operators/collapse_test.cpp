// Edge collapse: valid out or declined untouched.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "operators/collapse.hpp"
#include "operators_test_util.hpp"

namespace lamina {
namespace {

// Per vertex: the surface tags of its boundary triangles.
std::vector<std::set<Index>> vertex_tags(const Mesh& m) {
  std::vector<std::set<Index>> out(m.num_verts());
  for (Index k = 0; k < m.num_tris(); ++k)
    for (int i = 0; i < 3; ++i) out[m.tri(k)[i]].insert(m.tri2tag[k]);
  return out;
}

std::set<Index> neighbours(const Mesh& m, Index v) {
  std::set<Index> out;
  for (Index t : m.ball(v))
    for (int i = 0; i < 4; ++i)
      if (m.tet(t)[i] != v) out.insert(m.tet(t)[i]);
  return out;
}

void expect_untouched(const Mesh& m, const Mesh& before) {
  std::string why;
  EXPECT_TRUE(m.same_content(before, &why)) << why;
  EXPECT_EQ(m.tet2tets, before.tet2tets);
  EXPECT_EQ(m.vert2tet, before.vert2tet);
}

// Every interior edge of a jittered box, both ways: an applied collapse
// leaves a valid mesh with the same volume and boundary and one vertex
// fewer; a declined one leaves the mesh as it was. Both must happen.
TEST(Collapse, EveryInteriorEdgeOfAJitteredBox) {
  Mesh m = generate_box(4);
  const auto tags = vertex_tags(m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.06, 0.06);
  for (Index v = 0; v < m.num_verts(); ++v)
    if (tags[v].empty()) {
      Vec3 p = m.point(v);
      for (double& x : p) x += jitter(rng);
      m.set_point(v, p);
    }
  ASSERT_TRUE(check_mesh(m).ok());
  const double volume = test::total_volume(m);
  const auto boundary = test::boundary_of(m);
  int applied = 0, inverted = 0;
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (!tags[v].empty()) continue;
    for (Index u : neighbours(m, v)) {
      Mesh c = m;
      const Index shell = static_cast<Index>(m.shell(u, v).size());
      const Status s = collapse_vertex(c, v, u);
      if (s == Status::Applied) {
        ++applied;
        const ValidityReport r = check_mesh(c);
        ASSERT_TRUE(r.ok()) << "collapse " << v << " -> " << u << ": " << r.summary();
        EXPECT_NEAR(test::total_volume(c), volume, 1e-12 * volume);
        EXPECT_EQ(test::boundary_of(c), boundary);
        EXPECT_FALSE(c.vert_alive(v));
        EXPECT_EQ(c.num_live_tets(), m.num_live_tets() - shell);
      } else {
        inverted += s == Status::Inverted;
        EXPECT_EQ(s, Status::Inverted) << v << " -> " << u;  // interior: only the volumes can forbid it
        expect_untouched(c, m);
      }
    }
  }
  EXPECT_GT(applied, 50);
  EXPECT_GT(inverted, 50);
}

// A vertex inside a face of the box collapses along a boundary edge of that
// face (two triangles go), never into the interior, and a vertex on a box
// edge (two tags) never along a face edge that carries only one of them.
TEST(Collapse, BoundaryVerticesStayOnTheirSurfaces) {
  const Mesh m = generate_box(3);
  const auto tags = vertex_tags(m);
  const double volume = test::total_volume(m);
  int along_face = 0, into_interior = 0, off_edge = 0;
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (tags[v].empty()) continue;
    for (Index u : neighbours(m, v)) {
      Mesh c = m;
      const Status s = collapse_vertex(c, v, u);
      const bool same_surfaces = std::includes(tags[u].begin(), tags[u].end(), tags[v].begin(), tags[v].end());
      if (tags[v].size() == 1 && same_surfaces && s == Status::Applied) {
        ++along_face;
        const ValidityReport r = check_mesh(c);
        ASSERT_TRUE(r.ok()) << r.summary();
        EXPECT_NEAR(test::total_volume(c), volume, 1e-12 * volume);
        EXPECT_EQ(c.num_tris(), m.num_tris() - 2);
        continue;
      }
      if (tags[u].empty()) {
        ++into_interior;
        EXPECT_EQ(s, Status::Topology);
      } else if (!same_surfaces) {
        ++off_edge;
        EXPECT_NE(s, Status::Applied) << v << " -> " << u;
      }
      if (s != Status::Applied) expect_untouched(c, m);
    }
  }
  EXPECT_GT(along_face, 0);
  EXPECT_GT(into_interior, 0);
  EXPECT_GT(off_edge, 0);
}

TEST(Collapse, DeclinesBadCalls) {
  Mesh m = generate_box(3);
  const Mesh before = m;
  const auto tags = vertex_tags(m);
  Index v = 0;
  while (!tags[v].empty()) ++v;
  const Index u = *neighbours(m, v).begin();
  EXPECT_EQ(collapse_vertex(m, v, v), Status::InvalidInput);
  EXPECT_EQ(collapse_vertex(m, v, m.num_verts()), Status::InvalidInput);
  EXPECT_EQ(collapse_vertex(m, -1, u), Status::InvalidInput);
  CollapseOptions bad;
  bad.max_surface_turn_deg = -1;
  EXPECT_EQ(collapse_vertex(m, v, u, nullptr, bad), Status::InvalidInput);
  // Not an edge.
  Index far = 0;
  const auto nb = neighbours(m, v);
  while (far == v || nb.count(far)) ++far;
  EXPECT_EQ(collapse_vertex(m, v, far), Status::Topology);
  // A frozen tet in the ball.
  FrozenSet frozen;
  frozen.insert(m.ball(v).front());
  EXPECT_EQ(collapse_vertex(m, v, u, &frozen), Status::Frozen);
  expect_untouched(m, before);
}

}  // namespace
}  // namespace lamina
