// Cavity membership, external faces and surface components.
#include "operators/cavity.hpp"

#include <gtest/gtest.h>

#include <set>

#include "mesh/generate.hpp"

using namespace lamina;

TEST(Cavity, BallExternalFacesAreOppositeTheCentre) {
  Mesh m = generate_box(4);
  const Index centre = 2 + 5 * (2 + 5 * 2);  // its ball does not reach the boundary
  Cavity c;
  c.reset(m);
  for (Index t : m.ball(centre)) EXPECT_TRUE(c.add(t));
  EXPECT_FALSE(c.add(c.tets()[0]));
  EXPECT_EQ(c.size(), 24);
  EXPECT_TRUE(c.connected(m));
  std::vector<FaceLink> internal, boundary;
  c.external_faces(m, internal, boundary);
  EXPECT_EQ(internal.size(), 24u);
  EXPECT_TRUE(boundary.empty());
  for (FaceLink f : internal) EXPECT_EQ(m.tet(link_tet(f))[link_face(f)], centre);
  c.reset(m);
  EXPECT_EQ(c.size(), 0);
  EXPECT_FALSE(c.contains(internal[0] >> 2));
}

TEST(Cavity, DisconnectedSetIsDetected) {
  Mesh m = generate_box(3);
  Cavity c;
  c.reset(m);
  c.add(0);
  c.add(m.num_tet_slots() - 1);
  EXPECT_FALSE(c.connected(m));
}

TEST(Cavity, SurfaceComponentsSplitByTagAndConnectivity) {
  Mesh m = generate_box(2);
  const Index corner = 0;  // on tags 1, 3, 5
  Cavity c;
  c.reset(m);
  for (Index t : m.ball(corner)) c.add(t);
  std::vector<FaceLink> internal, boundary;
  c.external_faces(m, internal, boundary);
  auto comps = surface_components(m, boundary, corner);
  std::set<Index> tags;
  for (const auto& comp : comps) {
    tags.insert(comp.tag);
    EXPECT_TRUE(comp.contains_vertex);
    // Each component is a fan around the corner: its boundary edges form a
    // chain whose ends are the corner's two ridge edges.
    auto edges = component_boundary_edges(m, comp);
    int with_corner = 0;
    for (std::size_t e = 0; e < edges.size(); e += 3) with_corner += edges[e] == corner || edges[e + 1] == corner;
    EXPECT_EQ(with_corner, 2);
  }
  EXPECT_EQ(tags, (std::set<Index>{1, 3, 5}));
  EXPECT_EQ(comps.size(), 3u);
}
