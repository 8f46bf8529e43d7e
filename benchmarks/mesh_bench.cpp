// Mesh core throughput on a box of >= 1M tets: adjacency build, validity
// check, ball and shell walks. See README.md.
#include <benchmark/benchmark.h>

#include "bench_mesh.hpp"
#include "mesh/check.hpp"

namespace lamina::bench {
namespace {

void BM_GenerateBox(benchmark::State& state) {
  for (auto _ : state) {
    Mesh m = generate_box(box_n());
    benchmark::DoNotOptimize(m.tet2tets.data());
  }
  count_tets(state, big_mesh());
}
BENCHMARK(BM_GenerateBox)->Unit(benchmark::kMillisecond);

void BM_BuildAdjacency(benchmark::State& state) {
  Mesh m = big_mesh();
  for (auto _ : state) {
    m.build_adjacency();
    benchmark::DoNotOptimize(m.tet2tets.data());
  }
  count_tets(state, m);
}
BENCHMARK(BM_BuildAdjacency)->Unit(benchmark::kMillisecond);

void BM_CheckMesh(benchmark::State& state) {
  const Mesh& m = big_mesh();
  bool ok = true;
  for (auto _ : state) {
    const ValidityReport r = check_mesh(m);
    ok = ok && r.ok();
  }
  if (!ok) state.SkipWithError("check_mesh reports the box invalid");
  count_tets(state, m);
}
BENCHMARK(BM_CheckMesh)->Unit(benchmark::kMillisecond);

// The ball of every vertex.
void BM_BallWalks(benchmark::State& state) {
  const Mesh& m = big_mesh();
  std::vector<Index> ball;
  std::size_t visited = 0;
  for (auto _ : state) {
    for (Index v = 0; v < m.num_verts(); ++v) {
      m.ball(v, ball);
      visited += ball.size();
    }
  }
  benchmark::DoNotOptimize(visited);
  state.counters["walks_per_s"] = benchmark::Counter(m.num_verts(), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["tets_visited_per_s"] = benchmark::Counter(static_cast<double>(visited), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BallWalks)->Unit(benchmark::kMillisecond);

// The shell of the first edge (v0, v1) of every tet.
void BM_ShellWalks(benchmark::State& state) {
  const Mesh& m = big_mesh();
  std::vector<Index> shell;
  std::size_t visited = 0;
  for (auto _ : state) {
    for (Index t = 0; t < m.num_tet_slots(); ++t) {
      m.shell(m.tet(t)[0], m.tet(t)[1], shell);
      visited += shell.size();
    }
  }
  benchmark::DoNotOptimize(visited);
  state.counters["walks_per_s"] = benchmark::Counter(m.num_tet_slots(), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["tets_visited_per_s"] = benchmark::Counter(static_cast<double>(visited), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ShellWalks)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lamina::bench

BENCHMARK_MAIN();
