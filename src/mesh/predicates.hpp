// Geometric predicates with exact sign.
//
// orient3d(a,b,c,d) = det[b-a, c-a, d-a] (six times the signed volume of the
// tet abcd). The sign is exact for any finite double input: a floating-point
// filter decides the easy cases and an exact expansion evaluation decides the
// rest, so near-degenerate boundary-layer tets (aspect ratio 1e5 and more)
// are classified correctly. Validity decisions use the sign; quality choices
// may use the floating value.
//
// The filter is inline (it runs in every cavity loop); the exact fallback is
// out of line in predicates.cpp. Non-finite input (inf, NaN) gives 0.
#pragma once

#include <cmath>

#include "mesh/mesh.hpp"

namespace lamina {

namespace detail {

// Relative error bound of the floating evaluation below, as a multiple of the
// permanent (sum of absolute values of the products): Shewchuk's bound for a
// 3x3 determinant of differences is (7 + 56 eps) eps with eps = 2^-53; we use
// (7 + 64 eps) eps to also cover the rounding of adding the underflow slack.
constexpr double kEps = 0x1p-53;
constexpr double kOrient3dErrBound = (7.0 + 64.0 * kEps) * kEps;
// Absolute slack for gradual underflow: each product may lose up to 2^-1075
// in the subnormal range and the minors are scaled by |z| afterwards, so
// (|bz| + |cz| + |dz| + 2) 2^-1072 would do. 2^-960 is larger (a few more
// exact evaluations when |det| < 1e-289) but keeps the bound a normal number:
// subnormal arithmetic costs ~100 cycles per operation on x86.
constexpr double kUnderflowSlack = 0x1p-960;

// Exact sign by expansion (or big integer) arithmetic; never inlined.
int orient3d_sign_exact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// Floating determinant and its a-priori error bound.
struct Orient3dFloat {
  double det;
  double bound;
};

// P: a Vec3 or a pointer to three coordinates (e.g. into Mesh::vert2coords).
template <class P>
inline Orient3dFloat orient3d_float(const P& a, const P& b, const P& c, const P& d) {
  const double bx = b[0] - a[0], by = b[1] - a[1], bz = b[2] - a[2];
  const double cx = c[0] - a[0], cy = c[1] - a[1], cz = c[2] - a[2];
  const double dx = d[0] - a[0], dy = d[1] - a[1], dz = d[2] - a[2];
  const double cxdy = cx * dy, dxcy = dx * cy;
  const double dxby = dx * by, bxdy = bx * dy;
  const double bxcy = bx * cy, cxby = cx * by;
  const double det = bz * (cxdy - dxcy) + cz * (dxby - bxdy) + dz * (bxcy - cxby);
  const double abz = std::fabs(bz), acz = std::fabs(cz), adz = std::fabs(dz);
  const double perm = (std::fabs(cxdy) + std::fabs(dxcy)) * abz +
                      (std::fabs(dxby) + std::fabs(bxdy)) * acz +
                      (std::fabs(bxcy) + std::fabs(cxby)) * adz;
  const double bound = kOrient3dErrBound * perm + kUnderflowSlack * (abz + acz + adz + 2.0);
  return {det, bound};
}

}  // namespace detail

// +1, 0 or -1: the exact sign of det[b-a, c-a, d-a].
inline int orient3d_sign(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const detail::Orient3dFloat f = detail::orient3d_float(a, b, c, d);
  // One well-predicted branch; NaN/inf in det or bound fail the test and go
  // to the exact path.
  if (__builtin_expect(std::fabs(f.det) > f.bound, 1)) return (f.det > 0) - (f.det < 0);
  return detail::orient3d_sign_exact(a, b, c, d);
}

// Floating-point value of det[b-a, c-a, d-a] (not exact).
inline double orient3d_value(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  return detail::orient3d_float(a, b, c, d).det;
}

// Exact sign of the orientation of tet t of m (+1 for a valid tet).
inline int tet_orientation(const Mesh& m, Index t) {
  const Index* v = m.tet(t);
  return orient3d_sign(m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3]));
}

}  // namespace lamina
