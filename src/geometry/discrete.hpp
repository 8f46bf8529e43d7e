// Discrete geometry backend: the initial surface mesh itself, piecewise
// linear, so a user with only a mesh can reproject onto it.
//
// Surfaces: per surface tag (tri2tag), the tag's boundary triangles in an
// AABB tree; closest points are exact point-triangle closest points.
// Curves: the mesh's feature edges (edge2verts / edge2tag), plus ridges found
// automatically: edges shared by triangles of two different surface tags A <
// B. The ridge of a pair (A, B) is one curve. When every edge of a ridge is
// already a feature edge of one single curve tag, the ridge is that curve;
// otherwise it gets a fresh tag: max(existing curve tags, 0) + 1, + 2, ... in
// increasing (A, B) order. ridge_curve(A, B) reports the tag.
// Copies what it needs: the mesh may change afterwards. Queries are const and
// thread-safe.
#pragma once

#include <map>
#include <utility>
#include <vector>

#include "geometry/bvh.hpp"
#include "geometry/geometry.hpp"

namespace lamina::geom {

enum class NormalMode {
  Facet,   // the normal of the closest triangle (outward as the mesh orients it)
  Smooth,  // barycentric blend of area-weighted vertex normals of the tag
};

struct DiscreteOptions {
  NormalMode normals = NormalMode::Facet;
  bool detect_ridges = true;
};

class DiscreteGeometry : public Geometry {
 public:
  explicit DiscreteGeometry(const Mesh& m, const DiscreteOptions& options = {});

  bool has_surface(Index tag) const override;
  bool has_curve(Index tag) const override;
  std::vector<Index> surfaces() const override;
  std::vector<Index> curves() const override;
  // `guess` (a point on the surface) bounds the search by |p - guess|; a
  // wrong guess only costs time.
  Projection project_surface(Index tag, const Vec3& p, const Vec3* guess = nullptr) const override;
  Projection project_curve(Index tag, const Vec3& p, const Vec3* guess = nullptr) const override;
  double tolerance() const override { return tolerance_; }

  // The curve tag of the ridge between surface tags a and b (either order),
  // or kInvalid.
  Index ridge_curve(Index a, Index b) const;
  const std::map<std::pair<Index, Index>, Index>& ridges() const { return ridges_; }
  // The mesh triangle the last-found closest point lies on is not kept; this
  // returns it for one query (kInvalid when the tag is unknown).
  Index closest_triangle(Index tag, const Vec3& p) const;
  Index num_triangles(Index tag) const;

 private:
  struct Surface {
    Bvh bvh;
    std::vector<double> slot2coords;  // stride 9: the triangle's corners, leaf order
    std::vector<Index> slot2tri;      // mesh triangle index
    std::vector<Vec3> slot2normal;    // unit facet normal
    std::vector<Index> slot2verts;    // stride 3: indices into vert2normal (Smooth)
    std::vector<Vec3> vert2normal;    // area-weighted vertex normals of this tag
  };
  struct Curve {
    Bvh bvh;
    std::vector<double> slot2coords;  // stride 6: segment ends, leaf order
  };
  struct Hit {
    Index slot = kInvalid;
    Vec3 point{0, 0, 0};
    double bary[3] = {0, 0, 0};
    double d2 = 0;
  };
  Hit closest_in_surface(const Surface& s, const Vec3& p, const Vec3* guess) const;
  void build_surfaces(const Mesh& m);
  void build_curves(const Mesh& m, bool detect_ridges);
  static void build_curve(Curve& c, const std::vector<Vec3>& ends);

  DiscreteOptions options_;
  std::map<Index, Surface> surfaces_;
  std::map<Index, Curve> curves_;
  std::map<std::pair<Index, Index>, Index> ridges_;
  double tolerance_ = 1e-12;
};

}  // namespace lamina::geom
