// One call for applications: build the layers, measure them, hand back a
// compact mesh (hybrid or simplicial) and each tet's layer index.
#pragma once

#include <vector>

#include "layers/layers.hpp"
#include "layers/report.hpp"

namespace lamina {

struct LayerRun {
  LayerReport report;
  std::vector<int> tet2layer;  // per tet of the compacted mesh: layer index (0-based) or -1
};

// Runs all layers on m (progress through lamina::log at Info), records
// prisms, pyramids and hexahedra as hybrid elements when `hybrid` (what
// they are in report.hybrid), and compacts m
// (removed vertices and tet slots go).
LayerRun build_layers(Mesh& m, const LayerOptions& options, bool hybrid);

// A per-tet-slot layer index (-1: none) carried through Mesh::compact:
// old2new is what compact returned, num_slots the tet slots after it.
std::vector<int> compacted_layers(const std::vector<int>& slot2layer, const std::vector<Index>& old2new,
                                  Index num_slots);

// Per volume cell as io::volume_cells(m) orders them: the layer index, -1
// for cells outside the layers.
std::vector<double> layer_cell_data(const Mesh& m, const std::vector<int>& tet2layer);

}  // namespace lamina
