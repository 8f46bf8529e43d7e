// Mapping mesh surface tags to CAD faces, and a Geometry adapter that lets
// operators use mesh tags on a CAD model.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "geometry/geometry.hpp"

namespace lamina::geom {

enum class MapMode {
  GmshEntityTags,  // mesh tag k is CAD face k (gmsh meshed the same model); verified by distance
  NearestFace,     // each tag goes to the face nearest (mean distance) to its triangle centroids
};

struct MapOptions {
  // A tag is "on" its face when all its vertices are within this distance,
  // relative to the mesh's bounding-box diagonal. (The face is chosen by
  // triangle centroids, which lie off curved faces by the chordal error; the
  // vertices of a mesh of the model lie on it up to the model's tolerances.)
  double tolerance = 1e-6;
  // NearestFace: ambiguous when the runner-up's mean is within this factor of
  // the best (e.g. a tag straddling two faces).
  double ambiguity_ratio = 2.0;
  // NearestFace chooses on at most this many centroids per tag (evenly
  // sampled); the reported mean / max use all of them.
  Index max_samples = 200;
};

struct TagMapEntry {
  Index tag = kInvalid;
  Index face = kInvalid;   // kInvalid: no face within tolerance
  Index triangles = 0;
  double mean = 0, max = 0;  // centroid distances to the chosen face
  double vertex_max = 0;     // largest vertex distance to the chosen face
  double tolerance = 0;      // absolute, model units
  Index runner_up = kInvalid;
  double runner_up_mean = 0;
  bool ambiguous = false;
  bool within_tolerance = false;
};

struct TagMapping {
  MapMode mode = MapMode::NearestFace;
  std::vector<TagMapEntry> entries;  // by increasing tag
  std::map<Index, Index> tag2face;   // tags with a face within tolerance
  bool complete() const;             // every tag mapped, none ambiguous
  std::string report() const;        // one line per tag
};

TagMapping map_tags_to_faces(const Mesh& m, const Geometry& cad, MapMode mode, const MapOptions& options = {});

// Forwards mesh surface tags to CAD faces through a mapping. Curves: mesh
// curve tag c forwards to CAD curve curve_map[c]; by default (empty map) the
// identity on the CAD's curves in GmshEntityTags mode, none otherwise.
class MappedGeometry : public Geometry {
 public:
  MappedGeometry(const Geometry& cad, TagMapping mapping, std::map<Index, Index> curve_map = {});
  const TagMapping& mapping() const { return mapping_; }

  bool has_surface(Index tag) const override;
  bool has_curve(Index tag) const override;
  std::vector<Index> surfaces() const override;
  std::vector<Index> curves() const override;
  Projection project_surface(Index tag, const Vec3& p, const Vec3* guess = nullptr) const override;
  Projection project_curve(Index tag, const Vec3& p, const Vec3* guess = nullptr) const override;
  double tolerance() const override { return cad_.tolerance(); }

 private:
  const Geometry& cad_;  // must outlive this adapter
  TagMapping mapping_;
  std::map<Index, Index> curve_map_;
};

}  // namespace lamina::geom
