// vertex_slide_plane: where a vertex may slide, from its ball's boundary
// triangles (generate_box tags: 1 x = 0, 2 x = 1, 3 y = 0, 4 y = 1, 5 z = 0,
// 6 z = 1).
#include "operators/slide.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "mesh/generate.hpp"

namespace lamina {
namespace {

Index vertex_at(const Mesh& m, const Vec3& p) {
  for (Index v = 0; v < m.num_verts(); ++v)
    if (m.point(v) == p) return v;
  return kInvalid;
}

struct Slide {
  bool may = false;
  Index tag = kInvalid;
  Vec3 normal{0, 0, 0};
};

Slide slide_of(const Mesh& m, const Vec3& p, const std::vector<Index>& slide_tags) {
  const Index v = vertex_at(m, p);
  EXPECT_NE(v, kInvalid);
  Slide s;
  s.may = vertex_slide_plane(m, v, m.ball(v), slide_tags, &s.tag, &s.normal);
  return s;
}

TEST(Slide, VolumeFacePlaneEdgeAndOtherSurfaces) {
  const Mesh m = generate_box(4);
  const Slide inside = slide_of(m, {0.5, 0.5, 0.5}, {});
  EXPECT_TRUE(inside.may);
  EXPECT_EQ(inside.tag, kInvalid);

  const Slide face = slide_of(m, {0, 0.5, 0.5}, {1});
  EXPECT_TRUE(face.may);
  EXPECT_EQ(face.tag, 1);
  EXPECT_NEAR(std::abs(face.normal[0]), 1.0, 1e-15);

  EXPECT_FALSE(slide_of(m, {0, 0.5, 0.5}, {}).may);         // x = 0 is not a sliding surface
  EXPECT_FALSE(slide_of(m, {0, 0, 0.5}, {1, 3}).may);       // on two surfaces (an edge of the box)
  EXPECT_TRUE(slide_of(m, {0.5, 0.5, 0}, {5}).may);
}

TEST(Slide, OneSurfaceThatIsNotPlaneCannotSlide) {
  Mesh m = generate_box(4);
  // Lift one vertex of the face x = 0 out of its plane: its neighbours on
  // that face now have triangles of one tag in two planes.
  const Index lifted = vertex_at(m, {0, 0.5, 0.5});
  m.set_point(lifted, {-0.05, 0.5, 0.5});
  const Slide next = slide_of(m, {0, 0.5, 0.25}, {1});
  EXPECT_FALSE(next.may);
  // A vertex of that face not joined to the lifted one still slides (the
  // face's diagonals run along +y +z).
  EXPECT_TRUE(slide_of(m, {0, 0.25, 0.75}, {1}).may);
}

}  // namespace
}  // namespace lamina
