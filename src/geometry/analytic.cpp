// Analytic backend: exact closest points on planes, spheres, cylinders,
// lines and circles.
#include "geometry/analytic.hpp"

#include <cmath>

#include "base/error.hpp"
#include "geometry/vec.hpp"

namespace lamina::geom {
namespace {

enum Kind { kPlane = 0, kSphere = 1, kCylinder = 2, kLine = 3, kCircle = 4 };

// Below this length (relative to the radius, or absolute 1e-300) a radial
// direction is undefined: the point is on the centre / axis.
bool degenerate(double length, double r) { return !(length > 1e-14 * r) || !(length > 1e-300); }

Vec3 checked_unit(const Vec3& v, const char* what, Index tag) {
  Vec3 u = unit(v);
  if (!finite(v) || norm(u) == 0) throw_error("AnalyticGeometry: ", what, " of entity ", tag, " is zero or not finite");
  return u;
}

void check_point(const Vec3& p, const char* what, Index tag) {
  if (!finite(p)) throw_error("AnalyticGeometry: ", what, " of entity ", tag, " is not finite");
}

void check_radius(double r, Index tag) {
  if (!(r > 0) || !std::isfinite(r)) throw_error("AnalyticGeometry: radius of entity ", tag, " must be > 0, got ", r);
}

Projection make(const Vec3& p, const Vec3& q, const Vec3& dir) {
  Projection out;
  out.ok = true;
  out.point = q;
  out.direction = dir;
  out.distance = dist(p, q);
  return out;
}

}  // namespace

void AnalyticGeometry::add_plane(Index tag, const Vec3& point, const Vec3& normal) {
  check_point(point, "point", tag);
  Shape s = Shape{kPlane, point, checked_unit(normal, "normal", tag), 0, true};
  surfaces_[tag] = s;
}

void AnalyticGeometry::add_sphere(Index tag, const Vec3& centre, double radius, bool outward) {
  check_point(centre, "centre", tag);
  check_radius(radius, tag);
  Shape s = Shape{kSphere, centre, {0, 0, 0}, radius, outward};
  surfaces_[tag] = s;
}

void AnalyticGeometry::add_cylinder(Index tag, const Vec3& axis_point, const Vec3& axis_direction, double radius,
                                    bool outward) {
  check_point(axis_point, "axis point", tag);
  check_radius(radius, tag);
  Shape s = Shape{kCylinder, axis_point, checked_unit(axis_direction, "axis direction", tag), radius, outward};
  surfaces_[tag] = s;
}

void AnalyticGeometry::add_line(Index tag, const Vec3& point, const Vec3& direction) {
  check_point(point, "point", tag);
  Shape s = Shape{kLine, point, checked_unit(direction, "direction", tag), 0, true};
  curves_[tag] = s;
}

void AnalyticGeometry::add_circle(Index tag, const Vec3& centre, const Vec3& axis, double radius) {
  check_point(centre, "centre", tag);
  check_radius(radius, tag);
  Shape s = Shape{kCircle, centre, checked_unit(axis, "axis", tag), radius, true};
  curves_[tag] = s;
}

bool AnalyticGeometry::has_surface(Index tag) const { return surfaces_.count(tag) > 0; }
bool AnalyticGeometry::has_curve(Index tag) const { return curves_.count(tag) > 0; }

std::vector<Index> AnalyticGeometry::surfaces() const {
  std::vector<Index> out;
  for (const auto& kv : surfaces_) out.push_back(kv.first);
  return out;
}

std::vector<Index> AnalyticGeometry::curves() const {
  std::vector<Index> out;
  for (const auto& kv : curves_) out.push_back(kv.first);
  return out;
}

Projection AnalyticGeometry::project_surface(Index tag, const Vec3& p, const Vec3* /*guess*/) const {
  auto it = surfaces_.find(tag);
  if (it == surfaces_.end() || !finite(p)) return {};
  const Shape& s = it->second;
  Vec3 d = sub(p, s.a);
  if (s.kind == kPlane) return make(p, sub(p, scale(s.b, dot(d, s.b))), s.b);
  Vec3 radial = d;
  if (s.kind == kCylinder) radial = sub(d, scale(s.b, dot(d, s.b)));
  double len = norm(radial);
  if (degenerate(len, s.r)) return {};  // centre or axis: every direction is closest
  Vec3 u = scale(radial, 1.0 / len);
  Vec3 q = add(sub(p, radial), scale(u, s.r));
  return make(p, q, s.outward ? u : scale(u, -1.0));
}

Projection AnalyticGeometry::project_curve(Index tag, const Vec3& p, const Vec3* /*guess*/) const {
  auto it = curves_.find(tag);
  if (it == curves_.end() || !finite(p)) return {};
  const Shape& s = it->second;
  Vec3 d = sub(p, s.a);
  Vec3 along = scale(s.b, dot(d, s.b));
  if (s.kind == kLine) return make(p, add(s.a, along), s.b);
  Vec3 radial = sub(d, along);
  double len = norm(radial);
  if (degenerate(len, s.r)) return {};  // on the axis: every point of the circle is closest
  Vec3 u = scale(radial, 1.0 / len);
  return make(p, add(s.a, scale(u, s.r)), cross(s.b, u));
}

AnalyticGeometry sphere_in_box_model(const SphereCaseOptions& options) {
  AnalyticGeometry g;
  for (int d = 0; d < 3; ++d)
    for (int side = 0; side < 2; ++side) {
      Vec3 p{0, 0, 0}, n{0, 0, 0};
      n[d] = side ? 1 : -1;
      p[d] = n[d] * options.half_width;
      g.add_plane(2 * d + 1 + side, p, n);
    }
  g.add_sphere(7, {0, 0, 0}, options.radius, false);
  return g;
}

}  // namespace lamina::geom
