// The Steiner fallback of Algorithm 1 (src/operators/steiner.cpp): a move
// that exits on a constrained face is completed through a Steiner point.
//
// Fixture: tests/data/steiner_l.msh, an L-shaped prism with a re-entrant
// edge along z at x = y = 0 (domain y > 0 or x < 0), meshed by gmsh 4.8.4:
//   gmsh -3 tests/data/steiner_l.geo -o tests/data/steiner_l.msh -format msh41
// P lies in the quadrant x < 0, y < 0, hidden from the wall y = 0, x > 0.
// Its target, near the re-entrant edge, is still hidden from that wall but
// less so, and the cavity toward it takes a tet on the wall: the move exits
// on a constrained face that neither P nor P_new sees. A Steiner point beyond
// P_new, above the wall plane, takes the blocking faces and the move goes
// through.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "io/mesh_io.hpp"
#include "mesh/check.hpp"
#include "mesh/predicates.hpp"
#include "operators/reinsert.hpp"
#include "operators_test_util.hpp"

using namespace lamina;
using test::boundary_of;
using test::total_volume;

namespace {

Mesh fixture() { return io::read_mesh(std::string(LAMINA_SOURCE_DIR) + "/tests/data/steiner_l.msh"); }

Index nearest_vertex(const Mesh& m, const Vec3& x) {
  Index best = kInvalid;
  double d_best = 1e300;
  for (Index v = 0; v < m.num_verts(); ++v) {
    const Vec3 p = m.point(v);
    const double d = (p[0] - x[0]) * (p[0] - x[0]) + (p[1] - x[1]) * (p[1] - x[1]) + (p[2] - x[2]) * (p[2] - x[2]);
    if (d < d_best) best = v, d_best = d;
  }
  return best;
}

Index live_verts(const Mesh& m) {
  Index n = 0;
  for (Index v = 0; v < m.num_verts(); ++v) n += m.vert_alive(v) && m.vert2tet[v] != kInvalid;
  return n;
}

const Vec3 kP{-0.6794076296719842, -0.14378942306567991, 0.3};
// Targets near the re-entrant edge (found by a random search, see the header).
const Vec3 kTargets[] = {{-0.0094657010733806939, -0.0011621839941658792, 0.37972729754761936},
                         {-0.013571217553261492, -0.0023859169679170539, 0.18010219417037865},
                         {-0.020564857937253014, -0.0042264072483217284, 0.39224662871033605}};

}  // namespace

TEST(Steiner, FixtureIsTheLShapedCorner) {
  const Mesh m = fixture();
  ASSERT_TRUE(check_mesh(m).ok()) << check_mesh(m).summary();
  const Index p = nearest_vertex(m, kP);
  const Vec3 x = m.point(p);
  EXPECT_DOUBLE_EQ(x[0], kP[0]);
  EXPECT_DOUBLE_EQ(x[1], kP[1]);
}

TEST(Steiner, WithoutTheFallbackTheMoveExitsOnAConstrainedFace) {
  for (const Vec3& target : kTargets) {
    Mesh m = fixture();
    const Mesh before = m;
    ReinsertOptions o;
    o.steiner = false;
    Reinserter r(m, o);
    EXPECT_EQ(r.move(nearest_vertex(m, kP), target, MoveConstraint::interior()), Status::ConstrainedFace);
    EXPECT_TRUE(m.same_content(before));
    EXPECT_EQ(m.tet2verts, before.tet2verts);
    EXPECT_EQ(m.vert2coords, before.vert2coords);
  }
}

TEST(Steiner, ASteinerPointResolvesTheConstrainedExit) {
  for (const Vec3& target : kTargets) {
    Mesh m = fixture();
    const double volume = total_volume(m);
    const auto boundary = boundary_of(m);
    const Index verts = live_verts(m), slots = m.num_verts();
    const Index p = nearest_vertex(m, kP);
    Reinserter r(m);
    ASSERT_EQ(r.move(p, target, MoveConstraint::interior()), Status::Applied);
    EXPECT_EQ(r.stats().steiner_points, 1);
    const ValidityReport report = check_mesh(m);
    EXPECT_TRUE(report.ok()) << report.summary();
    EXPECT_EQ(m.point(p), target);
    EXPECT_EQ(boundary_of(m), boundary);  // interior move: the boundary is untouched
    EXPECT_NEAR(total_volume(m), volume, 1e-12 * volume);
    // One Steiner vertex more (less any vertices the cavities swallowed),
    // on the ray from P through P_new, beyond P_new.
    EXPECT_LE(live_verts(m), verts + 1);
    ASSERT_EQ(m.num_verts(), slots + 1);
    const Index s = slots;
    ASSERT_TRUE(m.vert_alive(s) && m.vert2tet[s] != kInvalid);
    const Vec3 ps = m.point(s);
    double along = 0, len2 = 0, off = 0;
    for (int d = 0; d < 3; ++d) {
      along += (ps[d] - kP[d]) * (target[d] - kP[d]);
      len2 += (target[d] - kP[d]) * (target[d] - kP[d]);
    }
    const double alpha = along / len2;
    for (int d = 0; d < 3; ++d) off += std::pow(ps[d] - kP[d] - alpha * (target[d] - kP[d]), 2);
    EXPECT_GT(alpha, 1);
    EXPECT_LT(std::sqrt(off), 1e-12);
    EXPECT_GT(ps[1], 0);  // above the plane of the wall y = 0 it had to see
  }
}
