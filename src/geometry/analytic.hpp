// Analytic geometry backend: planes, spheres, cylinders; lines and circles.
#pragma once

#include "geometry/geometry.hpp"
#include "mesh/generate.hpp"

namespace lamina::geom {

class AnalyticGeometry : public Geometry {
 public:
  // Surfaces. Normals point along `normal` (plane), away from the centre /
  // axis (sphere, cylinder) when outward is true, else toward it.
  void add_plane(Index tag, const Vec3& point, const Vec3& normal);
  void add_sphere(Index tag, const Vec3& centre, double radius, bool outward = true);
  void add_cylinder(Index tag, const Vec3& axis_point, const Vec3& axis_direction, double radius, bool outward = true);
  // Curves: tangents are `direction` (line) and axis x radial (circle).
  // Degenerate queries (a sphere's centre, a point on a cylinder's or
  // circle's axis) return ok = false. Bad parameters (zero direction,
  // radius <= 0, non-finite values) throw Error naming the entity.
  void add_line(Index tag, const Vec3& point, const Vec3& direction);
  void add_circle(Index tag, const Vec3& centre, const Vec3& axis, double radius);

  bool has_surface(Index tag) const override;
  bool has_curve(Index tag) const override;
  std::vector<Index> surfaces() const override;
  std::vector<Index> curves() const override;
  Projection project_surface(Index tag, const Vec3& p, const Vec3* guess = nullptr) const override;
  Projection project_curve(Index tag, const Vec3& p, const Vec3* guess = nullptr) const override;

 private:
  struct Shape {
    int kind;  // 0 plane, 1 sphere, 2 cylinder, 3 line, 4 circle
    Vec3 a, b;
    double r;
    bool outward;
  };
  std::map<Index, Shape> surfaces_, curves_;
};

// The model of the built-in sphere-in-box case (mesh/generate.hpp): the
// box faces as planes (tags 1..6 as generate_box), the sphere (tag 7) with
// its normal out of the domain.
AnalyticGeometry sphere_in_box_model(const SphereCaseOptions& options = {});

}  // namespace lamina::geom
