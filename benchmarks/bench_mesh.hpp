// The shared input of the foundation benchmarks: one box of 6 n^3 tets
// (n = $LAMINA_BENCH_N, default 56, i.e. 1,053,696 tets), built once.
#pragma once

#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>

#include "mesh/generate.hpp"
#include "mesh/mesh.hpp"

namespace lamina::bench {

inline int box_n() {
  const char* env = std::getenv("LAMINA_BENCH_N");
  const int n = env ? std::atoi(env) : 56;
  return n > 0 ? n : 56;
}

// Built with adjacency (generate_box builds it).
inline const Mesh& big_mesh() {
  static const Mesh m = generate_box(box_n());
  return m;
}

// Counters: tets per second (and the mesh size, for the record).
inline void count_tets(benchmark::State& state, const Mesh& m) {
  state.counters["tets_per_s"] = benchmark::Counter(m.num_live_tets(), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["tets"] = m.num_live_tets();
}

// Files go to $LAMINA_BENCH_DIR (default /tmp).
inline std::string bench_path(const std::string& name) {
  const char* env = std::getenv("LAMINA_BENCH_DIR");
  return std::string(env ? env : "/tmp") + "/lamina_bench_" + name;
}

}  // namespace lamina::bench
