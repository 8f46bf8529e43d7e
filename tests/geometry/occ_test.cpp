#include "geometry/occ.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "base/error.hpp"
#include "geom_test_util.hpp"
#include "geometry/vec.hpp"

namespace lamina::geom {
namespace {

const OccGeometry& m6() {
  static const OccGeometry g(test::kM6);
  return g;
}
const Mesh& m6_mesh() {
  static const Mesh m = test::m6_surface(0.05, "geom_occ_m6.msh");
  return m;
}
// Wing span: the largest y of the vertices near the wing (the far field is at 100).
double span(const Mesh& m) {
  double s = 0;
  for (Index v = 0; v < m.num_verts(); ++v)
    if (norm(m.point(v)) < 10) s = std::max(s, m.point(v)[1]);
  return s;
}
bool near_wing(const Vec3& x) { return norm(x) < 10; }

TEST(Occ, LoadsTwelveFaces) {
  const OccGeometry& g = m6();
  EXPECT_EQ(g.num_faces(), 12);
  EXPECT_GT(g.num_edges(), 12);
  EXPECT_EQ(g.surfaces().size(), 12u);
  EXPECT_TRUE(g.has_surface(12));
  EXPECT_FALSE(g.has_surface(13));
  EXPECT_FALSE(g.has_surface(0));
  EXPECT_GT(g.size(), 200.0);  // the far-field box
  EXPECT_FALSE(g.project_surface(13, {0, 0, 0}).ok);
}

TEST(Occ, GmshVerticesLieOnTheirEntityFace) {
  const Mesh& m = m6_mesh();
  const OccGeometry& g = m6();
  const double s = span(m);
  ASSERT_GT(s, 1.4);
  ASSERT_LT(s, 1.6);
  ASSERT_GT(m.num_tris(), 500);
  // Vertices on a feature edge may be off the face by that edge's tolerance
  // (the model's own gap between curve and surface, up to 2e-5 here).
  std::vector<double> vert2allowed(m.num_verts(), 1e-6 * s);
  for (Index e = 0; e < m.num_edges(); ++e)
    for (int j = 0; j < 2; ++j) {
      double& a = vert2allowed[m.edge2verts[2 * e + j]];
      a = std::max(a, 1.01 * g.curve_tolerance(m.edge2tag[e]));
    }
  Index interior = 0;
  for (Index k = 0; k < m.num_tris(); ++k)
    for (int j = 0; j < 3; ++j) {
      Index v = m.tri2verts[3 * k + j];
      Projection pr = g.project_surface(m.tri2tag[k], m.point(v));
      ASSERT_TRUE(pr.ok) << "tri " << k << " tag " << m.tri2tag[k];
      ASSERT_LT(pr.distance, vert2allowed[v]) << "vertex " << v << " tag " << m.tri2tag[k];
      interior += vert2allowed[v] == 1e-6 * s;
    }
  EXPECT_GT(interior, m.num_tris());  // most checks are at the strict tolerance
  // Curves: feature-edge vertices lie on the CAD edge of their entity tag.
  ASSERT_GT(m.num_edges(), 0);
  double worst_edge = 0;
  for (Index e = 0; e < m.num_edges(); ++e)
    for (int j = 0; j < 2; ++j) {
      Projection pr = g.project_curve(m.edge2tag[e], m.point(m.edge2verts[2 * e + j]));
      ASSERT_TRUE(pr.ok) << "edge " << e << " tag " << m.edge2tag[e];
      worst_edge = std::max(worst_edge, pr.distance);
    }
  EXPECT_LT(worst_edge, 1e-6 * s);
}

TEST(Occ, PerturbedPointsReturnToTheFace) {
  const Mesh& m = m6_mesh();
  const OccGeometry& g = m6();
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-2e-3, 2e-3);
  int checked = 0, strict = 0;
  for (Index k = 0; k < m.num_tris() && checked < 100; k += 7) {
    Vec3 x = m.point(m.tri2verts[3 * k]);
    if (!near_wing(x)) continue;
    ++checked;
    const Index face = m.tri2tag[k];
    Vec3 p = add(x, {u(gen), u(gen), u(gen)});
    Projection pr = g.project_surface(face, p);
    ASSERT_TRUE(pr.ok);
    // BRepExtrema measures near-boundary points to the 3D edge curves, which
    // are off the face by up to the edge tolerance: 1e-7 inside, that near edges.
    const double tol = std::max(1e-7, 1.01 * g.boundary_tolerance(face));
    const double on = g.reference_distance(face, pr.point);
    EXPECT_LT(on, tol) << "face " << face;
    strict += on < 1e-7;
    EXPECT_NEAR(pr.distance, g.reference_distance(face, p), tol) << "face " << face;  // the closest point
    EXPECT_NEAR(norm(pr.direction), 1, 1e-12);
    // The normal: q + delta n projects back to q.
    const double delta = 1e-4;
    Projection back = g.project_surface(face, add(pr.point, scale(pr.direction, delta)));
    EXPECT_LT(dist(back.point, pr.point), 1e-8) << "face " << face;
    EXPECT_NEAR(back.distance, delta, 1e-8) << "face " << face;
    // With a guess (the previous answer): the same point.
    Vec3 p2 = add(p, {1e-4, -1e-4, 1e-4});
    Projection a = g.project_surface(face, p2, &pr.point), b = g.project_surface(face, p2);
    EXPECT_LT(dist(a.point, b.point), 1e-7);
  }
  EXPECT_EQ(checked, 100);
  EXPECT_GE(strict, 80);
}

TEST(Occ, CurveProjection) {
  const Mesh& m = m6_mesh();
  const OccGeometry& g = m6();
  std::mt19937 gen(13);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  int checked = 0, strict = 0;
  for (Index e = 0; e < m.num_edges(); e += 3) {
    const Index c = m.edge2tag[e];
    Vec3 p = add(m.point(m.edge2verts[2 * e]), {u(gen), u(gen), u(gen)});
    Projection pr = g.project_curve(c, p);
    ASSERT_TRUE(pr.ok) << "curve " << c;
    // BRepExtrema also measures to the edge's vertices, which lie off the
    // curve ends by up to their tolerance (1.8e-5 on this model).
    const double loose = 2e-5;
    EXPECT_LT(g.reference_curve_distance(c, pr.point), 1e-7) << "curve " << c;
    const double gap = std::fabs(pr.distance - g.reference_curve_distance(c, p));
    EXPECT_LT(gap, loose) << "curve " << c;
    strict += gap < 1e-7;
    EXPECT_NEAR(norm(pr.direction), 1, 1e-12);
    const Vec3 p2 = add(p, {1e-5, 0, 0});
    Projection again = g.project_curve(c, p2, &pr.point);
    EXPECT_LT(std::fabs(again.distance - g.reference_curve_distance(c, p2)), loose);
    ++checked;
  }
  EXPECT_GT(checked, 20);
  EXPECT_GE(strict, checked * 7 / 10);
  EXPECT_FALSE(g.project_curve(0, {0, 0, 0}).ok);
  EXPECT_FALSE(g.project_curve(g.num_edges() + 1, {0, 0, 0}).ok);
}

TEST(Occ, PointsOutsideATrimmedFaceGoToItsBoundary) {
  const OccGeometry& g = m6();
  // A point far beyond the wing tip, projected on each wing face: the answer
  // is on the face (reference distance 0) and no closer than BRepExtrema's.
  const Vec3 p{1.2, 3.0, 0.3};
  for (Index f = 1; f <= g.num_faces(); ++f) {
    Projection pr = g.project_surface(f, p);
    ASSERT_TRUE(pr.ok) << "face " << f;
    // On the boundary: as accurate as the edge tolerances (see above).
    const double tol = std::max(1e-7, 1.01 * g.boundary_tolerance(f));
    EXPECT_LT(g.reference_distance(f, pr.point), tol) << "face " << f;
    EXPECT_NEAR(pr.distance, g.reference_distance(f, p), tol) << "face " << f;
  }
}

TEST(Occ, BrepAndIgesRoundTrip) {
  const OccGeometry& g = m6();
  const std::string dir = std::string(LAMINA_BINARY_DIR) + "/tests/geom_roundtrip_";
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::string ext : {".brep", ".igs", ".step"}) {
    g.write(dir + ext);
    OccGeometry h(dir + ext);
    ASSERT_EQ(h.num_faces(), 12) << ext;
    // Same faces in the same order: the same closest points.
    for (Index f = 1; f <= 12; ++f) {
      Vec3 p{0.5 + 0.5 * u(gen), 0.7 + 0.7 * u(gen), 0.1 * u(gen)};
      Projection a = g.project_surface(f, p), b = h.project_surface(f, p);
      ASSERT_TRUE(a.ok && b.ok) << ext << " face " << f;
      EXPECT_NEAR(a.distance, b.distance, ext == ".igs" ? 1e-5 : 1e-9) << ext << " face " << f;
    }
  }
  EXPECT_THROW(g.write(dir + ".xyz"), Error);
  EXPECT_THROW(g.write("/nonexistent-dir/model.brep"), Error);
}

TEST(Occ, BadFilesAreErrors) {
  const std::string dir = std::string(LAMINA_BINARY_DIR) + "/tests/";
  auto expect_error = [](const std::string& path, const std::string& what) {
    try {
      OccGeometry g(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error(dir + "geom_missing.stp", "cannot open");
  for (std::string ext : {".stp", ".igs", ".brep"}) {
    std::ofstream(dir + "geom_garbage" + ext) << "this is not a CAD model\n1 2 3\n";
    expect_error(dir + "geom_garbage" + ext, "not a readable");
  }
  std::ofstream(dir + "geom_model.xyz") << "x\n";
  expect_error(dir + "geom_model.xyz", "unknown CAD file extension");
}

}  // namespace
}  // namespace lamina::geom
