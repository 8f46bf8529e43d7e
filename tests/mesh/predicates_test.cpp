// orient3d_sign against exact rational evaluation (GMP).
#include "mesh/predicates.hpp"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace lamina {
namespace {

using Tet = std::array<Vec3, 4>;

int exact_sign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  mpq_class m[3][3];
  for (int k = 0; k < 3; ++k) {
    const mpq_class ak(a[k]); // exact conversion of a double
    m[0][k] = mpq_class(b[k]) - ak;
    m[1][k] = mpq_class(c[k]) - ak;
    m[2][k] = mpq_class(d[k]) - ak;
  }
  const mpq_class det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                        m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                        m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  return sgn(det);
}

int exact_sign(const Tet& t) { return exact_sign(t[0], t[1], t[2], t[3]); }
int pred_sign(const Tet& t) { return orient3d_sign(t[0], t[1], t[2], t[3]); }
int exact_path_sign(const Tet& t) { return detail::orient3d_sign_exact(t[0], t[1], t[2], t[3]); }
int float_sign(const Tet& t) {
  const double v = orient3d_value(t[0], t[1], t[2], t[3]);
  return (v > 0) - (v < 0);
}

// Tallies agreement with GMP; the float mismatches show the exact path is needed.
struct Tally {
  int cases = 0, wrong = 0, wrong_exact_path = 0, float_mismatch = 0, zeros = 0;
  void check(const Tet& t) {
    const int ref = exact_sign(t);
    ++cases;
    zeros += ref == 0;
    if (pred_sign(t) != ref) {
      if (wrong < 5) ADD_FAILURE() << "orient3d_sign wrong on case " << cases;
      ++wrong;
    }
    wrong_exact_path += exact_path_sign(t) != ref;
    float_mismatch += float_sign(t) != ref;
  }
};

class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }
  Vec3 point(double lo, double hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }
  // A double with a random sign, mantissa and binary exponent in [emin, emax].
  double wide(int emin, int emax) {
    const double m = uniform(0.5, 1.0) * (integer(0, 1) ? 1 : -1);
    return std::ldexp(m, integer(emin, emax));
  }
  std::mt19937_64& gen() { return gen_; }

 private:
  std::mt19937_64 gen_;
};

Vec3 add(const Vec3& p, const Vec3& q, double s = 1.0) {
  return {p[0] + s * q[0], p[1] + s * q[1], p[2] + s * q[2]};
}
Vec3 cross(const Vec3& p, const Vec3& q) {
  return {p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0]};
}
Vec3 sub(const Vec3& p, const Vec3& q) { return add(p, q, -1.0); }

TEST(Predicates, RandomPointsAgreeWithGmp) {
  Rng rng(1);
  Tally tally;
  for (int i = 0; i < 10000; ++i) {
    tally.check({rng.point(-1, 1), rng.point(-1, 1), rng.point(-1, 1), rng.point(-1, 1)});
  }
  // Huge and tiny uniform scales (power-of-two and not).
  for (int i = 0; i < 4000; ++i) {
    const double s = rng.wide(-1000, 300) * 1.37;
    Tet t;
    for (auto& p : t) p = {s * rng.uniform(-1, 1), s * rng.uniform(-1, 1), s * rng.uniform(-1, 1)};
    tally.check(t);
  }
  // Every coordinate with its own exponent: mixed magnitudes (big-integer path).
  for (int i = 0; i < 4000; ++i) {
    Tet t;
    for (auto& p : t) p = {rng.wide(-1074, 1000), rng.wide(-1074, 1000), rng.wide(-1074, 1000)};
    tally.check(t);
  }
  // Moderately mixed magnitudes (expansion path with rescaling).
  for (int i = 0; i < 4000; ++i) {
    Tet t;
    for (auto& p : t) p = {rng.wide(-200, 200), rng.wide(-200, 200), rng.wide(-200, 200)};
    tally.check(t);
  }
  EXPECT_EQ(tally.wrong, 0);
  EXPECT_EQ(tally.wrong_exact_path, 0);
  EXPECT_EQ(tally.cases, 22000);
}

// Points on or within a few ulps of the plane of three random points.
TEST(Predicates, NearCoplanarAgreeWithGmp) {
  Rng rng(2);
  Tally tally;
  for (int i = 0; i < 6000; ++i) {
    const double scale = std::ldexp(1.0, rng.integer(-40, 40));
    // Far from the origin the rounding of the coordinates dominates; near it
    // the point is within an ulp of the plane and the float sign is noise.
    const double far = i % 2 ? 1e3 : 0.0;
    const Vec3 offset = rng.point(-far * scale, far * scale);
    Tet t{add(offset, rng.point(-scale, scale)), add(offset, rng.point(-scale, scale)),
          add(offset, rng.point(-scale, scale)), {}};
    const double u = rng.uniform(-2, 2), v = rng.uniform(-2, 2);
    const Vec3 on = add(add(t[0], sub(t[1], t[0]), u), sub(t[2], t[0]), v);
    const Vec3 n = cross(sub(t[1], t[0]), sub(t[2], t[0]));
    const double nn = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    switch (i % 3) {
      case 0: t[3] = on; break; // rounded affine combination: nearly coplanar
      case 1: {                 // perturbed off the plane by 1e-15..1e-30 relative
        const double h = std::pow(10.0, -rng.uniform(15, 30)) * scale * (rng.integer(0, 1) ? 1 : -1);
        t[3] = add(on, n, h / nn);
        break;
      }
      default: { // moved by single ulps
        t[3] = on;
        const int k = rng.integer(0, 2), steps = rng.integer(1, 3);
        const double dir = rng.integer(0, 1) ? std::numeric_limits<double>::infinity()
                                             : -std::numeric_limits<double>::infinity();
        for (int s = 0; s < steps; ++s) t[3][k] = std::nextafter(t[3][k], dir);
      }
    }
    std::shuffle(t.begin(), t.end(), rng.gen());
    tally.check(t);
  }
  EXPECT_EQ(tally.wrong, 0);
  EXPECT_EQ(tally.wrong_exact_path, 0);
  // The floating value alone gets a good share of these wrong: the exact path is exercised.
  EXPECT_GT(tally.float_mismatch, 100);
}

// Exactly coplanar integer points (including big ones where the float value is noise).
TEST(Predicates, ExactlyCoplanarGridIsZero) {
  Rng rng(3);
  Tally tally;
  for (int i = 0; i < 6000; ++i) {
    const double big = std::ldexp(1.0, rng.integer(0, 48));
    Vec3 g[3];
    for (auto& p : g) p = {std::round(rng.uniform(-big, big)), std::round(rng.uniform(-big, big)),
                           std::round(rng.uniform(-big, big))};
    // g0 + p (g1 - g0) + q (g2 - g0) with small integers p, q stays an exact
    // integer combination when the coordinates are below 2^53.
    const Vec3 e1 = sub(g[1], g[0]), e2 = sub(g[2], g[0]);
    const double p = rng.integer(-3, 3), q = rng.integer(-3, 3);
    Tet t{g[0], g[1], g[2], add(add(g[0], e1, p), e2, q)};
    const double pow2 = std::ldexp(1.0, rng.integer(-600, 600)); // exact rescale
    for (auto& pt : t) pt = {pt[0] * pow2, pt[1] * pow2, pt[2] * pow2};
    std::shuffle(t.begin(), t.end(), rng.gen());
    tally.check(t);
    EXPECT_EQ(pred_sign(t), 0) << "case " << i;
    if (::testing::Test::HasFailure()) break;
  }
  EXPECT_EQ(tally.zeros, tally.cases);
  EXPECT_EQ(tally.wrong, 0);
  EXPECT_GT(tally.float_mismatch, 100);
  // Axis-aligned degenerate cases.
  EXPECT_EQ(orient3d_sign({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 7, 0}), 0);
  EXPECT_EQ(orient3d_sign({1, 1, 1}, {1, 1, 1}, {0, 1, 0}, {5, 7, 3}), 0);
  EXPECT_EQ(orient3d_sign({0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 7, 3}), 0);
}

// Random rotation matrix (columns orthonormal, floating).
std::array<Vec3, 3> random_rotation(Rng& rng) {
  Vec3 a = rng.point(-1, 1), b = rng.point(-1, 1);
  auto normalize = [](Vec3 v) {
    const double l = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return Vec3{v[0] / l, v[1] / l, v[2] / l};
  };
  a = normalize(a);
  b = normalize(cross(a, b));
  return {a, b, cross(a, b)};
}

Vec3 rotate(const std::array<Vec3, 3>& r, const Vec3& p) {
  return add(add(Vec3{r[0][0] * p[0], r[0][1] * p[0], r[0][2] * p[0]}, r[1], p[1]), r[2], p[2]);
}

// Slivers (four nearly coplanar corners of a square), caps and needles with
// aspect ratios 1e5..1e12, rotated and translated.
TEST(Predicates, SliversAgreeWithGmp) {
  Rng rng(4);
  Tally tally;
  for (int i = 0; i < 12000; ++i) {
    // Aspect ratio 1e5..1e12; one case in four goes on to 1e17 (ulp level).
    const double h = std::pow(10.0, i % 4 ? -rng.uniform(5, 12) : -rng.uniform(12, 17));
    Tet t;
    switch (i % 3) {
      case 0: t = {Vec3{0, 0, h}, Vec3{1, 0, -h}, Vec3{1, 1, h}, Vec3{0, 1, -h}}; break;
      case 1: t = {Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0.5, 0.8, 0}, Vec3{0.5, 0.3, h}}; break;
      default: t = {Vec3{0, 0, 0}, Vec3{h, 0, 0}, Vec3{0, h, 0}, Vec3{0.3 * h, 0.2 * h, 1}}; break;
    }
    const auto r = random_rotation(rng);
    const Vec3 shift = rng.point(-100, 100);
    for (auto& p : t) p = add(rotate(r, p), shift);
    tally.check(t);
  }
  EXPECT_EQ(tally.wrong, 0);
  EXPECT_EQ(tally.wrong_exact_path, 0);
  EXPECT_GT(tally.float_mismatch, 0);
}

int parity(const std::array<int, 4>& p) {
  int inversions = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) inversions += p[i] > p[j];
  return inversions % 2 ? -1 : 1;
}

TEST(Predicates, PermutationAntisymmetry) {
  Rng rng(5);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    Tet t{rng.point(-1, 1), rng.point(-1, 1), rng.point(-1, 1), {}};
    const double u = rng.uniform(-1, 2), v = rng.uniform(-1, 2);
    t[3] = add(add(t[0], sub(t[1], t[0]), u), sub(t[2], t[0]), v); // near-coplanar
    if (i % 2) {
      const int k = rng.integer(0, 2);
      t[3][k] = std::nextafter(t[3][k], 10.0);
    }
    const int s = exact_sign(t);
    std::array<int, 4> perm{0, 1, 2, 3};
    do {
      const Tet q{t[perm[0]], t[perm[1]], t[perm[2]], t[perm[3]]};
      ASSERT_EQ(pred_sign(q), parity(perm) * s) << "case " << i;
      ++checked;
    } while (std::next_permutation(perm.begin(), perm.end()));
  }
  EXPECT_EQ(checked, 2000 * 24);
}

TEST(Predicates, TinyAndHugeMagnitudes) {
  const double tiny = std::numeric_limits<double>::denorm_min();
  const double big = std::numeric_limits<double>::max() / 4;
  const Tet cases[] = {
      {Vec3{0, 0, 0}, Vec3{tiny, 0, 0}, Vec3{0, tiny, 0}, Vec3{0, 0, tiny}},
      {Vec3{0, 0, 0}, Vec3{tiny, 0, 0}, Vec3{0, tiny, 0}, Vec3{0, 0, -tiny}},
      {Vec3{0, 0, 0}, Vec3{big, 0, 0}, Vec3{0, big, 0}, Vec3{0, 0, big}},
      {Vec3{-big, 0, 0}, Vec3{big, 0, 0}, Vec3{0, big, 0}, Vec3{0, -big, big}},
      {Vec3{1e300, 1e-300, 0}, Vec3{1e300, 0, 1e-300}, Vec3{-1e300, 1, 0}, Vec3{0, 0, 3e-310}},
      {Vec3{1e-310, 2e-310, 0}, Vec3{3e-310, -1e-310, 0}, Vec3{0, 0, 5e-324}, Vec3{1e-300, 0, 0}},
  };
  for (const Tet& t : cases) EXPECT_EQ(pred_sign(t), exact_sign(t));
  EXPECT_EQ(pred_sign(cases[0]), 1);
  EXPECT_EQ(pred_sign(cases[1]), -1);
  EXPECT_EQ(pred_sign(cases[2]), 1);
  // Non-finite input gives 0, as documented.
  EXPECT_EQ(orient3d_sign({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nan("")}), 0);
  EXPECT_EQ(orient3d_sign({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, HUGE_VAL}), 0);
}

TEST(Predicates, ValueIsSixTimesVolume) {
  EXPECT_DOUBLE_EQ(orient3d_value({0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 4}), 24.0);
  EXPECT_DOUBLE_EQ(orient3d_value({0, 0, 0}, {0, 3, 0}, {2, 0, 0}, {0, 0, 4}), -24.0);
  EXPECT_EQ(orient3d_sign({0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0, 4}), 1);
}

TEST(Predicates, TetOrientationOfMesh) {
  Mesh m;
  m.add_vertex({0, 0, 0});
  m.add_vertex({1, 0, 0});
  m.add_vertex({0, 1, 0});
  m.add_vertex({0, 0, 1});
  m.add_vertex({0.25, 0.25, 0}); // on the plane z = 0 of vertices 0,1,2
  const Index good = m.add_tet(0, 1, 2, 3);
  const Index bad = m.add_tet(1, 0, 2, 3);
  const Index flat = m.add_tet(0, 1, 2, 4);
  EXPECT_EQ(tet_orientation(m, good), 1);
  EXPECT_EQ(tet_orientation(m, bad), -1);
  EXPECT_EQ(tet_orientation(m, flat), 0);
}

}  // namespace
}  // namespace lamina
