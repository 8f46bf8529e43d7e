// Point projection throughput of the geometry backends on an ONERA M6
// surface mesh made by gmsh at start-up (h = $LAMINA_BENCH_M6_H, default
// 0.0065, about 55k triangles). Each iteration projects every surface vertex,
// perturbed by up to 1e-3, onto the face of its first triangle.
//   discrete: DiscreteGeometry of the same mesh (BVH), with / without guess
//   occ:      OccGeometry of the STEP, with / without guess
// The guess is the vertex's own projection, made once beforehand by the same
// object (as when an operator moves a vertex it projected earlier).
// Counters: proj_per_s, and max_residual (occ: largest distance of the
// answers to the exact face, by BRepExtrema on a sample).
// Model: $LAMINA_CASES_DIR (default <repo>/../shared/cases).
#include <algorithm>
#include <cstdlib>
#include <random>
#include <string>

#include <benchmark/benchmark.h>

#include "base/error.hpp"
#include "geometry/discrete.hpp"
#include "geometry/occ.hpp"
#include "io/mesh_io.hpp"

namespace lamina::bench {
namespace {

using namespace lamina::geom;

std::string repo_dir() {
  std::string f = __FILE__;  // <repo>/benchmarks/geometry_bench.cpp
  return f.substr(0, f.rfind("/benchmarks/"));
}
std::string cases_dir() {
  const char* env = std::getenv("LAMINA_CASES_DIR");
  return env ? env : repo_dir() + "/../shared/cases";
}
std::string step_path() { return cases_dir() + "/onera-m6-sharp-te.stp"; }

struct Input {
  Mesh mesh;
  std::vector<Vec3> points, vertices;
  std::vector<Index> tags;
};

const Input& input() {
  static const Input in = [] {
    const char* env = std::getenv("LAMINA_BENCH_M6_H");
    const std::string h = env ? env : "0.0065";
    const char* dir = std::getenv("LAMINA_BENCH_DIR");
    const std::string out = std::string(dir ? dir : "/tmp") + "/lamina_bench_m6_surface.msh";
    const std::string cmd = "gmsh -setstring cad " + step_path() + " -setnumber h " + h + " -2 " + repo_dir() +
                            "/tests/data/geom_m6.geo -o " + out + " -format msh41 > " + out + ".log 2>&1";
    if (std::system(cmd.c_str()) != 0) throw_error("gmsh failed: ", cmd);
    Input r;
    r.mesh = io::read_mesh(out);
    std::vector<Index> vert2tag(r.mesh.num_verts(), kInvalid);
    for (Index k = 0; k < r.mesh.num_tris(); ++k)
      for (int j = 0; j < 3; ++j)
        if (vert2tag[r.mesh.tri2verts[3 * k + j]] == kInvalid) vert2tag[r.mesh.tri2verts[3 * k + j]] = r.mesh.tri2tag[k];
    std::mt19937 gen(1);
    std::uniform_real_distribution<double> u(-1e-3, 1e-3);
    for (Index v = 0; v < r.mesh.num_verts(); ++v) {
      if (vert2tag[v] == kInvalid) continue;
      Vec3 x = r.mesh.point(v);
      r.vertices.push_back(x);
      r.points.push_back({x[0] + u(gen), x[1] + u(gen), x[2] + u(gen)});
      r.tags.push_back(vert2tag[v]);
    }
    return r;
  }();
  return in;
}

const DiscreteGeometry& discrete() {
  static const DiscreteGeometry g(input().mesh);
  return g;
}
const OccGeometry& occ() {
  static const OccGeometry g(step_path());
  return g;
}

// The projections of the unperturbed vertices by g (the guesses).
std::vector<Vec3> guesses_for(const Geometry& g) {
  const Input& in = input();
  std::vector<Vec3> out(in.vertices.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = g.project_surface(in.tags[i], in.vertices[i]).point;
  return out;
}

void run(benchmark::State& state, const Geometry& g, bool guess, const OccGeometry* check) {
  const Input& in = input();
  const std::size_t n = in.points.size();
  const std::vector<Vec3> guesses = guess ? guesses_for(g) : std::vector<Vec3>();
  double sink = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < n; ++i) {
      Projection pr = g.project_surface(in.tags[i], in.points[i], guess ? &guesses[i] : nullptr);
      sink += pr.distance;
    }
    benchmark::DoNotOptimize(sink);
  }
  state.counters["proj_per_s"] = benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["points"] = static_cast<double>(n);
  state.counters["triangles"] = input().mesh.num_tris();
  if (check) {  // residual on a sample: the answer's distance to the exact face
    double worst = 0;
    for (std::size_t i = 0; i < n; i += std::max<std::size_t>(1, n / 200)) {
      Projection pr = g.project_surface(in.tags[i], in.points[i], guess ? &guesses[i] : nullptr);
      worst = std::max(worst, check->reference_distance(in.tags[i], pr.point));
    }
    state.counters["max_residual"] = worst;
  }
}

void BM_DiscreteNoGuess(benchmark::State& s) { run(s, discrete(), false, nullptr); }
void BM_DiscreteGuess(benchmark::State& s) { run(s, discrete(), true, nullptr); }
void BM_OccNoGuess(benchmark::State& s) { run(s, occ(), false, &occ()); }
void BM_OccGuess(benchmark::State& s) { run(s, occ(), true, &occ()); }
void BM_DiscreteBuild(benchmark::State& s) {
  input();  // gmsh runs outside the timing
  for (auto _ : s) benchmark::DoNotOptimize(DiscreteGeometry(input().mesh).surfaces().size());
  s.counters["triangles"] = input().mesh.num_tris();
}
void BM_OccLoad(benchmark::State& s) {
  for (auto _ : s) benchmark::DoNotOptimize(OccGeometry(step_path()).num_faces());
}

BENCHMARK(BM_DiscreteBuild)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DiscreteNoGuess)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DiscreteGuess)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OccLoad)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OccNoGuess)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OccGuess)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace lamina::bench
BENCHMARK_MAIN();
