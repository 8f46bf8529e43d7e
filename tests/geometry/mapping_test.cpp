#include "geometry/mapping.hpp"

#include <gtest/gtest.h>

#include "geom_test_util.hpp"
#include "geometry/analytic.hpp"
#include "geometry/occ.hpp"
#include "mesh/generate.hpp"

namespace lamina::geom {
namespace {

TEST(Mapping, NearestFaceOnAnalyticPlanes) {
  Mesh m = generate_box(3);
  AnalyticGeometry g;  // the box's planes under other tags; x = 0 missing
  g.add_plane(20, {1, 0, 0}, {1, 0, 0});
  g.add_plane(30, {0, 0, 0}, {0, -1, 0});
  g.add_plane(40, {0, 1, 0}, {0, 1, 0});
  g.add_plane(50, {0, 0, 0}, {0, 0, -1});
  g.add_plane(60, {0, 0, 1}, {0, 0, 1});
  TagMapping map = map_tags_to_faces(m, g, MapMode::NearestFace);
  ASSERT_EQ(map.entries.size(), 6u);
  EXPECT_EQ(map.tag2face, (std::map<Index, Index>{{2, 20}, {3, 30}, {4, 40}, {5, 50}, {6, 60}}));
  EXPECT_FALSE(map.entries[0].within_tolerance);  // tag 1 (x = 0) has no face
  EXPECT_FALSE(map.complete());
  for (std::size_t i = 1; i < 6; ++i) {
    EXPECT_FALSE(map.entries[i].ambiguous);
    EXPECT_EQ(map.entries[i].max, 0.0);
  }
  std::string report = map.report();
  EXPECT_NE(report.find("tag 2 -> face 20"), std::string::npos) << report;
  EXPECT_NE(report.find("[OUT OF TOLERANCE]"), std::string::npos) << report;

  MappedGeometry mg(g, map);
  EXPECT_FALSE(mg.has_surface(1));
  EXPECT_TRUE(mg.has_surface(6));
  Projection pr = mg.project_surface(6, {0.3, 0.4, 1.5});
  ASSERT_TRUE(pr.ok);
  EXPECT_DOUBLE_EQ(pr.point[2], 1.0);
  EXPECT_FALSE(mg.project_surface(1, {0, 0, 0}).ok);
  EXPECT_TRUE(mg.curves().empty());
}

TEST(Mapping, OnM6NearestFaceAgreesWithGmshEntityTags) {
  OccGeometry cad(test::kM6);
  Mesh m = test::m6_surface(0.08, "geom_mapping_m6.msh");
  TagMapping gmsh = map_tags_to_faces(m, cad, MapMode::GmshEntityTags);
  ASSERT_EQ(gmsh.entries.size(), 12u);
  EXPECT_TRUE(gmsh.complete()) << gmsh.report();
  for (const auto& e : gmsh.entries) EXPECT_EQ(e.face, e.tag);

  // Identity on a mesh whose tags are not gmsh's (3 <-> 4 swapped): detected.
  Mesh swapped = m;
  for (Index& t : swapped.tri2tag) t = t == 3 ? 4 : (t == 4 ? 3 : t);
  TagMapping bad = map_tags_to_faces(swapped, cad, MapMode::GmshEntityTags);
  EXPECT_FALSE(bad.complete());
  EXPECT_EQ(bad.tag2face.count(3), 0u);
  EXPECT_EQ(bad.tag2face.count(4), 0u);
  EXPECT_EQ(bad.tag2face.count(5), 1u);

  // Renumber the mesh tags (k -> 100 + 13 - k): nearest-face matching recovers the faces.
  for (Index& t : m.tri2tag) t = 113 - t;
  TagMapping nearest = map_tags_to_faces(m, cad, MapMode::NearestFace);
  EXPECT_TRUE(nearest.complete()) << nearest.report();
  for (const auto& e : nearest.entries) {
    EXPECT_EQ(e.face, 113 - e.tag) << nearest.report();
    EXPECT_FALSE(e.ambiguous) << nearest.report();
  }
  MappedGeometry mg(cad, nearest);
  EXPECT_EQ(mg.surfaces().size(), 12u);
  const Vec3 p{0.5, 0.7, 0.05};
  Projection a = mg.project_surface(113 - 5, p), b = cad.project_surface(5, p);
  ASSERT_TRUE(a.ok && b.ok);
  EXPECT_EQ(a.point, b.point);
  EXPECT_TRUE(mg.curves().empty());  // nearest-face mode maps no curves by default
  MappedGeometry identity(cad, gmsh);
  EXPECT_EQ(identity.curves().size(), cad.curves().size());
}

}  // namespace
}  // namespace lamina::geom
