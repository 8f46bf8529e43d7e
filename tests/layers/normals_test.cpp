// The most normal normal (layers/normals.hpp): the QP min |x|^2 subject to
// n_i . x >= 1, on known configurations, against an exhaustive reference and
// its KKT conditions, on nearly parallel, repeated, non-finite and
// infeasible (origin in the hull by construction) normal sets.
#include "layers/normals.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "mesh/vec3.hpp"

using namespace lamina;

namespace {

// Reference: the smallest feasible candidate over every active set of one,
// two and three constraints (the definition, without early exits).
bool reference(const std::vector<Vec3>& n, Vec3* out) {
  double best = INFINITY;
  auto consider = [&](const Vec3& x) {
    for (const Vec3& ni : n)
      if (dot(ni, x) < 1 - 1e-10) return;
    if (dot(x, x) < best) best = dot(x, x), *out = x;
  };
  const int c = static_cast<int>(n.size());
  for (int i = 0; i < c; ++i) consider(n[i]);
  for (int i = 0; i < c; ++i)
    for (int j = i + 1; j < c; ++j)
      if (dot(n[i], n[j]) > -1 + 1e-12) consider(scale(add(n[i], n[j]), 1 / (1 + dot(n[i], n[j]))));
  for (int i = 0; i < c; ++i)
    for (int j = i + 1; j < c; ++j)
      for (int k = j + 1; k < c; ++k) {
        const double det = dot(n[i], cross(n[j], n[k]));
        if (std::abs(det) < 1e-12) continue;
        consider(scale(add(add(cross(n[j], n[k]), cross(n[k], n[i])), cross(n[i], n[j])), 1 / det));
      }
  return std::isfinite(best);
}

// x is feasible (n_i . x >= 1 up to rounding), n = x / |x| and visibility =
// min_i n . n_i = 1 / |x|.
void expect_consistent(const std::vector<Vec3>& n, const MostNormal& mn, const char* what) {
  ASSERT_TRUE(mn.ok) << what;
  double vis = INFINITY;
  for (const Vec3& ni : n) {
    EXPECT_GE(dot(ni, mn.x), 1 - 1e-12 * std::max(1.0, norm(mn.x))) << what;
    vis = std::min(vis, dot(ni, mn.n));
  }
  EXPECT_NEAR(norm(mn.n), 1, 1e-14) << what;
  EXPECT_NEAR(mn.visibility, vis, 1e-14) << what;
  EXPECT_NEAR(mn.visibility * norm(mn.x), 1, 1e-12) << what;
  EXPECT_LT(dist(mn.n, scale(mn.x, 1 / norm(mn.x))), 1e-14) << what;
}

// KKT of min |x|^2 s.t. n_i . x >= 1 at a feasible x: x = sum lambda_i n_i
// over the active constraints with lambda_i >= 0. Solved for one, two or
// three active normals; false (not checked) when more are active or the
// active normals are nearly dependent.
bool kkt_checked(const std::vector<Vec3>& n, const Vec3& x, double* residual, double* min_lambda) {
  std::vector<Vec3> act;
  for (const Vec3& ni : n)
    if (dot(ni, x) < 1 + 1e-9) act.push_back(ni);
  Vec3 fit{0, 0, 0};
  std::vector<double> lambda;
  if (act.size() == 1) {
    lambda = {dot(act[0], x)};
  } else if (act.size() == 2) {
    const double c = dot(act[0], act[1]), det = 1 - c * c;
    if (det < 1e-6) return false;
    const double b0 = dot(act[0], x), b1 = dot(act[1], x);
    lambda = {(b0 - c * b1) / det, (b1 - c * b0) / det};
  } else if (act.size() == 3) {
    const double det = dot(act[0], cross(act[1], act[2]));
    if (std::abs(det) < 1e-3) return false;
    lambda = {dot(x, cross(act[1], act[2])) / det, dot(x, cross(act[2], act[0])) / det,
              dot(x, cross(act[0], act[1])) / det};
  } else {
    return false;
  }
  *min_lambda = INFINITY;
  for (std::size_t i = 0; i < act.size(); ++i) {
    fit = add(fit, scale(act[i], lambda[i]));
    *min_lambda = std::min(*min_lambda, lambda[i]);
  }
  *residual = dist(fit, x) / norm(x);
  return true;
}

std::string label(double eps, int trial) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "eps %g trial %d", eps, trial);
  return buf;
}

// Normals within about eps of axis: n_i = unit(axis + eps g_i).
std::vector<Vec3> near(const Vec3& axis, int count, double eps, std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec3> n;
  for (int i = 0; i < count; ++i) n.push_back(unit(add(axis, scale({g(rng), g(rng), g(rng)}, eps))));
  return n;
}

}  // namespace

TEST(MostNormal, PlaneRidgeAndCorner) {
  const std::vector<Vec3> plane{{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  MostNormal p = most_normal(plane.data(), 3);
  ASSERT_TRUE(p.ok);
  EXPECT_EQ(p.x, (Vec3{0, 0, 1}));
  const std::vector<Vec3> ridge{{1, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 0, 1}};
  MostNormal r = most_normal(ridge.data(), 4);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.x[0], 1, 1e-15);
  EXPECT_NEAR(r.x[1], 0, 1e-15);
  EXPECT_NEAR(r.x[2], 1, 1e-15);  // every face plane offset by exactly one unit
  EXPECT_NEAR(r.visibility, std::sqrt(0.5), 1e-15);
  const std::vector<Vec3> corner{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  MostNormal c = most_normal(corner.data(), 3);
  ASSERT_TRUE(c.ok);
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(c.x[d], 1, 1e-15);
}

TEST(MostNormal, EmptyConeIsReported) {
  // Normals surrounding the origin (a saddle corner): no direction sees all.
  std::vector<Vec3> n;
  for (int k = 0; k < 6; ++k) {
    const double a = 2 * M_PI * k / 6;
    n.push_back(unit({std::cos(a), std::sin(a), k % 2 ? 0.3 : -0.3}));
  }
  EXPECT_FALSE(most_normal(n.data(), static_cast<int>(n.size())).ok);
}

TEST(MostNormal, MatchesTheExhaustiveReference) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0, 1);
  int checked = 0, conditioned = 0, triples = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int count = 2 + trial % 9;
    const double spread = 0.1 + 0.9 * (trial % 7) / 6.0;  // cones from narrow to wide
    const Vec3 axis = unit({g(rng), g(rng), g(rng)});
    std::vector<Vec3> n;
    for (int i = 0; i < count; ++i) n.push_back(unit(add(axis, scale({g(rng), g(rng), g(rng)}, spread))));
    Vec3 ref;
    const bool has = reference(n, &ref);
    const MostNormal mn = most_normal(n.data(), count);
    ASSERT_EQ(mn.ok, has) << "trial " << trial;
    if (!has) continue;
    ++checked;
    // The objective always; x itself where the reference's active normals
    // are well conditioned (else its Cramer solve is the inaccurate one).
    EXPECT_NEAR(norm(mn.x), norm(ref), 1e-9 * norm(ref)) << "trial " << trial;
    double residual = 0, min_lambda = 0;
    if (kkt_checked(n, ref, &residual, &min_lambda)) {
      ++conditioned;
      for (int d = 0; d < 3; ++d) EXPECT_NEAR(mn.x[d], ref[d], 1e-9 * norm(ref)) << "trial " << trial;
    }
    int active = 0;
    for (const Vec3& ni : n) active += std::abs(dot(ni, mn.x) - 1) < 1e-9;
    triples += active >= 3;
  }
  EXPECT_GT(checked, 3000);
  EXPECT_GT(conditioned, 0.9 * checked);
  EXPECT_GT(triples, 100);  // three active constraints are exercised
}

TEST(MostNormal, CountsZeroOneTwo) {
  EXPECT_FALSE(most_normal(nullptr, 0).ok);
  const Vec3 a = unit({1, 2, 3}), b = unit({-1, 0, 2});
  const MostNormal one = most_normal(&a, 1);
  ASSERT_TRUE(one.ok);
  EXPECT_LT(dist(one.x, a), 1e-15);
  EXPECT_NEAR(one.visibility, 1, 1e-15);
  const std::vector<Vec3> two{a, b};
  const MostNormal mn = most_normal(two.data(), 2);
  expect_consistent(two, mn, "two");
  EXPECT_LT(dist(mn.x, scale(add(a, b), 1 / (1 + dot(a, b)))), 1e-14);  // both active
}

TEST(MostNormal, AntipodalAndNonFiniteNormalsHaveNoDirection) {
  const Vec3 a = unit({1, 2, 3});
  const std::vector<Vec3> pair{a, scale(a, -1)};
  EXPECT_FALSE(most_normal(pair.data(), 2).ok);
  const std::vector<Vec3> with_pair{unit({1, 2, 2.5}), a, unit({1, 1.5, 3}), scale(a, -1)};
  EXPECT_FALSE(most_normal(with_pair.data(), 4).ok);
  const double nan = std::nan(""), inf = INFINITY;
  const std::vector<Vec3> bad{a, {nan, 0, 1}, unit({1, 2, 2.5})};
  EXPECT_FALSE(most_normal(bad.data(), 3).ok);
  const std::vector<Vec3> all_nan(5, Vec3{nan, nan, nan});
  EXPECT_FALSE(most_normal(all_nan.data(), 5).ok);
  const std::vector<Vec3> infinite{a, {inf, 0, 0}, {0, -inf, 0}};
  EXPECT_FALSE(most_normal(infinite.data(), 3).ok);
}

// Three or four normals differing by eps only (a flat or smooth wall seen
// through rounding; the active-set enumeration failed near eps = 1e-6): the optimum is the common normal, to within eps.
TEST(MostNormal, NearlyParallelNormals) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  for (double eps : {1e-5, 3e-6, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13})
    for (int trial = 0; trial < 200; ++trial) {
      const Vec3 axis = trial % 4 == 0 ? Vec3{0, 0, 1} : unit({g(rng), g(rng), g(rng)});
      const std::vector<Vec3> n = near(axis, 3 + trial % 2, eps, rng);
      const MostNormal mn = most_normal(n.data(), static_cast<int>(n.size()));
      const std::string what = label(eps, trial);
      expect_consistent(n, mn, what.c_str());
      EXPECT_LT(dist(mn.x, axis), 1e-6 + 10 * eps) << what;
    }
}

// Groups of nearly parallel normals at a ridge (two directions) and a
// corner (three): the optimum is the sum of the group directions.
TEST(MostNormal, NearlyParallelGroupsAtRidgeAndCorner) {
  std::mt19937 rng(12);
  const Vec3 e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (double eps : {1e-7, 1e-10, 1e-13})
    for (int groups = 2; groups <= 3; ++groups)
      for (int trial = 0; trial < 50; ++trial) {
        std::vector<Vec3> n;
        Vec3 expected{0, 0, 0};
        for (int k = 0; k < groups; ++k) {
          const std::vector<Vec3> group = near(e[k], 2 + trial % 3, eps, rng);
          n.insert(n.end(), group.begin(), group.end());
          expected = add(expected, e[k]);
        }
        std::shuffle(n.begin(), n.end(), rng);
        const MostNormal mn = most_normal(n.data(), static_cast<int>(n.size()));
        const std::string what = label(eps, groups * 1000 + trial);
        expect_consistent(n, mn, what.c_str());
        EXPECT_LT(dist(mn.x, expected), 1e-6) << what;
      }
}

// Every normal repeated (exactly, or with rounding noise): the optimum of
// the set without repeats.
TEST(MostNormal, DuplicatedNormals) {
  std::mt19937 rng(13);
  std::normal_distribution<double> g(0, 1);
  int checked = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 axis = unit({g(rng), g(rng), g(rng)});
    std::vector<Vec3> base;
    for (int i = 0; i < 2 + trial % 5; ++i) base.push_back(unit(add(axis, scale({g(rng), g(rng), g(rng)}, 0.5))));
    Vec3 ref;
    if (!reference(base, &ref)) continue;
    std::vector<Vec3> n;
    for (const Vec3& b : base)
      for (int copy = 0; copy < 1 + trial % 3; ++copy)
        n.push_back(trial % 2 ? b : unit(add(b, scale({g(rng), g(rng), g(rng)}, 1e-16))));
    std::shuffle(n.begin(), n.end(), rng);
    const MostNormal mn = most_normal(n.data(), static_cast<int>(n.size()));
    const std::string what = "trial " + std::to_string(trial);
    expect_consistent(n, mn, what.c_str());
    EXPECT_LT(dist(mn.x, ref), 1e-8 * norm(ref)) << what;
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

// Sets whose hull holds the origin by construction (a positive combination
// of them vanishes): no direction sees them all.
TEST(MostNormal, RandomInfeasibleSets) {
  std::mt19937 rng(14);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> w(0.05, 1);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<Vec3> n;
    Vec3 sum{0, 0, 0};
    const int spanning = 2 + trial % 3;  // antipodal pair, planar saddle, or a tetrahedron around 0
    for (int i = 0; i < spanning - 1; ++i) {
      n.push_back(unit({g(rng), g(rng), g(rng)}));
      sum = add(sum, scale(n.back(), w(rng)));
    }
    n.push_back(unit(scale(sum, -1)));  // sum + |sum| n.back() = 0
    // Extra normals near the others (a wide but plausible fan).
    for (int i = 0; i < trial % 6; ++i) n.push_back(unit(add(n[i % spanning], scale({g(rng), g(rng), g(rng)}, 0.3))));
    std::shuffle(n.begin(), n.end(), rng);
    EXPECT_FALSE(most_normal(n.data(), static_cast<int>(n.size())).ok) << "trial " << trial;
  }
}

// Random feasible fans of 2 to 40 normals: x is feasible and optimal
// (x = sum lambda_i n_i, lambda_i >= 0 over the active constraints).
TEST(MostNormal, KktOnRandomFeasibleSets) {
  std::mt19937 rng(15);
  std::normal_distribution<double> g(0, 1);
  int checked = 0, feasible = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int count = 2 + trial % 39;
    const double spread = 0.02 + 0.6 * (trial % 5) / 4.0;
    const Vec3 axis = unit({g(rng), g(rng), g(rng)});
    std::vector<Vec3> n;
    for (int i = 0; i < count; ++i) n.push_back(unit(add(axis, scale({g(rng), g(rng), g(rng)}, spread))));
    const MostNormal mn = most_normal(n.data(), count);
    if (!mn.ok) {
      // Then the axis is no visible direction either (else its visibility
      // bounds the optimum's from below).
      double low = INFINITY;
      for (const Vec3& ni : n) low = std::min(low, dot(ni, axis));
      EXPECT_LE(low, 1e-9) << "trial " << trial;
      continue;
    }
    ++feasible;
    const std::string what = "trial " + std::to_string(trial);
    expect_consistent(n, mn, what.c_str());
    double residual = 0, min_lambda = 0;
    if (!kkt_checked(n, mn.x, &residual, &min_lambda)) continue;
    ++checked;
    EXPECT_LT(residual, 1e-9) << what;
    EXPECT_GT(min_lambda, -1e-9) << what;
  }
  EXPECT_GT(feasible, 2000);
  EXPECT_GT(checked, 0.9 * feasible);
}

// The visibility is the best one: no worse than that of the mean direction
// (the layer builder's former fallback, layers.cpp mean_normal_step), from
// nearly parallel normals to wide fans. So most_normal is ok whenever the
// mean direction sees every normal.
TEST(MostNormal, NoWorseThanTheMeanDirection) {
  std::mt19937 rng(16);
  std::normal_distribution<double> g(0, 1);
  int seen = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int count = 2 + trial % 12;
    const double spread = std::pow(10.0, -13 + 13.0 * (trial % 27) / 26.0);
    const std::vector<Vec3> n = near(unit({g(rng), g(rng), g(rng)}), count, spread, rng);
    Vec3 mean{0, 0, 0};
    for (const Vec3& ni : n) mean = add(mean, ni);
    mean = unit(mean);
    double low = INFINITY;
    for (const Vec3& ni : n) low = std::min(low, dot(ni, mean));
    if (!(low > 0)) continue;
    ++seen;
    const MostNormal mn = most_normal(n.data(), count);
    ASSERT_TRUE(mn.ok) << label(spread, trial);
    EXPECT_GE(mn.visibility, low - 1e-14) << label(spread, trial);
  }
  EXPECT_GT(seen, 2500);
}

namespace {
// max over in-plane directions of min_i d . n_i, sampled every 0.01 deg.
double sampled_in_plane(const std::vector<Vec3>& normals, const Vec3& p) {
  const Vec3 e1 = unit(std::abs(p[0]) < 0.9 ? cross(p, Vec3{1, 0, 0}) : cross(p, Vec3{0, 1, 0}));
  const Vec3 e2 = cross(p, e1);
  double best = -1;
  for (int k = 0; k < 36000; ++k) {
    const double a = k * M_PI / 18000;
    const Vec3 d = add(scale(e1, std::cos(a)), scale(e2, std::sin(a)));
    double lo = 1;
    for (const Vec3& n : normals) lo = std::min(lo, dot(d, n));
    best = std::max(best, lo);
  }
  return best;
}
}  // namespace

// In a plane: the exact optimum against a 0.01 deg sampling on random fans;
// it lies in the plane, x offsets every face by at least 1 (the active ones
// by 1), and it is no worse than the projection of the optimum in space
// (what the layer builder took before), strictly better on some fans.
TEST(MostNormalInPlane, ExactAndNoWorseThanTheProjectedOptimum) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  int better = 0;
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE(trial);
    const Vec3 p = unit(Vec3{u(rng), u(rng), u(rng)});
    const int count = 1 + trial % 6;
    const Vec3 axis = unit(Vec3{u(rng), u(rng), u(rng)});
    std::vector<Vec3> n;
    for (int i = 0; i < count; ++i) n.push_back(unit(add(axis, scale(Vec3{u(rng), u(rng), u(rng)}, 0.6))));
    const MostNormal in = most_normal_in_plane(n.data(), count, p);
    const double sampled = sampled_in_plane(n, p);
    EXPECT_GE(in.visibility, sampled - 1e-9);
    // At a crossing the envelope has a kink of slope up to 2: the 0.01 deg
    // sampling misses the optimum by at most 2 x 0.005 deg = 1.75e-4.
    EXPECT_LE(in.visibility, sampled + 1.8e-4);
    EXPECT_NEAR(dot(in.n, p), 0.0, 1e-12);
    if (!in.ok) {
      EXPECT_LT(in.visibility, 1e-9);
      continue;
    }
    double low = INFINITY;
    for (const Vec3& ni : n) low = std::min(low, dot(ni, in.x));
    EXPECT_NEAR(low, 1.0, 1e-9);
    const MostNormal free = most_normal(n.data(), count);
    if (!free.ok) continue;
    const Vec3 proj = sub(free.n, scale(p, dot(free.n, p)));
    if (norm(proj) < 1e-9) continue;
    double proj_vis = INFINITY;
    for (const Vec3& ni : n) proj_vis = std::min(proj_vis, dot(ni, unit(proj)));
    EXPECT_GE(in.visibility, proj_vis - 1e-12);
    better += in.visibility > proj_vis + 1e-3;
  }
  EXPECT_GT(better, 10);
}

TEST(MostNormalInPlane, EmptyAndNonFinite) {
  EXPECT_FALSE(most_normal_in_plane(nullptr, 0, Vec3{0, 0, 1}).ok);
  const Vec3 bad[1] = {Vec3{NAN, 0, 1}};
  EXPECT_FALSE(most_normal_in_plane(bad, 1, Vec3{0, 1, 0}).ok);
  // One face square to the plane: the column stands on it.
  const Vec3 one[1] = {Vec3{0, 0, 1}};
  const MostNormal mn = most_normal_in_plane(one, 1, Vec3{0, 1, 0});
  ASSERT_TRUE(mn.ok);
  EXPECT_NEAR(mn.visibility, 1.0, 1e-12);
  EXPECT_NEAR(mn.x[2], 1.0, 1e-12);
}
