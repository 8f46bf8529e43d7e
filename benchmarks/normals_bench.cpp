// The most normal normal (layers/normals.hpp) per call, on the normal sets
// of a layer front: a smooth sphere-like fan of 6, a ridge of 8, a corner
// of 12. most_normal (Gilbert's nearest point of the hull of the normals)
// against old_most_normal, the active-set enumeration it replaced (kept
// here only for the comparison). See README.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "layers/normals.hpp"
#include "mesh/vec3.hpp"

namespace lamina::bench {
namespace {

// The previous implementation: singles, pairs, then every triple (Cramer).
MostNormal old_most_normal(const Vec3* n, int count) {
  MostNormal best;
  double best_norm2 = INFINITY;
  auto consider = [&](const Vec3& x) {
    const double n2 = dot(x, x);
    if (!(n2 < best_norm2)) return;
    for (int i = 0; i < count; ++i)
      if (dot(n[i], x) < 1.0 - 1e-10) return;
    best_norm2 = n2;
    best.x = x;
  };
  for (int i = 0; i < count && !std::isfinite(best_norm2); ++i) consider(n[i]);
  for (int i = 0; i < count && !std::isfinite(best_norm2); ++i)
    for (int j = i + 1; j < count && !std::isfinite(best_norm2); ++j) {
      const double c = dot(n[i], n[j]);
      if (c <= -1.0 + 1e-12) continue;
      consider(scale(add(n[i], n[j]), 1.0 / (1.0 + c)));
    }
  if (!std::isfinite(best_norm2))
    for (int i = 0; i < count; ++i)
      for (int j = i + 1; j < count; ++j)
        for (int k = j + 1; k < count; ++k) {
          const Vec3 bc = cross(n[j], n[k]), ca = cross(n[k], n[i]), ab = cross(n[i], n[j]);
          const double det = dot(n[i], bc);
          if (std::abs(det) < 1e-12) continue;
          consider(scale(add(add(bc, ca), ab), 1 / det));
        }
  if (!std::isfinite(best_norm2)) return best;
  best.ok = true;
  const double len = std::sqrt(best_norm2);
  best.n = scale(best.x, 1 / len);
  best.visibility = INFINITY;
  for (int i = 0; i < count; ++i) best.visibility = std::min(best.visibility, dot(best.n, n[i]));
  return best;
}

constexpr int kSets = 1024;
constexpr double kDeg = M_PI / 180;

// An orthonormal frame (t1, t2) across a.
void frame(const Vec3& a, Vec3* t1, Vec3* t2) {
  *t1 = unit(cross(a, std::abs(a[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
  *t2 = cross(a, *t1);
}

// k face normals around a vertex of a smooth surface of normal a: a cone of
// half-angle `spread` (rad), slightly irregular.
void fan(const Vec3& a, int k, double spread, std::mt19937& rng, std::vector<Vec3>* out) {
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Vec3 t1, t2;
  frame(a, &t1, &t2);
  const double phase = 2 * M_PI * (u(rng) + 0.3);
  for (int i = 0; i < k; ++i) {
    const double angle = phase + 2 * M_PI * (i + u(rng)) / k, r = spread * (1 + u(rng));
    out->push_back(unit(add(a, add(scale(t1, r * std::cos(angle)), scale(t2, r * std::sin(angle))))));
  }
}

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g(0, 1);
  return unit({g(rng), g(rng), g(rng)});
}

// kind 0: sphere-like fan of 6 (1 to 5 degrees); 1: ridge of 8 (two fans
// of 4, 30 to 90 degrees apart); 2: corner of 12 (three orthogonal fans of 4).
std::vector<std::vector<Vec3>> make_sets(int kind) {
  std::mt19937 rng(17 + kind);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::vector<Vec3>> sets(kSets);
  for (auto& s : sets) {
    const Vec3 a = random_unit(rng);
    Vec3 t1, t2;
    frame(a, &t1, &t2);
    if (kind == 0) {
      fan(a, 6, (1 + 4 * u(rng)) * kDeg, rng, &s);
    } else if (kind == 1) {
      const double turn = (30 + 60 * u(rng)) * kDeg;
      fan(a, 4, 2 * kDeg, rng, &s);
      fan(unit(add(scale(a, std::cos(turn)), scale(t1, std::sin(turn)))), 4, 2 * kDeg, rng, &s);
    } else {
      for (const Vec3& d : {a, t1, t2}) fan(d, 4, 2 * kDeg, rng, &s);
    }
    std::shuffle(s.begin(), s.end(), rng);
  }
  return sets;
}

template <MostNormal (*Solve)(const Vec3*, int)>
void BM_MostNormal(benchmark::State& state) {
  const auto sets = make_sets(static_cast<int>(state.range(0)));
  std::size_t i = 0, ok = 0;
  for (auto _ : state) {
    const auto& s = sets[i++ % kSets];
    const MostNormal mn = Solve(s.data(), static_cast<int>(s.size()));
    ok += mn.ok;
    benchmark::DoNotOptimize(mn.x);
  }
  if (ok != i) state.SkipWithError("a set has no visible direction");
  state.counters["calls_per_s"] = benchmark::Counter(static_cast<double>(i), benchmark::Counter::kIsRate);
}

void kinds(benchmark::internal::Benchmark* b) {
  b->ArgName("fan6_ridge8_corner12")->Arg(0)->Arg(1)->Arg(2);
}
BENCHMARK(BM_MostNormal<most_normal>)->Apply(kinds);
BENCHMARK(BM_MostNormal<old_most_normal>)->Apply(kinds);

}  // namespace
}  // namespace lamina::bench

BENCHMARK_MAIN();
