#include "geometry/ridge.hpp"

#include <algorithm>
#include <cmath>

namespace lamina::geom {
namespace {

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

}  // namespace

Projection project_to_ridge(const Geometry& g, Index s0, Index s1, const Vec3& p) {
  Projection out;
  if (!g.has_surface(s0) || !g.has_surface(s1)) return out;
  Vec3 x = p;
  const double tol = std::max(g.tolerance(), 1e-12);
  for (int k = 0; k < 50; ++k) {
    const Projection a = g.project_surface(s0, x, nullptr);
    if (!a.ok) return out;
    const Projection b = g.project_surface(s1, a.point, nullptr);
    if (!b.ok) return out;
    x = b.point;
    if (distance(a.point, b.point) <= tol) {
      out.ok = true;
      out.point = x;
      out.distance = distance(p, x);
      return out;
    }
  }
  return out;
}

bool curve_point_on_ridge(const Geometry& g, Index s0, Index s1, const Projection& onto, const Vec3& from) {
  if (!onto.ok) return false;
  const double tol = std::max(1e3 * g.tolerance(), 1e-3 * distance(onto.point, from));
  const Vec3& t = onto.direction;
  for (Index s : {s0, s1}) {
    if (!g.has_surface(s)) return false;
    const Projection q = g.project_surface(s, onto.point, nullptr);
    if (!q.ok || q.distance > tol) return false;
    const Vec3& n = q.direction;
    if (std::abs(t[0] * n[0] + t[1] * n[1] + t[2] * n[2]) > 0.05) return false;
  }
  return true;
}

}  // namespace lamina::geom
