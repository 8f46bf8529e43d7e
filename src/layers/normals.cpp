#include "layers/normals.hpp"

#include <algorithm>
#include <cmath>

#include "mesh/vec3.hpp"

namespace lamina {
namespace {

bool feasible(const Vec3& x, const Vec3* n, int count) {
  for (int i = 0; i < count; ++i)
    if (dot(n[i], x) < 1.0 - 1e-10) return false;
  return true;
}

// x with n_a . x = n_b . x = n_c . x = 1 (Cramer), false when singular.
bool solve3(const Vec3& a, const Vec3& b, const Vec3& c, Vec3* x) {
  const Vec3 bc{b[1] * c[2] - b[2] * c[1], b[2] * c[0] - b[0] * c[2], b[0] * c[1] - b[1] * c[0]};
  const Vec3 ca{c[1] * a[2] - c[2] * a[1], c[2] * a[0] - c[0] * a[2], c[0] * a[1] - c[1] * a[0]};
  const Vec3 ab{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  const double det = dot(a, bc);
  if (std::abs(det) < 1e-12) return false;
  for (int d = 0; d < 3; ++d) (*x)[d] = (bc[d] + ca[d] + ab[d]) / det;
  return true;
}

}  // namespace

// A feasible candidate of one or two active constraints is the optimum
// (its multipliers are positive: x = n_i, or x = (n_i + n_j) / (1 + n_i . n_j),
// so it satisfies the KKT conditions of this convex problem), and so are
// the first ones found; three active constraints are tried only when no
// single or pair candidate is feasible, keeping the smallest feasible one.
MostNormal most_normal(const Vec3* n, int count) {
  MostNormal best;
  double best_norm2 = INFINITY;
  auto consider = [&](const Vec3& x) {
    const double n2 = dot(x, x);
    if (n2 < best_norm2 && feasible(x, n, count)) {
      best_norm2 = n2;
      best.x = x;
    }
  };
  for (int i = 0; i < count && !std::isfinite(best_norm2); ++i) consider(n[i]);
  for (int i = 0; i < count && !std::isfinite(best_norm2); ++i)
    for (int j = i + 1; j < count && !std::isfinite(best_norm2); ++j) {
      const double c = dot(n[i], n[j]);
      if (c <= -1.0 + 1e-12) continue;
      const double s = 1.0 / (1.0 + c);
      consider({s * (n[i][0] + n[j][0]), s * (n[i][1] + n[j][1]), s * (n[i][2] + n[j][2])});
    }
  if (!std::isfinite(best_norm2))
    for (int i = 0; i < count; ++i)
      for (int j = i + 1; j < count; ++j)
        for (int k = j + 1; k < count; ++k) {
          Vec3 x;
          if (solve3(n[i], n[j], n[k], &x)) consider(x);
        }
  if (!std::isfinite(best_norm2)) return best;
  best.ok = true;
  const double len = std::sqrt(best_norm2);
  best.n = {best.x[0] / len, best.x[1] / len, best.x[2] / len};
  best.visibility = INFINITY;
  for (int i = 0; i < count; ++i) best.visibility = std::min(best.visibility, dot(best.n, n[i]));
  return best;
}

}  // namespace lamina
