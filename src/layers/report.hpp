// What a layer run achieved, measured on the mesh (issue: the layer report).
#pragma once

#include <map>
#include <ostream>
#include <vector>

#include "layers/layers.hpp"

namespace lamina {

struct Distribution {
  std::int64_t count = 0;
  double min = 0, mean = 0, max = 0;
  std::vector<double> quantiles;  // 0, 5, 25, 50, 75, 95, 100 %
  static Distribution of(std::vector<double> values);
};

struct TagCoverage {
  Index faces = 0;
  double full_fraction = 0;   // faces with all N layers as prisms
  double mean_layers = 0;     // mean number of prism layers per face
};

// What the hybrid output holds (build_layers with hybrid output only).
struct HybridOutput {
  bool written = false;
  Index prisms = 0, pyramids = 0, hexes = 0;  // records, the input's included
  // Complete layer elements (not on merged columns) written as their tets:
  // a neighbour's cut or an inverted corner does not let them be whole.
  Index elements_as_tets = 0;
  Distribution prism_jacobian, pyramid_jacobian, hex_jacobian;  // hybrid_scaled_jacobian
};

struct LayerReport {
  int layers_requested = 0;
  double first_height = 0;
  std::vector<LayerStats> per_layer;
  std::map<Index, TagCoverage> coverage;  // by wall tag
  Distribution first_height_ratio;        // reached / requested, columns with >= 1 layer
  Distribution first_height_ratio_ridges; // the same at ridge columns (feature angle > 30 deg)
  Distribution min_dihedral_deg;          // tets of K
  Distribution aspect_ratio;              // tets of K
  Distribution column_skew_deg;           // angle of lateral edges to the base normal (prisms)
  // Per lateral edge (skew.hpp): the least skew its prisms' bases allow
  // one direction (the geometry's share), and its skew above that (the
  // algorithm's share).
  Distribution column_skew_least_deg;
  Distribution column_skew_excess_deg;
  // The same against the least skew the wall geometry leaves its vertex
  // once multi-normals split it into sectors (wall_skew_bounds): what
  // split columns reach there, whatever the mode.
  Distribution column_skew_wall_bound_deg;
  Distribution column_skew_above_wall_bound_deg;
  Distribution volume_min_dihedral_deg;   // tets outside K (the volume mesh around the layers)
  Distribution volume_mean_ratio;         // the same, mean ratio
  ImproveStats volume_improvement;        // what LayerBuilder::improve_volume did
  std::map<std::string, Index> column_stops;  // reason -> columns
  // touches-non-sliding-surface stops by the surface tag in the way
  // (kInvalid: three or more sliding planes at the column) -> columns.
  std::map<Index, Index> non_sliding_tags;
  // Columns fitted into a gap to a facing wall (gaps.cpp): how many, their
  // lowest growth and their lowest fitted thickness over the requested one.
  Index gap_columns = 0;
  double gap_min_growth = 0, gap_min_thickness_ratio = 0;
  // Columns: all, those multi-normals added (split vertices' further
  // sectors and fans), the fan columns and the wall vertices they are at.
  Index columns = 0, split_columns = 0, fan_columns = 0, fan_vertices = 0;
  bool valid = false;
  std::size_t problems = 0;
  double seconds = 0;
  HybridOutput hybrid;
};

LayerReport make_layer_report(const Mesh& m, const LayerBuilder& b, const LayerOptions& o);
// What record_hybrids left in m: the records by type with their scaled
// Jacobians, and the complete layer elements that went out as tets.
HybridOutput hybrid_output(const Mesh& m, const LayerBuilder& b);
void write_layer_report_json(const LayerReport& r, std::ostream& os);

}  // namespace lamina
