// Element quality: closed-form values, invariances, degenerate tets, reports.
#include "mesh/quality.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "mesh/generate.hpp"
#include "mesh/predicates.hpp"

namespace lamina {
namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;
using Tet = std::array<Vec3, 4>;

TetQuality quality(const Tet& t) { return tet_quality(t[0], t[1], t[2], t[3]); }

std::int64_t total(const Histogram& h) { return std::accumulate(h.counts.begin(), h.counts.end(), std::int64_t{0}); }

void expect_no_nan(const TetQuality& q) {
  EXPECT_FALSE(std::isnan(q.volume));
  EXPECT_FALSE(std::isnan(q.mean_ratio));
  EXPECT_FALSE(std::isnan(q.min_dihedral_deg));
  EXPECT_FALSE(std::isnan(q.max_dihedral_deg));
  EXPECT_FALSE(std::isnan(q.aspect_ratio));
}

// Alternate corners of a cube: a regular tet of edge 2 sqrt 2, positively oriented.
Tet regular_tet() {
  Tet t{Vec3{1, 1, 1}, Vec3{1, -1, -1}, Vec3{-1, 1, -1}, Vec3{-1, -1, 1}};
  if (orient3d_sign(t[0], t[1], t[2], t[3]) < 0) std::swap(t[0], t[1]);
  return t;
}

TEST(Quality, RegularTet) {
  const Tet t = regular_tet();
  const TetQuality q = quality(t);
  // Edge a = 2 sqrt 2: V = a^3 / (6 sqrt 2) = 8/3. Faces' outward normals meet
  // at arccos(-1/3), so every dihedral angle is arccos(1/3) = 70.5288 deg.
  EXPECT_NEAR(q.volume, 8.0 / 3.0, 1e-14);
  EXPECT_NEAR(q.mean_ratio, 1.0, 1e-14);
  EXPECT_NEAR(q.min_dihedral_deg, std::acos(1.0 / 3.0) * kDeg, 1e-10);
  EXPECT_NEAR(q.max_dihedral_deg, 70.528779365509308, 1e-10);
  EXPECT_NEAR(q.aspect_ratio, 1.0, 1e-14);
}

TEST(Quality, RightCornerTet) {
  // O, e1, e2, e3. Edges: three of length 1, three of length sqrt 2, so
  // sum l^2 = 9; V = 1/6, mean ratio = 12 (1/2)^(2/3) / 9. The faces x=0,
  // y=0, z=0 meet at 90 deg along the edges at O; each meets the face with
  // normal (1,1,1)/sqrt 3 at arccos(1/sqrt 3) = 54.7356 deg. Areas: 3 x 1/2 and
  // sqrt 3 / 2, so the inradius is (1/2) / ((3 + sqrt 3) / 2) = 1 / (3 + sqrt 3)
  // and the aspect ratio sqrt 2 (3 + sqrt 3) / (2 sqrt 6) = (1 + sqrt 3) / 2.
  const TetQuality q = quality({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}});
  EXPECT_NEAR(q.volume, 1.0 / 6.0, 1e-15);
  EXPECT_NEAR(q.mean_ratio, 12.0 * std::cbrt(0.25) / 9.0, 1e-14);
  EXPECT_NEAR(q.min_dihedral_deg, std::acos(1.0 / std::sqrt(3.0)) * kDeg, 1e-10);
  EXPECT_NEAR(q.min_dihedral_deg, 54.735610317245346, 1e-10);
  EXPECT_NEAR(q.max_dihedral_deg, 90.0, 1e-10);
  EXPECT_NEAR(q.aspect_ratio, (1.0 + std::sqrt(3.0)) / 2.0, 1e-14);
}

struct Motion {
  std::array<Vec3, 3> rot; // orthonormal rows
  Vec3 shift;
  double scale;
  Vec3 apply(const Vec3& p) const {
    Vec3 r{};
    for (int i = 0; i < 3; ++i) r[i] = scale * (rot[i][0] * p[0] + rot[i][1] * p[1] + rot[i][2] * p[2]) + shift[i];
    return r;
  }
};

Motion random_motion(std::mt19937_64& gen) {
  std::uniform_real_distribution<double> u(-1, 1);
  // Rotation from a random unit quaternion.
  double w = u(gen), x = u(gen), y = u(gen), z = u(gen);
  const double n = std::sqrt(w * w + x * x + y * y + z * z);
  w /= n, x /= n, y /= n, z /= n;
  Motion m;
  m.rot = {Vec3{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           Vec3{2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           Vec3{2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  m.shift = {10 * u(gen), 10 * u(gen), 10 * u(gen)};
  m.scale = std::pow(10.0, 3 * u(gen));
  return m;
}

TEST(Quality, InvariantUnderScalingAndRigidMotion) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int compared = 0;
  for (int i = 0; i < 200; ++i) {
    Tet t;
    for (auto& p : t) p = {u(gen), u(gen), u(gen)};
    if (orient3d_sign(t[0], t[1], t[2], t[3]) < 0) std::swap(t[2], t[3]);
    const TetQuality q0 = quality(t);
    if (q0.mean_ratio < 1e-3) continue; // keep the comparison well conditioned
    ++compared;
    const Motion m = random_motion(gen);
    Tet moved;
    for (int k = 0; k < 4; ++k) moved[k] = m.apply(t[k]);
    const TetQuality q1 = quality(moved);
    EXPECT_NEAR(q1.volume / (m.scale * m.scale * m.scale), q0.volume, 1e-9 * std::fabs(q0.volume));
    EXPECT_NEAR(q1.mean_ratio, q0.mean_ratio, 1e-9);
    EXPECT_NEAR(q1.min_dihedral_deg, q0.min_dihedral_deg, 1e-7);
    EXPECT_NEAR(q1.max_dihedral_deg, q0.max_dihedral_deg, 1e-7);
    EXPECT_NEAR(q1.aspect_ratio, q0.aspect_ratio, 1e-9 * q0.aspect_ratio);
    EXPECT_GT(q0.mean_ratio, 0);
    EXPECT_LE(q0.mean_ratio, 1 + 1e-12);
    EXPECT_GE(q0.aspect_ratio, 1 - 1e-12);
    EXPECT_LE(q0.min_dihedral_deg, 70.5288);
    EXPECT_GE(q0.max_dihedral_deg, 70.5287);
  }
  EXPECT_GT(compared, 100);
}

TEST(Quality, InvertedTetHasNegativeMeanRatio) {
  Tet t = regular_tet();
  std::swap(t[0], t[1]);
  const TetQuality q = quality(t);
  EXPECT_NEAR(q.mean_ratio, -1.0, 1e-14);
  EXPECT_LT(q.volume, 0);
  // Angles and aspect ratio are those of the mirror image.
  EXPECT_NEAR(q.min_dihedral_deg, std::acos(1.0 / 3.0) * kDeg, 1e-10);
  EXPECT_NEAR(q.aspect_ratio, 1.0, 1e-14);
}

TEST(Quality, DegenerateTetsHaveNoNan) {
  // Convex planar quad: flat tet, faces non-degenerate.
  const TetQuality flat = quality({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{1, 1, 0}, Vec3{0, 1, 0}});
  expect_no_nan(flat);
  EXPECT_EQ(flat.volume, 0.0);
  EXPECT_EQ(flat.mean_ratio, 0.0);
  EXPECT_EQ(flat.aspect_ratio, std::numeric_limits<double>::infinity());
  EXPECT_NEAR(flat.min_dihedral_deg, 0.0, 1e-12);
  EXPECT_NEAR(flat.max_dihedral_deg, 180.0, 1e-12);
  // A point inside the triangle of the other three: the 3 inner edges open to 180.
  const TetQuality cap = quality({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0.2, 0.3, 0}});
  expect_no_nan(cap);
  EXPECT_NEAR(cap.max_dihedral_deg, 180.0, 1e-12);
  EXPECT_NEAR(cap.min_dihedral_deg, 0.0, 1e-12);
  // Collinear and coincident points (faces of zero area).
  const Tet worse[] = {{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{2, 0, 0}, Vec3{0, 1, 0}},
                       {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{2, 0, 0}, Vec3{3, 0, 0}},
                       {Vec3{1, 2, 3}, Vec3{1, 2, 3}, Vec3{1, 2, 3}, Vec3{1, 2, 3}}};
  for (const Tet& t : worse) {
    const TetQuality q = quality(t);
    expect_no_nan(q);
    EXPECT_EQ(q.mean_ratio, 0.0);
    EXPECT_EQ(q.aspect_ratio, std::numeric_limits<double>::infinity());
    EXPECT_EQ(q.min_dihedral_deg, 0.0);
    EXPECT_EQ(q.max_dihedral_deg, 180.0);
  }
  // A sliver of aspect ratio ~1e10 stays finite and small.
  const TetQuality sliver = quality({Vec3{0, 0, 1e-10}, Vec3{1, 0, -1e-10}, Vec3{1, 1, 1e-10}, Vec3{0, 1, -1e-10}});
  expect_no_nan(sliver);
  EXPECT_GT(sliver.aspect_ratio, 1e9);
  EXPECT_LT(sliver.aspect_ratio, 1e11);
  EXPECT_LT(std::fabs(sliver.mean_ratio), 1e-5);
}

TEST(Quality, HistogramBins) {
  Histogram h;
  h.lo = 0;
  h.hi = 1;
  h.add(0.5); // no bins yet: ignored
  h.counts.assign(4, 0);
  for (double v : {0.0, 0.1, 0.25, 0.3, 0.74, 0.75, 1.0, 2.0, -1.0}) h.add(v);
  h.add(std::numeric_limits<double>::infinity());
  h.add(-std::numeric_limits<double>::infinity());
  h.add(std::nan(""));
  EXPECT_EQ(h.counts, (std::vector<std::int64_t>{5, 2, 1, 4}));
}

// Two regions, one dead tet, hand-made with the core.
TEST(Quality, ReportPerRegion) {
  Mesh m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({0, 0, 1});
  m.add_vertex({1, 1, 1});
  m.add_vertex({0, 0, -1});
  m.add_vertex({0.3, 0.3, 2e-6}); // a near-flat tet over face 0,1,2
  const Index t0 = m.add_tet(0, 1, 2, 3, 1);
  const Index t1 = m.add_tet(1, 2, 3, 4, 1);
  const Index t2 = m.add_tet(0, 2, 1, 5, 2);
  const Index t3 = m.add_tet(0, 1, 2, 6, 2);
  const Index dead = m.add_tet(0, 1, 3, 4, 3);
  m.remove_tet(dead);
  for (Index t : {t0, t1, t2, t3}) ASSERT_EQ(tet_orientation(m, t), 1) << "tet " << t;

  const QualityReport r = quality_report(m);
  EXPECT_EQ(r.all.tets, 4);
  ASSERT_EQ(r.by_region.size(), 2u);
  ASSERT_EQ(r.by_region.count(1), 1u);
  ASSERT_EQ(r.by_region.count(2), 1u);
  const QualitySummary& s1 = r.by_region.at(1);
  const QualitySummary& s2 = r.by_region.at(2);
  EXPECT_EQ(s1.tets, 2);
  EXPECT_EQ(s2.tets, 2);
  for (const QualitySummary* s : {&r.all, &s1, &s2}) {
    for (const MeasureSummary* ms : {&s->mean_ratio, &s->min_dihedral_deg, &s->max_dihedral_deg, &s->aspect_ratio}) {
      EXPECT_EQ(ms->count, s->tets);
      EXPECT_EQ(total(ms->histogram), s->tets);
    }
    EXPECT_EQ(s->mean_ratio.histogram.counts.size(), 10u);
    EXPECT_EQ(s->min_dihedral_deg.histogram.counts.size(), 9u);
    EXPECT_EQ(s->max_dihedral_deg.histogram.counts.size(), 9u);
    EXPECT_EQ(s->aspect_ratio.histogram.counts.size(), 12u);
  }
  // Region 2 summary from the tets themselves (arithmetic mean, min, max).
  const TetQuality q2 = tet_quality(m, t2), q3 = tet_quality(m, t3);
  EXPECT_DOUBLE_EQ(s2.mean_ratio.mean, 0.5 * (q2.mean_ratio + q3.mean_ratio));
  EXPECT_DOUBLE_EQ(s2.mean_ratio.min, std::min(q2.mean_ratio, q3.mean_ratio));
  EXPECT_DOUBLE_EQ(s2.aspect_ratio.max, std::max(q2.aspect_ratio, q3.aspect_ratio));
  EXPECT_DOUBLE_EQ(s2.min_dihedral_deg.min, std::min(q2.min_dihedral_deg, q3.min_dihedral_deg));
  // The right-corner tet t2 has mean ratio 0.84 (bin 8); near-flat t3 falls in bin 0.
  EXPECT_EQ(s2.mean_ratio.histogram.counts[8], 1);
  EXPECT_EQ(s2.mean_ratio.histogram.counts[0], 1);
  // log10 of t3's aspect ratio is above 3: bin 6 or later of [0, 6] / 12.
  EXPECT_GT(std::log10(q3.aspect_ratio), 3.0);
  EXPECT_EQ(std::accumulate(s2.aspect_ratio.histogram.counts.begin() + 6, s2.aspect_ratio.histogram.counts.end(), 0), 1);
  EXPECT_DOUBLE_EQ(r.all.min_dihedral_deg.min, std::min(s1.min_dihedral_deg.min, s2.min_dihedral_deg.min));
  EXPECT_DOUBLE_EQ(r.all.mean_ratio.mean, 0.5 * (s1.mean_ratio.mean + s2.mean_ratio.mean));
}

TEST(Quality, EmptyMeshReport) {
  const QualityReport r = quality_report(Mesh{});
  EXPECT_EQ(r.all.tets, 0);
  EXPECT_TRUE(r.by_region.empty());
  EXPECT_EQ(r.all.mean_ratio.mean, 0.0);
  EXPECT_EQ(total(r.all.mean_ratio.histogram), 0);
}

// Every Kuhn tet of a box is the orthoscheme 0, e1, e1+e2, e1+e2+e3 up to
// symmetry and scale: edges 1,1,1, sqrt 2, sqrt 2, sqrt 3 (sum l^2 = 10),
// outward normals e1, (-e1+e2)/sqrt 2, (-e2+e3)/sqrt 2, -e3 give dihedral
// angles 45, 60 and 90 deg; face areas 1/2, 1/2, sqrt 2/2, sqrt 2/2 give the
// inradius (1/2) / (1 + sqrt 2) and aspect ratio 1 + 1/sqrt 2.
TEST(Quality, KuhnBoxTets) {
  const Mesh m = generate_box(2);
  const QualityReport r = quality_report(m);
  ASSERT_EQ(r.all.tets, 48);
  ASSERT_EQ(r.by_region.size(), 1u);
  EXPECT_EQ(r.by_region.begin()->second.tets, 48);
  const double mr = 12.0 * std::cbrt(0.25) / 10.0;
  EXPECT_NEAR(r.all.mean_ratio.min, mr, 1e-12);
  EXPECT_NEAR(r.all.mean_ratio.max, mr, 1e-12);
  EXPECT_NEAR(r.all.min_dihedral_deg.min, 45.0, 1e-9);
  EXPECT_NEAR(r.all.max_dihedral_deg.max, 90.0, 1e-9);
  EXPECT_NEAR(r.all.aspect_ratio.mean, 1.0 + 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(r.all.mean_ratio.histogram.counts[7], 48); // 0.756
}

}  // namespace
}  // namespace lamina
