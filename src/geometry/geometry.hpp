// The geometry interface the operators project onto.
//
// A model has surfaces keyed by the mesh's surface tags (tri2tag) and curves
// keyed by curve tags (edge2tag, or ridge ids assigned by a backend). For a
// point it returns the closest point on the entity, the unit normal there
// (surfaces) or unit tangent (curves), and the distance.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mesh/mesh.hpp"

namespace lamina::geom {

struct Projection {
  bool ok = false;       // false: no such entity, or the projection failed
  Vec3 point{0, 0, 0};   // closest point found
  Vec3 direction{0, 0, 0};  // unit surface normal, or unit curve tangent
  double distance = 0;   // |p - point|
};

class Geometry {
 public:
  virtual ~Geometry() = default;
  virtual bool has_surface(Index tag) const = 0;
  virtual bool has_curve(Index tag) const { return false; }
  virtual std::vector<Index> surfaces() const = 0;
  virtual std::vector<Index> curves() const { return {}; }
  // Closest point on surface `tag`. `guess` (may be null) is a nearby point
  // already on the surface, e.g. the previous projection, for speed.
  virtual Projection project_surface(Index tag, const Vec3& p, const Vec3* guess = nullptr) const = 0;
  virtual Projection project_curve(Index tag, const Vec3& p, const Vec3* guess = nullptr) const {
    return {};
  }
  // Distances below this are "on the model" (model units).
  virtual double tolerance() const { return 1e-12; }
};

// Largest and mean distance of the mesh's boundary vertices to the surfaces
// of their triangles' tags (a vertex on several tags: the largest).
struct DistanceReport {
  double max = 0, mean = 0;
  Index worst_vertex = kInvalid;
  Index vertices = 0;              // boundary vertices with at least one projection
  Index unprojected = 0;           // boundary vertices none of whose tags projected
  std::map<Index, double> max_by_tag;
};
DistanceReport distance_report(const Mesh& m, const Geometry& g);

}  // namespace lamina::geom
