#include "layers/run.hpp"

#include <algorithm>

#include "io/vtu.hpp"
#include "mesh/hybrid.hpp"

namespace lamina {

LayerRun build_layers(Mesh& m, const LayerOptions& options, bool hybrid) {
  LayerBuilder b(m, options);
  b.run();
  LayerRun run;
  run.report = make_layer_report(m, b, options);
  if (hybrid) {
    b.record_hybrids();
    HybridOutput& h = run.report.hybrid;
    h.written = true;
    const std::vector<Index> covered = tet2hybrid(m);
    for (const LayerElement& e : b.elements())
      if (!e.is_tet && e.complete && !e.merged && (e.tets[0] == kInvalid || covered[e.tets[0]] == kInvalid))
        ++h.elements_as_tets;
    h.prism_jacobian = Distribution::of(hybrid_scaled_jacobians(m, HybridType::Prism));
    h.pyramid_jacobian = Distribution::of(hybrid_scaled_jacobians(m, HybridType::Pyramid));
    h.hex_jacobian = Distribution::of(hybrid_scaled_jacobians(m, HybridType::Hex));
    h.prisms = h.prism_jacobian.count;
    h.pyramids = h.pyramid_jacobian.count;
    h.hexes = h.hex_jacobian.count;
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
