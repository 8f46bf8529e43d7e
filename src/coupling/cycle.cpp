#include "coupling/cycle.hpp"

#include <chrono>
#include <sstream>

#include "base/error.hpp"
#include "base/log.hpp"
#include "layers/run.hpp"

namespace lamina::coupling {
namespace {

void check_state(const CycleState& s, const std::vector<double>& sensor) {
  if (sensor.size() != static_cast<std::size_t>(s.mesh.num_verts()))
    throw_error("cycle: the sensor has ", sensor.size(), " values for ", s.mesh.num_verts(), " vertices");
  if (s.fields.size() != s.components.size())
    throw_error("cycle: ", s.fields.size(), " fields but ", s.components.size(), " component counts");
  for (std::size_t k = 0; k < s.fields.size(); ++k)
    if (s.components[k] < 1 || s.fields[k].size() != static_cast<std::size_t>(s.mesh.num_verts()) * s.components[k])
      throw_error("cycle: field ", k, " has ", s.fields[k].size(), " values, not ", s.components[k], " per vertex");
  if (!s.tet2layer.empty() && s.tet2layer.size() != static_cast<std::size_t>(s.mesh.num_tet_slots()))
    throw_error("cycle: the layer index has ", s.tet2layer.size(), " entries for ", s.mesh.num_tet_slots(), " tets");
}

}  // namespace

CycleReport run_cycle(CycleState& state, const std::vector<double>& sensor, const CycleOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  check_state(state, sensor);
  CycleReport r;
  Mesh m = state.mesh;  // state stays as it is until every step has succeeded
  // 1. The metric, on the mesh the solver used.
  std::vector<double> metric = multiscale_metric(m, recover_hessians(m, sensor), options.metric);
  r.metric_complexity = metric_complexity(m, metric);
  log::info("cycle: metric of complexity ", r.metric_complexity);
  // 2. The old layers off (vertex ids stay until compact: the metric follows).
  if (!state.tet2layer.empty()) {
    r.removal = remove_layers(m, options.layers.wall_tags, options.layers.slide_tags, &state.tet2layer);
    log::info("cycle: ", r.removal.removed, " of ", r.removal.points, " layer points removed");
  }
  m.hybrids.clear();
  // 3. Adaptation (compacts m and the metric together).
  MetricAdaptOptions ao = options.adapt;
  ao.geometry = options.geometry;
  ao.metric_function = nullptr;
  r.adapt = adapt_to_metric(m, metric, ao, "cycle metric");
  // 4. Every boundary vertex onto the model.
  if (options.reproject && options.geometry) {
    r.reproject = reproject_surface(m, *options.geometry, options.reproject_options);
    m.compact();
  }
  // 5. The layers again.
  std::vector<int> tet2layer;
  if (options.layers.layers > 0) {
    LayerRun run = build_layers(m, options.layers, false);
    r.layers = run.report;
    tet2layer = std::move(run.tet2layer);
  }
  // 6. The fields onto the new mesh.
  std::vector<std::vector<double>> fields;
  if (!state.fields.empty()) {
    const TransferMap map = map_vertices(state.mesh, m);  // located once for every field
    r.transfer = map.report;
    for (std::size_t k = 0; k < state.fields.size(); ++k)
      fields.push_back(apply_transfer(map, state.fields[k], state.components[k], state.mesh.num_verts()));
  }
  state.mesh = std::move(m);
  state.tet2layer = std::move(tet2layer);
  state.fields = std::move(fields);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string CycleReport::summary() const {
  std::ostringstream os;
  os << "metric complexity " << metric_complexity << "\n";
  if (removal.points > 0)
    os << "old layers: " << removal.removed << " of " << removal.points << " points removed\n";
  os << adapt.summary();
  if (reproject.candidates > 0)
    os << "reprojection: largest distance " << reproject.before.max << " -> " << reproject.after.max << "\n";
  if (layers.layers_requested > 0) {
    os << "layers: " << layers.layers_requested << " requested, valid " << (layers.valid ? "yes" : "NO");
    for (const auto& [tag, c] : layers.coverage) os << ", tag " << tag << ": " << 100 * c.full_fraction << " % full";
    os << "\n";
  }
  if (transfer.inside + transfer.outside > 0) os << transfer.summary() << "\n";
  os << "cycle took " << seconds << " s\n";
  return os.str();
}

}  // namespace lamina::coupling
