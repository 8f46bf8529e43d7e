#include "adapt/gradation.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

#include "base/error.hpp"
#include "mesh/vec3.hpp"

namespace lamina {
namespace {

// Per vertex of a frozen tet, the mean implied metric of its frozen tets;
// vert2has says which vertices have one.
void frozen_metrics(const Mesh& m, const FrozenSet& frozen, std::vector<Metric>& vert2n, std::vector<char>& vert2has) {
  std::vector<std::pair<Index, Metric>> at;
  for (Index t = 0; t < m.num_tet_slots(); ++t) {
    if (!m.tet_alive(t) || !frozen.contains(t)) continue;
    const Index* v = m.tet(t);
    Metric n;
    if (!implied_metric({m.point(v[0]), m.point(v[1]), m.point(v[2]), m.point(v[3])}, &n)) continue;
    for (int i = 0; i < 4; ++i) at.push_back({v[i], n});
  }
  std::sort(at.begin(), at.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  vert2n.assign(m.num_verts(), Metric{});
  vert2has.assign(m.num_verts(), 0);
  std::vector<const Metric*> ms;
  std::vector<double> w;
  for (std::size_t i = 0; i < at.size();) {
    std::size_t j = i;
    ms.clear();
    while (j < at.size() && at[j].first == at[i].first) ms.push_back(&at[j++].second);
    w.assign(ms.size(), 1.0 / static_cast<double>(ms.size()));
    vert2n[at[i].first] = interpolate_metric(ms.data(), w.data(), static_cast<int>(ms.size()));
    vert2has[at[i].first] = 1;
    i = j;
  }
}

}  // namespace

std::vector<char> grade_from_frozen(const Mesh& m, std::vector<double>& f, const FrozenSet& frozen, double ratio) {
  if (!(ratio > 1) || !std::isfinite(ratio)) throw_error("gradation: the ratio ", ratio, " must be above 1");
  std::vector<Metric> vert2n;
  std::vector<char> has;
  frozen_metrics(m, frozen, vert2n, has);
  std::vector<double> eta(m.num_verts(), 0.0);
  std::vector<Index> src(m.num_verts(), kInvalid);
  std::priority_queue<std::pair<double, Index>> heap;  // largest eta first
  for (Index v = 0; v < m.num_verts(); ++v)
    if (has[v] && m.vert_alive(v) && !metric_within(metric_at(f, v), vert2n[v])) {
      eta[v] = 1;
      src[v] = v;
      heap.push({1.0, v});
    }
  VertexGraph graph;
  if (!heap.empty()) graph = tet_vertex_graph(m);
  const double slope = 1 - 1 / ratio;
  while (!heap.empty()) {
    const auto [e, v] = heap.top();
    heap.pop();
    if (e < eta[v]) continue;  // a larger value came later
    const Metric& n = vert2n[src[v]];
    for (Index k = graph.vert2first[v]; k < graph.vert2first[v + 1]; ++k) {
      const Index w = graph.vert2nbr[k];
      const double candidate = e - slope * std::sqrt(metric_norm2(n, sub(m.point(w), m.point(v))));
      if (!(candidate > eta[w]) || !(candidate > 0)) continue;
      if (metric_within(metric_at(f, w), scale_metric(n, candidate))) continue;  // no larger size asked there
      eta[w] = candidate;
      src[w] = src[v];
      heap.push({candidate, w});
    }
  }
  std::vector<char> graded(m.num_verts(), 0);
  for (Index v = 0; v < m.num_verts(); ++v) {
    if (src[v] == kInvalid) continue;
    set_metric(f, v, metric_union(metric_at(f, v), scale_metric(vert2n[src[v]], eta[v])));
    graded[v] = 1;
  }
  return graded;
}

}  // namespace lamina
