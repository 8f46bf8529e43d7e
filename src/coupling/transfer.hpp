// Field transfer between meshes: vertex fields of a source mesh evaluated at
// the vertices of a target mesh (after adaptation or layer regeneration the
// solver's state moves to the new mesh).
//
// Each target vertex is located in the source by an exact orientation walk,
// in Morton order so that each walk starts next to the last one's tet, and
// interpolated with the tet's barycentric weights. A vertex the walk cannot
// reach (outside the source, as a point reprojected onto the convex side of
// a curved wall, or behind a non-convex part of it) starts a second walk
// from the source's closest boundary triangle; if it is outside, it gets the
// value at that closest boundary point. Metrics (6 components, medit order)
// are interpolated log-Euclidean, everything else linearly.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "adapt/metric.hpp"
#include "mesh/mesh.hpp"

namespace lamina::coupling {

struct TransferReport {
  Index inside = 0;        // target vertices located in a source tet
  Index outside = 0;       // target vertices given the closest boundary point's value
  double max_outside = 0;  // the largest distance of those to the source
  double seconds = 0;
  std::string summary() const;
};

enum class FieldKind { Values, Metric };

// Where each live target vertex lies in the source: 4 source vertices and
// their weights per target vertex slot (a boundary triangle's 3 and
// kInvalid, weight 0, outside the source; all kInvalid at dead slots).
// Locate once, transfer any number of fields. Throws Error for a source
// with no live tet.
struct TransferMap {
  std::vector<Index> vert2source;   // stride 4
  std::vector<double> vert2weight;  // stride 4
  TransferReport report;
};
TransferMap map_vertices(const Mesh& source, const Mesh& target);

// A field of the source (source_verts vertex slots) through the map.
// Throws Error for a size mismatch or components < 1 (6 for a metric).
std::vector<double> apply_transfer(const TransferMap& map, const std::vector<double>& values, int components,
                                   Index source_verts, FieldKind kind = FieldKind::Values);

// Both in one call. `values` has `components` entries per source vertex
// slot; the result has as many per target vertex slot (dead target slots
// get zeros).
std::vector<double> transfer_field(const Mesh& source, const std::vector<double>& values, int components,
                                   const Mesh& target, FieldKind kind = FieldKind::Values,
                                   TransferReport* report = nullptr);

// A metric field on a background mesh (one SPD metric per vertex slot) as
// a function of the position, located as above: log-Euclidean interpolation
// in the tet holding the point, the closest boundary point's metric outside
// it. For an operator that asks for the metric wherever it puts a vertex
// (MetricAdaptOptions::metric_function; coupling::adapt_distributed, where
// each rank holds the whole background). Each call walks from the last
// tet found: not for concurrent calls. Throws Error for a mesh with no tet
// or a bad field (naming the vertex).
std::function<Metric(const Vec3&)> background_metric(Mesh background, std::vector<double> vert2metric);

}  // namespace lamina::coupling
