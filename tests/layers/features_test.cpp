// Feature detection: ridges (convex / concave), corners and their patterns,
// saddle vertices, on hand-made surfaces and on the gmsh cases of
// tests/data/bl_*.geo (meshed at test time into the build dir).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "base/error.hpp"
#include "io/mesh_io.hpp"
#include "layer_test_util.hpp"
#include "layers/features.hpp"

using namespace lamina;
using test::gmsh_case;

namespace {

FeatureReport case_features(const std::string& name, Mesh* keep = nullptr) {
  Mesh m = gmsh_case(name);
  FeatureReport r = detect_features(m, wall_interface(m, {1}));
  if (keep) *keep = std::move(m);
  return r;
}

// A unit cube's surface (12 triangles) oriented with normals out of the cube:
// the layer volume is outside (a cube body seen from the fluid).
Mesh cube_surface(InterfaceSurface* s, bool outward) {
  Mesh m;
  for (int i = 0; i < 8; ++i) m.add_vertex({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
  // Quads with outward normals (right-hand order).
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    for (const auto& t : {std::array<Index, 3>{q[0], q[1], q[2]}, std::array<Index, 3>{q[0], q[2], q[3]}})
      s->faces.push_back(outward ? t : std::array<Index, 3>{t[0], t[2], t[1]});
  }
  return m;
}

}  // namespace

TEST(Features, HandMadeCubeSeenFromOutsideIsAllConvex) {
  InterfaceSurface s;
  const Mesh m = cube_surface(&s, true);
  const FeatureReport r = detect_features(m, s);
  // 18 edges: 12 cube edges (90 deg) + 6 face diagonals (flat, not ridges).
  EXPECT_EQ(r.edges, 18);
  EXPECT_EQ(r.count_ridges(RidgeKind::Convex), 12);
  EXPECT_EQ(r.count_ridges(RidgeKind::Concave), 0);
  for (const Ridge& e : r.ridges) {
    EXPECT_NEAR(e.turn_deg, 90.0, 1e-9);
    EXPECT_NEAR(e.volume_angle_deg, 270.0, 1e-9);
  }
  EXPECT_EQ(r.count_lines(RidgeKind::Convex), 12);
  EXPECT_EQ(r.count_corners(), 8);
  EXPECT_EQ(r.count_convex_corners(), 8);
  EXPECT_EQ(r.corner_patterns().at("3x0"), 8);
  EXPECT_EQ(r.count_saddles(), 0);
  EXPECT_TRUE(r.border_edges.empty());
}

TEST(Features, HandMadeCubeSeenFromInsideIsAllConcave) {
  InterfaceSurface s;
  const Mesh m = cube_surface(&s, false);
  const FeatureReport r = detect_features(m, s);
  EXPECT_EQ(r.count_ridges(RidgeKind::Concave), 12);
  EXPECT_EQ(r.count_ridges(RidgeKind::Convex), 0);
  for (const Ridge& e : r.ridges) EXPECT_NEAR(e.volume_angle_deg, 90.0, 1e-9);
  EXPECT_EQ(r.count_concave_corners(), 8);
  EXPECT_EQ(r.corner_patterns().at("0x3"), 8);
  // Inside a box the corner direction (1,1,1)/sqrt(3) sees all three faces.
  const FeatureVertex* c = r.find(0);
  ASSERT_NE(c, nullptr);
  EXPECT_FALSE(c->saddle);
  EXPECT_NEAR(c->visibility, 1.0 / std::sqrt(3.0), 1e-9);
}

TEST(Features, FeatureAngleAndTagBorders) {
  // Two triangles folded by 20 deg along the edge (0,1): no ridge at the
  // default 30 deg, a convex ridge at 10 deg; a tag border makes it a ridge.
  Mesh m;
  const double a = 20.0 * M_PI / 180.0;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0.5, 1, 0});
  m.add_vertex({0.5, -std::cos(a), -std::sin(a)});
  InterfaceSurface s;
  s.faces = {{0, 1, 2}, {1, 0, 3}};
  EXPECT_TRUE(detect_features(m, s).ridges.empty());
  FeatureOptions o;
  o.feature_angle_deg = 10;
  FeatureReport r = detect_features(m, s, o);
  ASSERT_EQ(r.ridges.size(), 1u);
  EXPECT_EQ(r.ridges[0].kind, RidgeKind::Convex);
  EXPECT_NEAR(r.ridges[0].turn_deg, 20.0, 1e-9);
  EXPECT_EQ(r.border_edges.size(), 4u);
  s.face2tag = {1, 2};
  r = detect_features(m, s);
  ASSERT_EQ(r.ridges.size(), 1u);
  EXPECT_TRUE(r.ridges[0].tag_border);
  // Flipped fold (the volume on the other side): concave.
  m.set_point(3, {0.5, -std::cos(a), std::sin(a)});
  r = detect_features(m, s);
  ASSERT_EQ(r.ridges.size(), 1u);
  EXPECT_EQ(r.ridges[0].kind, RidgeKind::Concave);
  EXPECT_NEAR(r.ridges[0].volume_angle_deg, 160.0, 1e-9);
}

TEST(Features, BadInputNamesTheFace) {
  Mesh m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({2, 0, 0});
  auto message = [&](const InterfaceSurface& s) {
    try {
      detect_features(m, s);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  InterfaceSurface s;
  s.faces = {{0, 1, 2}, {0, 1, 7}};
  EXPECT_NE(message(s).find("face 1: vertex 7 out of range"), std::string::npos) << message(s);
  s.faces = {{0, 1, 2}, {0, 1, 3}};
  EXPECT_NE(message(s).find("face 1 (0, 1, 3): zero area"), std::string::npos) << message(s);
  s.faces = {{0, 1, 2}, {0, 2, 2}};
  EXPECT_NE(message(s).find("face 1: repeated vertex"), std::string::npos) << message(s);
  m.set_point(3, {0.5, -1, 0});
  s.faces = {{0, 1, 2}, {0, 1, 3}};
  EXPECT_NE(message(s).find("inconsistent orientation"), std::string::npos) << message(s);
  s.faces = {{0, 1, 2}};
  s.face2tag = {1, 2};
  EXPECT_NE(message(s).find("2 tags for 1 faces"), std::string::npos) << message(s);
  Mesh w;
  w.add_vertex({0, 0, 0});
  w.add_vertex({1, 0, 0});
  w.add_vertex({0, 1, 0});
  w.add_tri(0, 1, 2, 5);
  EXPECT_THROW(wall_interface(w, {5, 6}), Error);
  const InterfaceSurface ws = wall_interface(w, {5});
  ASSERT_EQ(ws.faces.size(), 1u);
  EXPECT_EQ(ws.faces[0], (std::array<Index, 3>{0, 2, 1}));  // reversed: into the domain
}

TEST(FeatureCases, CubeBody) {
  const FeatureReport r = case_features("bl_cube");
  EXPECT_EQ(r.count_lines(RidgeKind::Convex), 12);
  EXPECT_EQ(r.count_lines(RidgeKind::Concave), 0);
  EXPECT_EQ(r.count_ridges(RidgeKind::Concave), 0);
  EXPECT_EQ(r.count_corners(), 8);
  EXPECT_EQ(r.count_convex_corners(), 8);
  EXPECT_EQ(r.corner_patterns().at("3x0"), 8);
  EXPECT_EQ(r.count_saddles(), 0);
  EXPECT_TRUE(r.border_edges.empty());
  for (const Ridge& e : r.ridges) EXPECT_NEAR(e.volume_angle_deg, 270.0, 1e-6);
}

TEST(FeatureCases, LShapedStep) {
  Mesh m;
  const FeatureReport r = case_features("bl_step", &m);
  // Foot outline (6) + re-entrant vertical edge; top outline (6) + 5 vertical edges.
  EXPECT_EQ(r.count_lines(RidgeKind::Concave), 7);
  EXPECT_EQ(r.count_lines(RidgeKind::Convex), 11);
  EXPECT_EQ(r.count_corners(), 12);
  EXPECT_EQ(r.count_concave_corners(), 1);
  EXPECT_EQ(r.count_convex_corners(), 5);
  EXPECT_EQ(r.count_mixed_corners(), 6);
  const auto patterns = r.corner_patterns();
  EXPECT_EQ(patterns.at("0x3"), 1);
  EXPECT_EQ(patterns.at("3x0"), 5);
  EXPECT_EQ(patterns.at("1x2"), 5);
  EXPECT_EQ(patterns.at("2x1"), 1);
  // The concave corner is the foot of the re-entrant edge, (2, 2, 0).
  for (const FeatureVertex& v : r.vertices)
    if (v.corner && v.concave == 3) {
      const Vec3 p = m.point(v.vert);
      EXPECT_NEAR(p[0], 2.0, 1e-9);
      EXPECT_NEAR(p[1], 2.0, 1e-9);
      EXPECT_NEAR(p[2], 0.0, 1e-9);
    }
  // The floor ends on the far field: an open border, and no saddle.
  EXPECT_FALSE(r.border_edges.empty());
  EXPECT_EQ(r.count_saddles(), 0);
}

TEST(FeatureCases, BodyWithFins) {
  const FeatureReport r = case_features("bl_fins");
  // Per fin: two root lines along its sides and two short arcs at its front
  // and back, all concave (90 deg on the volume side).
  EXPECT_EQ(r.count_lines(RidgeKind::Concave), 16);
  for (const Ridge& e : r.ridges)
    if (e.kind == RidgeKind::Concave) {
      EXPECT_LT(e.volume_angle_deg, 180.0 - 30.0);
    }
  // Each root has four corners where a convex fin edge meets two junction lines.
  EXPECT_EQ(r.corner_patterns().at("1x2"), 16);
  EXPECT_GT(r.count_lines(RidgeKind::Convex), 16);
  EXPECT_EQ(r.count_saddles(), 0);
}

TEST(FeatureCases, SaddleCorner) {
  Mesh m;
  const FeatureReport r = case_features("bl_saddle", &m);
  EXPECT_GE(r.count_saddles(), 1);
  // The designed saddle is the origin V.
  bool origin = false;
  for (Index v : r.saddle_verts()) {
    const Vec3 p = m.point(v);
    if (std::abs(p[0]) + std::abs(p[1]) + std::abs(p[2]) < 1e-12) origin = true;
  }
  EXPECT_TRUE(origin);
  const FeatureVertex* c = nullptr;
  for (const FeatureVertex& v : r.vertices)
    if (std::abs(m.point(v.vert)[0]) + std::abs(m.point(v.vert)[1]) + std::abs(m.point(v.vert)[2]) < 1e-12) c = &v;
  ASSERT_NE(c, nullptr);
  EXPECT_TRUE(c->corner);
  EXPECT_GT(c->convex, 0);
  EXPECT_GT(c->concave, 0);
  // The JSON lists it.
  std::ostringstream os;
  write_features_json(m, r, os);
  EXPECT_NE(os.str().find("\"saddles\": " + std::to_string(r.count_saddles())), std::string::npos);
  EXPECT_NE(os.str().find("\"saddle\": true"), std::string::npos);
}
