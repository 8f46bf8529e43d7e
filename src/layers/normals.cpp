#include "layers/normals.hpp"

#include <algorithm>
#include <cmath>

#include "mesh/vec3.hpp"

namespace lamina {
namespace {

// Below this visibility (|p*|, the distance from the origin to the hull of
// the normals) there is no usable direction: x would be longer than 1e9.
constexpr double kMinVisibility = 1e-9;
// Each accepted step strictly shortens p, so the loop ends by itself; the
// bound only guards against rounding games (and NaN input, which stops at
// the first scan anyway). Typical fans take 2 to 5 steps.
constexpr int kMaxSteps = 64;
// Below this visibility the result is refined by a primal solve (polish).
constexpr double kPolishBelow = 0.1;

// The current simplex: up to three normals (indices into the input) whose
// hull's point nearest the origin is p, with positive barycentric weights.
struct Simplex {
  Vec3 pt[3];
  int id[3];
  int size = 0;
};

// The best point of the candidates tried so far (the nearest to the origin).
struct Best {
  Vec3 p{0, 0, 0};
  double pp = INFINITY;
  int mask = 0;  // which of the four points (the simplex's, then the new one) support p
};

void offer(Best* best, const Vec3& p, int mask) {
  const double pp = dot(p, p);
  if (pp < best->pp) *best = {p, pp, mask};
}

// The point of segment [a, b] nearest the origin, offered when strictly
// inside (the end points are offered on their own).
bool try_segment(const Vec3& a, const Vec3& b, int mask, Best* best) {
  const Vec3 e = sub(b, a);
  const double ee = dot(e, e), ae = -dot(a, e);  // t = ae / ee
  if (!(ae > 0 && ae < ee)) return false;
  const double t = ae / ee;
  offer(best, add(scale(a, 1 - t), scale(b, t)), mask);
  return true;
}

// The point of triangle (a, b, c) nearest the origin, offered when it is
// the projection of the origin and inside (positive barycentric weights).
// e1 = b - a, e2 = c - a, nrm = e1 x e2. The point is formed as a convex
// combination, so rounding in the weights of a tiny triangle (nearly
// parallel normals) moves it within the triangle only. Slivers (sine of
// the angle at a below 1e-10) are left to the edges.
bool try_triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& e1, const Vec3& e2, const Vec3& nrm,
                  int mask, Best* best) {
  const double nn = dot(nrm, nrm);
  const double vb = dot(nrm, cross(e2, a)), vc = dot(nrm, cross(a, e1));  // weights times nn
  if (!(vb > 0 && vc > 0 && vb + vc < nn && nn > 1e-20 * dot(e1, e1) * dot(e2, e2))) return false;
  const double wb = vb / nn, wc = vc / nn;
  offer(best, add(add(scale(a, 1 - wb - wc), scale(b, wb)), scale(c, wc)), mask);
  return true;
}

bool try_triangle(const Vec3& a, const Vec3& b, const Vec3& c, int mask, Best* best) {
  const Vec3 e1 = sub(b, a), e2 = sub(c, a);
  return try_triangle(a, b, c, e1, e2, cross(e1, e2), mask, best);
}

// Whether the origin is strictly inside tetrahedron (a, b, c, d). Flat ones
// (volume below 1e-12 of the edge product) answer no: the origin is then
// within about 1e-12 of a face, and that face's point reports it.
bool tet_holds_origin(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const Vec3 e1 = sub(b, a), e2 = sub(c, a), e3 = sub(d, a);
  const Vec3 c23 = cross(e2, e3);
  double det = dot(e1, c23);
  // Barycentric weights of the origin for b, c, d, times det.
  double s = -dot(a, c23), t = -dot(a, cross(e3, e1)), u = -dot(a, cross(e1, e2));
  if (det < 0) det = -det, s = -s, t = -t, u = -u;
  return s > 0 && t > 0 && u > 0 && s + t + u < det &&
         det * det > 1e-24 * dot(e1, e1) * dot(e2, e2) * dot(e3, e3);
}

// The face (a, b, w) of tetrahedron (a, b, w, z). Inner: the origin is
// clearly on z's side of its plane, so the nearest point is not inside this
// face (nothing offered). Nearest: the origin is clearly on the other side
// and projects inside the face, so that projection is the nearest point of
// the whole tetrahedron (which lies beyond the plane). Other: flat or
// outside, the face's point (if any) was offered.
enum class Face { Inner, Nearest, Other };

Face try_face(const Vec3& a, const Vec3& b, const Vec3& w, const Vec3& z, int mask, Best* best) {
  const Vec3 e1 = sub(b, a), e2 = sub(w, a), ez = sub(z, a);
  const Vec3 nrm = cross(e1, e2);
  const double hz = dot(nrm, ez), h0 = -dot(nrm, a);
  const bool thick = hz * hz > 1e-24 * dot(nrm, nrm) * dot(ez, ez);
  if (thick && h0 * hz > 0) return Face::Inner;
  const bool inside = try_triangle(a, b, w, e1, e2, nrm, mask, best);
  return inside && thick && h0 * hz < 0 ? Face::Nearest : Face::Other;
}

// The point of hull(simplex + w) nearest the origin among the faces that
// contain w (the others were the previous simplex: no progress there).
// A projection inside a segment, a triangle, or an outer face of the
// tetrahedron is the nearest point of the whole (the rest lies beyond its
// line or plane), which ends the search. False when the origin is inside
// (the hull spans more than a hemisphere).
bool nearest_with(const Simplex& s, const Vec3& w, Best* best) {
  const Vec3* q = s.pt;
  const int bw = 1 << 3;
  if (s.size == 1 && try_segment(q[0], w, bw | 1, best)) return true;
  if (s.size == 2 && try_triangle(q[0], q[1], w, bw | 3, best)) return true;
  bool inner = s.size == 3;
  if (s.size == 3) {
    const int masks[3] = {bw | 3, bw | 6, bw | 5};
    for (int f = 0; f < 3; ++f) {
      const Face r = try_face(q[f], q[(f + 1) % 3], w, q[(f + 2) % 3], masks[f], best);
      if (r == Face::Nearest) return true;
      inner = inner && r == Face::Inner;
    }
  }
  offer(best, w, bw);
  for (int i = 0; i < s.size && s.size > 1; ++i) try_segment(q[i], w, bw | 1 << i, best);
  return !(inner && tet_holds_origin(q[0], q[1], q[2], w));
}

// The normal with the smallest n_i . p (arg -1 when none compares: NaN).
struct Scan {
  int arg = -1;
  double low = INFINITY;
};

Scan scan(const Vec3* n, int count, const Vec3& p) {
  Scan sc;
  for (int i = 0; i < count; ++i) {
    const double d = dot(n[i], p);
    if (d < sc.low) sc.low = d, sc.arg = i;
  }
  return sc;
}

bool in_simplex(const Simplex& s, int id) {
  for (int i = 0; i < s.size; ++i)
    if (s.id[i] == id) return true;
  return false;
}

// x with s.pt[i] . x = 1 for the support of p, in the span of s.pt (the
// primal side of the same active set); not finite when the support is
// (nearly) dependent.
Vec3 active_set_solution(const Simplex& s) {
  const Vec3 &a = s.pt[0], &b = s.pt[1], &c = s.pt[2];
  if (s.size == 1) return scale(a, 1 / dot(a, a));
  if (s.size == 2) {
    const double ab = dot(a, b), det = dot(cross(a, b), cross(a, b));
    return add(scale(a, (dot(b, b) - ab) / det), scale(b, (dot(a, a) - ab) / det));
  }
  const Vec3 bc = cross(b, c), ca = cross(c, a), ab = cross(a, b);
  return scale(add(add(bc, ca), ab), 1 / dot(a, bc));
}

// Near a saddle (small visibility) x = p / |p|^2 amplifies the rounding of
// p by 1 / |p|^2; the primal solve of the active set is then the accurate
// one. It is kept when, scaled to feasibility, it is no longer than r.x.
void polish(const Vec3* n, int count, const Simplex& s, MostNormal* r) {
  Vec3 x = active_set_solution(s);
  if (!finite(x)) return;
  const Scan sc = scan(n, count, x);
  if (!(sc.low > 0)) return;
  x = scale(x, 1 / sc.low);
  const double len = norm(x);
  if (!(len < norm(r->x))) return;
  r->x = x;
  r->n = scale(x, 1 / len);
  r->visibility = 1 / len;
}

}  // namespace

// Gilbert's (GJK) nearest-point iteration on the hull of the normals: p is
// the nearest point of a simplex of at most three normals; the normal least
// aligned with p joins it and the simplex keeps the support of the new
// nearest point. p is optimal when no normal lies below the plane through
// p normal to p (n_i . p >= |p|^2 up to rounding), which takes 2 to 4 steps
// on a layer front. Every p is a convex combination of the normals, so
// nearly parallel or repeated normals only make the simplex small, never
// the answer wrong.
MostNormal most_normal(const Vec3* n, int count) {
  MostNormal r;
  if (count <= 0) return r;
  // Start from the normal least aligned with their mean (a point of the
  // hull): usually an active one.
  Vec3 mean{0, 0, 0};
  for (int i = 0; i < count; ++i) mean = add(mean, n[i]);
  if (!finite(mean)) return r;  // some normal is not finite
  Scan sc = scan(n, count, mean);
  if (sc.arg < 0) return r;
  Simplex s;
  s.pt[0] = n[sc.arg];
  s.id[0] = sc.arg;
  s.size = 1;
  Vec3 p = n[sc.arg];
  double pp = dot(p, p);
  for (int step = 0; step < kMaxSteps; ++step) {
    sc = scan(n, count, p);  // at exit: the scan of the final p
    const double gap = pp - sc.low;  // >= 0 up to rounding, 0 at the optimum
    if (sc.arg < 0 || in_simplex(s, sc.arg) || gap <= 0 || gap * gap <= 1e-30 * pp) break;
    const int w = sc.arg;
    Best best;
    if (!nearest_with(s, n[w], &best)) return r;
    if (!(best.pp < pp)) break;
    Simplex next;
    for (int i = 0; i < 4; ++i)
      if (best.mask >> i & 1) {
        next.pt[next.size] = i < 3 ? s.pt[i] : n[w];
        next.id[next.size++] = i < 3 ? s.id[i] : w;
      }
    s = next;
    p = best.p;
    pp = best.pp;
  }
  // x = p / min_i n_i . p: p / |p|^2 up to rounding, and feasible anyway.
  const double len = std::sqrt(pp);
  if (!(len > kMinVisibility) || !(sc.low > kMinVisibility * len)) return r;
  r.ok = true;
  r.x = scale(p, 1 / sc.low);
  r.n = scale(p, 1 / len);
  r.visibility = sc.low / len;
  if (r.visibility < kPolishBelow) polish(n, count, s, &r);
  return r;
}

MostNormal most_normal_in_plane(const Vec3* n, int count, const Vec3& plane) {
  MostNormal r;
  r.visibility = -2;
  auto min_dot = [&](const Vec3& d) {
    double lo = 1;
    for (int i = 0; i < count; ++i) lo = std::min(lo, dot(d, n[i]));
    return lo;
  };
  auto try_direction = [&](const Vec3& d) {
    const double l = norm(d);
    if (!(l > 1e-12)) return;
    const Vec3 u = scale(d, 1 / l);
    const double v = min_dot(u);
    if (v > r.visibility) r.visibility = v, r.n = u;
  };
  for (int i = 0; i < count; ++i) {
    if (!(std::isfinite(n[i][0]) && std::isfinite(n[i][1]) && std::isfinite(n[i][2]))) return MostNormal{};
    try_direction(sub(n[i], scale(plane, dot(n[i], plane))));
  }
  for (int i = 0; i < count; ++i)
    for (int j = i + 1; j < count; ++j) {
      const Vec3 d = cross(plane, sub(n[i], n[j]));
      try_direction(d);
      try_direction(scale(d, -1.0));
    }
  // Every normal along the plane's normal: any in-plane direction is as good.
  try_direction(std::abs(plane[0]) < 0.9 ? cross(plane, Vec3{1, 0, 0}) : cross(plane, Vec3{0, 1, 0}));
  r.ok = count > 0 && r.visibility >= kMinVisibility;
  if (r.ok) r.x = scale(r.n, 1 / r.visibility);
  return r;
}

}  // namespace lamina
