// OpenCASCADE backend: STEP (.stp, .step), IGES (.igs, .iges) and BREP
// (.brep, .brp) models, chosen by extension (case-insensitive).
//
// Numbering: faces are surfaces 1..num_faces() and edges are curves
// 1..num_edges(), in the order TopExp::MapShapes(shape, FACE / EDGE) meets
// them (TopExp_Explorer order, duplicates removed). For a model gmsh imports
// through OpenCASCADE (one solid), gmsh's surface entity tags are the same
// numbers, so a gmsh mesh of the model maps by identity (see mapping.hpp).
//
// Surface projection: an initial uv, then Newton (ShapeAnalysis_Surface::
// NextValueOfUV). With a guess that is an earlier answer of this object (same
// coordinates: e.g. the vertex's current, projected position), the initial uv
// is that answer's uv (kept in a per-face cache), accepted when the result is
// no farther than the guess; otherwise it is the uv interpolated on the
// closest triangle of a coarse triangulation of the face (BRepMesh, built
// once), so no guess is needed for a global answer. Trimming is respected: a
// result outside the face (BRepTopAdaptor_FClass2d) falls back to the closest
// point on the face's boundary edges (the point on the edge's pcurve, so on
// the surface even when the 3D curve is off by the edge tolerance), and
// BRepExtrema_DistShapeShape as a last resort. Normals are the surface
// normal, flipped on REVERSED faces (outward of the solid for a closed,
// well-oriented model). Curve tangents follow the edge orientation; with a
// guess, curve projection starts from the edge's last parameter.
//
// Not thread-safe: projections update per-face caches. Use one OccGeometry
// per thread.
#pragma once

#include <memory>
#include <string>

#include "geometry/geometry.hpp"

namespace lamina::geom {

struct OccOptions {
  // Seeding triangulation (BRepMesh): linear deflection relative to each
  // edge's size, and angular deflection (radians). Finer: better seeds (fewer
  // Newton steps, fewer boundary fallbacks), slower load.
  double seed_deflection = 0.01;
  double seed_angle = 0.3;
};

class OccGeometry : public Geometry {
 public:
  // Reads the model; throws Error naming the file when it is missing,
  // unreadable, of unknown extension or has no faces.
  explicit OccGeometry(const std::string& path, const OccOptions& options = {});
  ~OccGeometry() override;
  OccGeometry(const OccGeometry&) = delete;
  OccGeometry& operator=(const OccGeometry&) = delete;

  const std::string& path() const;
  // Writes the model as BREP, STEP or IGES (by extension, as for reading)
  // through a temporary file renamed into place; Error naming the file on
  // failure.
  void write(const std::string& path) const;
  Index num_faces() const;
  Index num_edges() const;
  // Diagonal of the model's bounding box.
  double size() const;

  bool has_surface(Index tag) const override;
  bool has_curve(Index tag) const override;
  std::vector<Index> surfaces() const override;
  std::vector<Index> curves() const override;
  Projection project_surface(Index tag, const Vec3& p, const Vec3* guess = nullptr) const override;
  Projection project_curve(Index tag, const Vec3& p, const Vec3* guess = nullptr) const override;
  // Precision::Confusion() (1e-7), OpenCASCADE's own tolerance.
  double tolerance() const override;

  // The face's (u, v) at the last projection onto it (for diagnostics).
  bool last_uv(Index face, double uv[2]) const;
  // Reference distance from p to face `face` by BRepExtrema_DistShapeShape
  // (slow, for checks); -1 when the face does not exist or it fails.
  double reference_distance(Index face, const Vec3& p) const;
  double reference_curve_distance(Index edge, const Vec3& p) const;
  // The edge's tolerance in the model (BRep_Tool::Tolerance): how far its 3D
  // curve may lie from its faces; -1 when the edge does not exist.
  double curve_tolerance(Index edge) const;
  // The largest curve_tolerance of the face's boundary edges (near its
  // boundary, reference distances are only this accurate); -1 if no face.
  double boundary_tolerance(Index face) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lamina::geom
