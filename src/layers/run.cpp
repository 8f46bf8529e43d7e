#include "layers/run.hpp"

#include "base/log.hpp"
#include "io/vtu.hpp"
#include "mesh/hybrid.hpp"

namespace lamina {

LayerRun build_layers(Mesh& m, const LayerOptions& options, bool hybrid) {
  LayerBuilder b(m, options);
  b.run();
  // Prisms and pyramids the input had where the layers' cavities went are
  // plain tets now: their records go before the mesh is checked.
  const Index stale = drop_broken_hybrids(m);
  if (stale > 0) log::info("hybrid elements of the input re-meshed by the layers (now tets): ", stale);
  LayerRun run;
  run.report = make_layer_report(m, b, options);
  if (hybrid) b.record_hybrids();
  std::vector<int> slot2layer(m.num_tet_slots(), -1);
  for (const LayerElement& e : b.elements()) {
    for (Index t : e.tets)
      if (t != kInvalid) slot2layer[t] = e.layer;
    for (Index t : e.gap_tets) slot2layer[t] = e.layer;
  }
  const std::vector<Index> old2new = m.compact();
  run.tet2layer.assign(m.num_tet_slots(), -1);
  for (Index t = 0; t < static_cast<Index>(old2new.size()); ++t)
    if (old2new[t] != kInvalid) run.tet2layer[old2new[t]] = slot2layer[t];
  return run;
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
