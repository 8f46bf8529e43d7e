// Point reinsertion (Algorithm 1) throughput on a box of 6 * 44^3 = 511,104
// tets ($LAMINA_REINSERT_BENCH_N overrides 44): a batch of 10,000 random
// moves per iteration on a fresh copy of the box (the copy is not timed).
//   Interior/3 and Interior/20 (tenths of a cell): interior vertices moved by a random vector
//     of length up to 0.3 or 2 cells (the large ones enlarge and swallow);
//   InteriorNoSteiner/20: the same large moves with options.steiner = false;
//   Surface/3 and Surface/20: vertices of the six faces (one cell or more
//     from the ridges) sliding in their plane with Surface(tag).
// Counters: moves_per_s (all calls), applied_frac, mean cavity size; the
// status counts and the cavity-size histogram (ReinsertStats::cavity_log2)
// are printed as "# ..." lines. Compare with delaunay_bench (CGAL), which
// inserts the same number of points into a Delaunay triangulation of the
// same vertex set. See README.md, section "Reinsertion".
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "mesh/generate.hpp"
#include "mesh/mesh.hpp"
#include "operators/reinsert.hpp"

namespace lamina::bench {
namespace {

constexpr int kMoves = 10000;  // per batch; delaunay_bench inserts as many points

int reinsert_box_n() {
  const char* env = std::getenv("LAMINA_REINSERT_BENCH_N");
  const int n = env ? std::atoi(env) : 44;
  return n > 1 ? n : 44;
}

const Mesh& box() {
  static const Mesh m = generate_box(reinsert_box_n());
  return m;
}

bool inside01(double x) { return x > 0 && x < 1; }

// The face tag of a vertex with exactly one coordinate on the box (kInvalid
// otherwise) at least `margin` from the other planes.
Index face_tag(const Vec3& q, double margin) {
  Index tag = kInvalid;
  for (int d = 0; d < 3; ++d) {
    if (q[d] == 0 || q[d] == 1) {
      if (tag != kInvalid) return kInvalid;
      tag = 2 * d + (q[d] == 1 ? 2 : 1);  // generate_box: 1 xmin, 2 xmax, ..., 6 zmax
    } else if (q[d] < margin || q[d] > 1 - margin) {
      return kInvalid;
    }
  }
  return tag;
}

struct Batch {
  ReinsertStats stats;
  std::int64_t calls = 0;
};

// One batch of kMoves calls on m; vertices are drawn from `candidates`
// (dead ones are dropped as the batch goes).
void run_batch(Mesh& m, std::vector<Index> candidates, bool surface, double cells, std::mt19937_64& rng,
               Reinserter& r, Batch& out) {
  const double h = 1.0 / reinsert_box_n();
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < kMoves && !candidates.empty(); ++k) {
    const std::size_t i = static_cast<std::size_t>(rng() % candidates.size());
    const Index v = candidates[i];
    if (!m.vert_alive(v) || m.vert2tet[v] == kInvalid) {
      candidates[i] = candidates.back();
      candidates.pop_back();
      --k;
      continue;
    }
    Vec3 d;
    do d = {u(rng), u(rng), u(rng)};
    while (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > 1);
    Vec3 target = m.point(v);
    MoveConstraint c = MoveConstraint::interior();
    if (surface) {
      const Index tag = face_tag(target, 0);  // the clamp keeps it off the other planes
      const int axis = (tag - 1) / 2;
      d[axis] = 0;
      c = MoveConstraint::surface(tag);
    }
    for (int j = 0; j < 3; ++j) {
      target[j] += cells * h * d[j];
      if (surface && d[j] != 0) target[j] = std::clamp(target[j], 0.25 * h, 1 - 0.25 * h);  // off the ridges
    }
    r.move(v, target, c);
    ++out.calls;
  }
}

void print_stats(const std::string& name, const ReinsertStats& s) {
  std::printf("# %s: %s; enlargements %lld, removed vertices %lld, Steiner points %lld\n# %s cavity sizes:", name.c_str(),
              s.status.summary().c_str(), static_cast<long long>(s.enlargements),
              static_cast<long long>(s.removed_vertices), static_cast<long long>(s.steiner_points), name.c_str());
  for (std::size_t b = 0; b < s.cavity_log2.size(); ++b)
    if (s.cavity_log2[b]) std::printf(" [%d,%d):%lld", 1 << b, 2 << b, static_cast<long long>(s.cavity_log2[b]));
  std::printf("\n");
}

void reinsert_bench(benchmark::State& state, bool surface, bool steiner = true) {
  const double cells = static_cast<double>(state.range(0)) / 10.0;
  const Mesh& pristine = box();
  const double h = 1.0 / reinsert_box_n();
  std::vector<Index> candidates;
  for (Index v = 0; v < pristine.num_verts(); ++v) {
    const Vec3 q = pristine.point(v);
    const bool interior = inside01(q[0]) && inside01(q[1]) && inside01(q[2]);
    if (surface ? face_tag(q, h) != kInvalid : interior) candidates.push_back(v);
  }
  std::mt19937_64 rng(42);
  Batch total;
  double cavity_sum = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Mesh m = pristine;
    ReinsertOptions options;
    options.steiner = steiner;
    Reinserter r(m, options);
    Batch b;
    state.ResumeTiming();
    run_batch(m, candidates, surface, cells, rng, r, b);
    state.PauseTiming();
    total.calls += b.calls;
    for (int s = 0; s < kNumStatus; ++s) total.stats.status.counts[s] += r.stats().status.counts[s];
    total.stats.enlargements += r.stats().enlargements;
    total.stats.removed_vertices += r.stats().removed_vertices;
    total.stats.steiner_points += r.stats().steiner_points;
    const auto& hist = r.stats().cavity_log2;
    if (total.stats.cavity_log2.size() < hist.size()) total.stats.cavity_log2.resize(hist.size(), 0);
    for (std::size_t k = 0; k < hist.size(); ++k) {
      total.stats.cavity_log2[k] += hist[k];
      cavity_sum += static_cast<double>(hist[k]) * 1.5 * static_cast<double>(1 << k);
    }
    state.ResumeTiming();
  }
  const double applied = static_cast<double>(total.stats.status[Status::Applied]);
  state.counters["moves_per_s"] = benchmark::Counter(static_cast<double>(total.calls), benchmark::Counter::kIsRate);
  state.counters["applied_frac"] = applied / static_cast<double>(std::max<std::int64_t>(1, total.calls));
  state.counters["cavity_mean"] = cavity_sum / std::max(1.0, applied);  // from the histogram (bin middles)
  state.counters["tets"] = pristine.num_live_tets();
  print_stats(std::string(surface ? "Surface/" : steiner ? "Interior/" : "InteriorNoSteiner/") + std::to_string(state.range(0)) + " (tenths of a cell)",
              total.stats);
}

void BM_ReinsertInterior(benchmark::State& state) { reinsert_bench(state, false); }
void BM_ReinsertSurface(benchmark::State& state) { reinsert_bench(state, true); }
// Without the Steiner fallback: shows its cost (a declined Steiner attempt
// copies the mesh, see README.md).
void BM_ReinsertInteriorNoSteiner(benchmark::State& state) { reinsert_bench(state, false, false); }

// Argument: largest move in tenths of a cell.
BENCHMARK(BM_ReinsertInterior)->Arg(3)->Arg(20)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReinsertInteriorNoSteiner)->Arg(20)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReinsertSurface)->Arg(3)->Arg(20)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lamina::bench

BENCHMARK_MAIN();
