// Exact closest points on segments and triangles (internal header).
#pragma once

#include <algorithm>

#include "geometry/vec.hpp"

namespace lamina::geom {

inline Vec3 load(const double* x) { return {x[0], x[1], x[2]}; }

// Closest point on segment [a, b] to p; t in [0, 1] is its parameter.
inline Vec3 closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b, double& t) {
  Vec3 ab = sub(b, a);
  double l2 = dot(ab, ab);
  t = l2 > 0 ? std::clamp(dot(sub(p, a), ab) / l2, 0.0, 1.0) : 0.0;
  return add(a, scale(ab, t));
}

// Ericson, Real-Time Collision Detection, 5.1.5: closest point on triangle
// (a, b, c) = x[0..9) to p, by Voronoi regions; bary are the weights of a, b,
// c. A vertex query returns that vertex exactly.
inline Vec3 closest_on_triangle(const Vec3& p, const double* x, double bary[3]) {
  const Vec3 a = load(x), b = load(x + 3), c = load(x + 6);
  const Vec3 ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  auto set = [&](double u, double v, double w) { bary[0] = u, bary[1] = v, bary[2] = w; };
  if (d1 <= 0 && d2 <= 0) return set(1, 0, 0), a;
  const Vec3 bp = sub(p, b);
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return set(0, 1, 0), b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    return set(1 - v, v, 0), add(a, scale(ab, v));
  }
  const Vec3 cp = sub(p, c);
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return set(0, 0, 1), c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double w = d2 / (d2 - d6);
    return set(1 - w, 0, w), add(a, scale(ac, w));
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return set(0, 1 - w, w), add(b, scale(sub(c, b), w));
  }
  const double sum = va + vb + vc;
  if (!(sum > 0)) {  // degenerate (zero-area) triangle: nearest of its edges
    double t0, t1;
    Vec3 q0 = closest_on_segment(p, a, b, t0), q1 = closest_on_segment(p, b, c, t1);
    if (dot(sub(p, q0), sub(p, q0)) <= dot(sub(p, q1), sub(p, q1))) return set(1 - t0, t0, 0), q0;
    return set(0, 1 - t1, t1), q1;
  }
  const double v = vb / sum, w = vc / sum;
  return set(1 - v - w, v, w), add(a, add(scale(ab, v), scale(ac, w)));
}

}  // namespace lamina::geom
