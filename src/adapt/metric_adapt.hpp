// Metric-based mesh adaptation with the local operators: the mesh is made
// unit in a metric field (every edge of metric length near 1, every tet near
// regular in the metric), volume and surface alike.
//
// One pass:
//  1. split: edges longer than split_length, longest first, get a vertex at
//     their midpoint by Reinserter::insert_seeded with the edge's shell as
//     the cavity (boundary triangles on the edge are re-fanned, feature
//     edges are split too); with a geometry, a new boundary point then moves
//     onto its surface or ridge curve by Reinserter::move (Algorithm 1);
//  2. collapse: edges shorter than collapse_length, shortest first, lose one
//     end (collapse_vertex) when no edge of the new ball gets longer than
//     split_length and its worst metric quality stays above
//     min(collapse_quality, the ball's worst before);
//  3. swap: tets below swap_quality in the metric get edge removals and face
//     swaps that raise the worst metric quality (swap.hpp, TetMeasure);
//  4. smooth: interior vertices move towards the mean of their neighbours
//     when every tet of the ball stays positive and its worst metric quality
//     rises.
// The metric of a new vertex is the analytic metric there when one is
// given, else log-Euclidean interpolation along its edge. Passes stop when a
// pass splits and collapses fewer than settle_fraction of the vertices, or
// changes neither their number (by that much) nor the measures (edges in
// range by 0.1 %, the worst quality), or at max_passes.
//
// Every operator leaves a valid mesh or declines with the mesh untouched;
// boundary tags, feature edges and corner and ridge vertices are kept.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "adapt/metric.hpp"
#include "geometry/geometry.hpp"
#include "mesh/mesh.hpp"
#include "operators/frozen.hpp"
#include "operators/reinsert.hpp"
#include "operators/status.hpp"

namespace lamina {

// The UGAWG benchmark's measures of a mesh in its metric.
struct MetricMeasures {
  Index verts = 0, tets = 0, edges = 0;
  double in_range = 0;          // fraction of edges of metric length in [1/sqrt(2), sqrt(2)]
  double min_length = 0, max_length = 0, mean_length = 0;
  double min_quality = 0, mean_quality = 0;  // metric mean ratio
  Index below_02 = 0;           // tets of metric mean ratio below 0.2
  std::vector<std::int64_t> length_histogram;   // log2 of the length, bins [-4, 4) of width 0.5
  std::vector<std::int64_t> quality_histogram;  // 10 bins over [0, 1]
};
MetricMeasures measure_in_metric(const Mesh& m, const std::vector<double>& vert2metric);

// The unit tets (metric_tet_count) a metric must ask for before the first
// stage (MetricAdaptOptions::stage_scale) is used.
inline constexpr double kStageMinCells = 30000;

struct MetricAdaptOptions {
  int max_passes = 12;
  double split_length = 1.4142135623730951;     // sqrt(2)
  double collapse_length = 0.7071067811865476;  // 1 / sqrt(2)
  double collapse_quality = 0.2;
  double swap_quality = 0.4;
  int smooth_sweeps = 2;
  // Smoothing moves boundary vertices too: a surface vertex within its
  // plane, where every boundary triangle through it lies in one plane of one
  // surface; a ridge vertex along its ridge, where its two ridge edges run
  // on one straight line. Corner and curved-surface or curved-ridge vertices
  // stay. The worst tets of an adaptation touch the boundary.
  bool smooth_surface = true;
  double settle_fraction = 0.002;  // a pass changing fewer vertices than this fraction ends the loop
  double collapse_turn_deg = 20;   // a boundary triangle a collapse moves may turn this much
  ReinsertOptions reinsert;
  // New boundary vertices are projected onto it (may be null: midpoints).
  const geom::Geometry* geometry = nullptr;
  // The metric at a point (e.g. AnalyticMetricSpec::at): evaluated at every
  // vertex at the start and wherever a vertex is made or moved. Empty:
  // interpolated.
  std::function<Metric(const Vec3&)> metric_function;
  // Called after each pass (progress on long runs); may be empty.
  std::function<void(int pass, const MetricMeasures&)> on_pass;
  // Tets no operator may take (a partition interface): an edge with a
  // frozen tet in its shell is neither split nor collapsed, swaps and moves
  // keep off them. May be null.
  const FrozenSet* frozen = nullptr;
  // Above 1, with frozen tets: the passes adapt to the metric graded away
  // from the frozen tets' sizes by this ratio per element (gradation.hpp),
  // so that no needles form along frozen edges much longer than the metric
  // asks; a later round, with the interface moved, refines further. The
  // measures of each pass are in the graded metric, the report's before and
  // after and the returned field in the true one. 0: off.
  double frozen_gradation = 0;
  // A first stage towards the metric this many times coarser (its unit
  // edges stage_scale times as long) when the metric asks for more than
  // stage_scale^3 times the mesh's tets, and more than kStageMinCells: the
  // mesh takes the metric's shape at 1/stage_scale^3 of its size, then
  // refines to it. Going straight from a coarse mesh to a fine anisotropic
  // metric churns: on the UGAWG cases at h0 = 0.001 the stage cuts the time
  // 2.5-3.4x and the tets below 0.2 from 17-48 to 0-7 (benchmarks/README.md).
  // Below kStageMinCells the adaptation takes about a second or less, and
  // the stage lost 2 points in range (UGAWG linear, h0 = 0.04) or doubled
  // the time for 1 point (h0 = 0.01). 1: off. Not with
  // frozen tets (the distributed rounds have a coarse first round instead).
  double stage_scale = 3;
  // Compact the mesh (and the field) at the end; off where vertex ids must
  // stay (a partition interior, whose vertices have global numbers).
  bool compact = true;
};

struct MetricAdaptPass {
  Index splits = 0, collapses = 0, swaps = 0, moves = 0;
  StatusCounts split_status, collapse_status;  // every call, applied or declined
  // Moves of new boundary points from the midpoint onto the model (a
  // declined one leaves the point at the midpoint).
  StatusCounts projection_status;
  double seconds = 0;  // the whole pass, its measures included
  double split_seconds = 0, collapse_seconds = 0, swap_seconds = 0, smooth_seconds = 0;
  MetricMeasures after;
};

struct MetricAdaptReport {
  MetricMeasures before, after;
  // Edges of length out of [collapse_length / 2, 2 split_length] at the
  // end that the frozen tets kept from a split (a frozen tet in the shell)
  // or a collapse (both ends on frozen tets): work a later round can do.
  Index left = 0;
  Index graded = 0;  // vertices whose metric the frozen gradation scaled
  // The first stage's scale (1: none) and its passes, the first of
  // `passes`, measured in the scaled metric.
  double stage_scale = 1;
  int stage_passes = 0;
  std::vector<MetricAdaptPass> passes;
  double seconds = 0;
  std::string summary() const;  // a few lines for the CLI
};

// The report as JSON: the measures before and after (histograms included)
// and each pass's counts.
void write_metric_adapt_json(const MetricAdaptReport& report, std::ostream& os);

// Adapts m to vert2metric (one metric per vertex, checked: Error naming
// `source` and the vertex otherwise). Both grow together; on return the
// mesh is compacted (unless options.compact is off) and vert2metric matches it. Throws Error for options
// out of range (a split length below twice the collapse length would make
// the two undo each other).
MetricAdaptReport adapt_to_metric(Mesh& m, std::vector<double>& vert2metric, const MetricAdaptOptions& options = {},
                                  const std::string& source = "metric");

}  // namespace lamina
