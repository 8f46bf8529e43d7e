#include "layers/run.hpp"

#include <algorithm>

#include "io/vtu.hpp"

namespace lamina {

LayerRun build_layers(Mesh& m, const LayerOptions& options, bool hybrid) {
  LayerBuilder b(m, options);
  b.run();
  LayerRun run;
  run.report = make_layer_report(m, b, options);
  if (hybrid) {
    b.record_hybrids();
    run.report.hybrid = hybrid_output(m, b);
  }
  std::vector<int> slot2layer(m.num_tet_slots(), -1);
  for (const LayerElement& e : b.elements()) {
    for (Index t : e.tets)
      if (t != kInvalid) slot2layer[t] = e.layer;
    for (Index t : e.gap_tets) slot2layer[t] = e.layer;
  }
  const std::vector<Index> old2new = m.compact();
  run.tet2layer = compacted_layers(slot2layer, old2new, m.num_tet_slots());
  return run;
}

std::vector<int> compacted_layers(const std::vector<int>& slot2layer, const std::vector<Index>& old2new,
                                  Index num_slots) {
  std::vector<int> out(num_slots, -1);
  const Index n = std::min(static_cast<Index>(old2new.size()), static_cast<Index>(slot2layer.size()));
  for (Index t = 0; t < n; ++t)
    if (old2new[t] != kInvalid) out[old2new[t]] = slot2layer[t];
  return out;
}

std::vector<double> layer_cell_data(const Mesh& m, const std::vector<int>& tet2layer) {
  std::vector<double> out;
  for (const io::VolumeCell& c : io::volume_cells(m)) {
    const Index t = c.is_tet ? c.id : m.hybrids[c.id].parts[0];
    out.push_back(t >= 0 && t < static_cast<Index>(tet2layer.size()) ? tet2layer[t] : -1);
  }
  return out;
}

}  // namespace lamina
