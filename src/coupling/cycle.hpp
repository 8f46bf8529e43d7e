// One adaptation cycle between solver iterations (DESIGN.md: solve -> metric
// -> surface adaptation + reprojection -> layers -> transfer), on one mesh:
//  1. the metric: the multiscale metric of the sensor field's Hessians
//     (adapt/hessian.hpp), computed on the mesh as the solver left it;
//  2. the old boundary layers come off (layers/remove.hpp), found from the
//     layer index;
//  3. the mesh is adapted to the metric (adapt/metric_adapt.hpp), new
//     boundary points onto the model;
//  4. every boundary vertex goes onto the model (adapt/reproject.hpp): the
//     old ones too, through whatever is in the way;
//  5. the layers are built again on the walls (layers/run.hpp);
//  6. the solver's fields move from the old mesh to the new one
//     (coupling/transfer.hpp).
// The mesh is valid after every step (each operator applies a valid change
// or declines); the state is replaced only when every step succeeded.
#pragma once

#include <string>
#include <vector>

#include "adapt/hessian.hpp"
#include "adapt/metric_adapt.hpp"
#include "adapt/reproject.hpp"
#include "coupling/transfer.hpp"
#include "geometry/geometry.hpp"
#include "layers/layers.hpp"
#include "layers/remove.hpp"
#include "layers/report.hpp"

namespace lamina::coupling {

// What the solver and the mesher share between cycles.
struct CycleState {
  Mesh mesh;
  std::vector<int> tet2layer;               // per tet slot, -1 outside the layers (empty: no layers)
  std::vector<std::vector<double>> fields;  // vertex fields of the solver
  std::vector<int> components;              // per field: values per vertex
};

struct CycleOptions {
  MultiscaleOptions metric;
  MetricAdaptOptions adapt;  // its geometry and metric_function are set by the cycle
  bool reproject = true;
  ReprojectOptions reproject_options;
  LayerOptions layers;       // layers.layers == 0: no layers are built
  const geom::Geometry* geometry = nullptr;  // the model (may be null: no projection)
};

struct CycleReport {
  double metric_complexity = 0;  // of the metric, on the old mesh
  LayerRemoval removal;
  MetricAdaptReport adapt;
  ReprojectReport reproject;
  LayerReport layers;
  TransferReport transfer;  // the new vertices located in the old mesh (once for all fields)
  double seconds = 0;
  std::string summary() const;
};

// Runs one cycle on `state` with `sensor` (a scalar vertex field of
// state.mesh, e.g. the Mach number) driving the metric. Throws Error for bad
// input (sizes, non-finite values, options), with state left as it was.
CycleReport run_cycle(CycleState& state, const std::vector<double>& sensor, const CycleOptions& options);

}  // namespace lamina::coupling
