// Internals of OccGeometry (OpenCASCADE types; include only from occ*.cpp).
#pragma once

#include <BRepTopAdaptor_FClass2d.hxx>
#include <Geom_Curve.hxx>
#include <Geom_Surface.hxx>
#include <ShapeAnalysis_Surface.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Pnt2d.hxx>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "geometry/bvh.hpp"
#include "geometry/occ.hpp"

namespace lamina::geom {

struct OccEdge {
  TopoDS_Edge edge;
  Handle(Geom_Curve) curve;  // null for degenerated edges
  double first = 0, last = 0;
  bool reversed = false;
  mutable double last_param = 0;
  mutable bool has_last = false;
};

struct OccFaceEdge {
  Index edge = kInvalid;  // index into Impl::edges
  TopoDS_Edge oriented;   // the edge as it appears in the face (for its pcurve)
};

// A projection result's exact coordinates, as a key to its uv.
struct UvKey {
  std::uint64_t bits[3];
  bool operator==(const UvKey& o) const { return std::memcmp(bits, o.bits, sizeof bits) == 0; }
};
inline UvKey uv_key(const Vec3& p) {
  UvKey k;
  std::memcpy(k.bits, p.data(), sizeof k.bits);
  return k;
}
struct UvKeyHash {
  std::size_t operator()(const UvKey& k) const {
    std::uint64_t h = k.bits[0] * 0x9E3779B97F4A7C15ull;
    h ^= k.bits[1] + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
    h ^= k.bits[2] + 0x85EBCA77C2B2AE63ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

struct OccFace {
  TopoDS_Face face;
  bool reversed = false;
  Handle(Geom_Surface) surface;
  Handle(ShapeAnalysis_Surface) analysis;
  std::unique_ptr<BRepTopAdaptor_FClass2d> classifier;
  double umin = 0, umax = 0, vmin = 0, vmax = 0;
  std::vector<OccFaceEdge> edges;
  // Seeding triangulation (leaf order): corners (stride 9) and their uv (stride 6).
  Bvh bvh;
  std::vector<double> slot2coords, slot2uv;
  // 1 when no corner of the triangle is on the triangulation's boundary: a uv
  // inside such a triangle is inside the face (no classifier call needed).
  std::vector<char> slot2interior;
  mutable gp_Pnt2d last;
  mutable bool has_last = false;
  // uv of recent results (by exact coordinates), so that a guess that is an
  // earlier answer starts Newton from its own uv. Cleared past kMaxCache.
  static constexpr std::size_t kMaxCache = std::size_t(1) << 20;
  mutable std::unordered_map<UvKey, gp_Pnt2d, UvKeyHash> uv_cache;
};

struct OccGeometry::Impl {
  std::string path;
  TopoDS_Shape shape;
  double size = 0;
  std::vector<OccFace> faces;
  std::vector<OccEdge> edges;

  Projection project_face(const OccFace& f, const Vec3& p, const Vec3* guess) const;
  Projection project_edge(const OccEdge& e, const Vec3& p, const Vec3* guess) const;
  // Newton precision (model units).
  double precision() const { return 1e-12 * std::max(size, 1.0); }

 private:
  // Returns the seeding slot (kInvalid if the face has no triangulation).
  Index seed_uv(const OccFace& f, const Vec3& p, gp_Pnt2d& uv) const;
  static bool inside_interior_slot(const OccFace& f, Index slot, const gp_Pnt2d& uv);
  bool project_boundary(const OccFace& f, const Vec3& p, gp_Pnt2d& uv, Vec3& q) const;
  Projection finish(const OccFace& f, const Vec3& p, const gp_Pnt2d& uv, const Vec3& q) const;
};

void init_edge(OccEdge& e, const TopoDS_Edge& edge);
void init_face(OccFace& f, const TopoDS_Face& face, const TopTools_IndexedMapOfShape& edge_map);

}  // namespace lamina::geom
