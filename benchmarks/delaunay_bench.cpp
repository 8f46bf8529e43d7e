// For scale against reinsert_bench: CGAL's Delaunay_triangulation_3
// (Exact_predicates_inexact_constructions_kernel) holding the vertex set of
// the same box (6 * 44^3 tets, 45^3 lattice points; $LAMINA_REINSERT_BENCH_N
// overrides 44), into which a batch of 10,000 random points (as many as
// reinsert_bench's moves) is inserted per iteration, on a fresh copy:
//   OneByOneHinted: dt.insert(p, hint) with hint = the lattice vertex nearest
//     to p, so that, as in a reinsertion (whose vertex is given), no point
//     location walk is timed, only the local cavity work;
//   OneByOne: dt.insert(p) with no hint (CGAL walks from its last cell);
//   Bulk: dt.insert(begin, end) of the whole batch (spatial sort + hints).
// Counter: points_per_s. See README.md, section "Reinsertion".
#include <benchmark/benchmark.h>

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <cstdlib>
#include <random>
#include <vector>

#include "mesh/generate.hpp"
#include "mesh/mesh.hpp"

namespace lamina::bench {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel>;
using Point = Kernel::Point_3;

constexpr int kPoints = 10000;  // = reinsert_bench's kMoves

int box_n() {
  const char* env = std::getenv("LAMINA_REINSERT_BENCH_N");
  const int n = env ? std::atoi(env) : 44;
  return n > 1 ? n : 44;
}

// The Delaunay triangulation of the box's vertices (built once, untimed).
struct Base {
  Delaunay dt;
  long box_tets = 0;
};

const Base& base() {
  static const Base b = [] {
    Base out;
    const int n = box_n();
    const Mesh m = generate_box(n);
    out.box_tets = m.num_live_tets();
    std::vector<Point> pts;
    for (Index v = 0; v < m.num_verts(); ++v) pts.emplace_back(m.point(v)[0], m.point(v)[1], m.point(v)[2]);
    out.dt.insert(pts.begin(), pts.end());
    return out;
  }();
  return b;
}

std::vector<Point> random_points(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Point> pts;
  pts.reserve(kPoints);
  for (int k = 0; k < kPoints; ++k) pts.emplace_back(u(rng), u(rng), u(rng));
  return pts;
}

enum class Mode { Hinted, Plain, Bulk };

void delaunay_bench(benchmark::State& state, Mode mode) {
  const Base& b = base();
  const int n = box_n();
  std::mt19937_64 rng(42);
  std::int64_t inserted = 0;
  std::size_t cells = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Delaunay dt = b.dt;
    const std::vector<Point> pts = random_points(rng);
    // Hints: the copy's vertex at each point's nearest lattice position,
    // located (untimed) before the batch; vertices are never removed, so
    // hint->cell() is valid at insertion time.
    std::vector<Delaunay::Vertex_handle> hints;
    if (mode == Mode::Hinted) {
      hints.reserve(pts.size());
      Delaunay::Cell_handle c;
      for (const Point& p : pts) {
        const Point q(std::round(p.x() * n) / n, std::round(p.y() * n) / n, std::round(p.z() * n) / n);
        Delaunay::Locate_type lt;
        int li = 0, lj = 0;
        c = dt.locate(q, lt, li, lj, c);
        hints.push_back(c->vertex(lt == Delaunay::VERTEX ? li : 0));
      }
    }
    state.ResumeTiming();
    if (mode == Mode::Bulk) {
      dt.insert(pts.begin(), pts.end());
    } else {
      for (std::size_t k = 0; k < pts.size(); ++k) {
        if (mode == Mode::Hinted)
          dt.insert(pts[k], hints[k]->cell());
        else
          dt.insert(pts[k]);
      }
    }
    state.PauseTiming();
    inserted += static_cast<std::int64_t>(pts.size());
    cells = dt.number_of_finite_cells();
    state.ResumeTiming();
  }
  state.counters["points_per_s"] = benchmark::Counter(static_cast<double>(inserted), benchmark::Counter::kIsRate);
  state.counters["base_cells"] = static_cast<double>(b.dt.number_of_finite_cells());
  state.counters["box_tets"] = static_cast<double>(b.box_tets);
  state.counters["cells_after"] = static_cast<double>(cells);
}

void BM_DelaunayInsertOneByOneHinted(benchmark::State& state) { delaunay_bench(state, Mode::Hinted); }
void BM_DelaunayInsertOneByOne(benchmark::State& state) { delaunay_bench(state, Mode::Plain); }
void BM_DelaunayInsertBulk(benchmark::State& state) { delaunay_bench(state, Mode::Bulk); }

BENCHMARK(BM_DelaunayInsertOneByOneHinted)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DelaunayInsertOneByOne)->Iterations(3)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DelaunayInsertBulk)->Iterations(3)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lamina::bench

BENCHMARK_MAIN();
