// Boundary-layer insertion throughput: prisms per second per layer on
//   sphere: a sphere (radius 0.5, >= 30k wall triangles) in a box [-4, 4]^3,
//   m6:     the ONERA M6 wing (../shared/cases/onera-m6-sharp-te.stp), wall =
//           the wing faces, symmetry plane y = 0 as sliding plane,
// both meshed by gmsh at benchmark time from benchmarks/cases/*.geo.
// 10 layers, growth 1.2, h0 = 1e-4 x reference length (sphere: diameter;
// M6: root chord, measured on the mesh).
//
// A plain main (one run per case is the measurement; Google Benchmark's
// repetitions would rebuild the volume mesh each time):
//   layers_bench [sphere|m6|all] [--hs H] [--hw H] [--layers N]
// (--benchmark_* flags, which benchmarks/run.sh passes, are ignored.)
// env: LAMINA_BENCH_DIR (files, default /tmp), LAMINA_GMSH (/usr/bin/gmsh),
// LAMINA_BENCH_CASES (the .geo folder, default benchmarks/cases beside this
// file), LAMINA_M6_STEP (the STEP file).
// Prints per layer: points, prisms, wall and CPU seconds (this thread),
// prisms per CPU second; then coverage, first heights, quality, validity.
// Exit status 1 when a case could not be built or its mesh is invalid.
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "base/log.hpp"
#include "geometry/vec.hpp"
#include "io/msh.hpp"
#include "layers/layers.hpp"
#include "layers/report.hpp"
#include "mesh/check.hpp"

using namespace lamina;

namespace {

namespace fs = std::filesystem;

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Minor page faults and system CPU seconds of this thread so far (first
// touches of new memory count in the layer's CPU time).
struct ThreadUsage {
  long faults = 0;
  double sys = 0;
};
ThreadUsage usage_now() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return {u.ru_minflt, static_cast<double>(u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_stime.tv_usec)};
}

// Runs gmsh; returns its wall time, throws when it fails. With
// LAMINA_BENCH_REUSE=1 and the output file `out` already there, gmsh is
// skipped (repeated timing or callgrind runs on the same input).
double run_gmsh(const std::string& args, const std::string& log_path, const std::string& out) {
  if (env_or("LAMINA_BENCH_REUSE", "0") == "1" && fs::exists(out)) return 0;
  const std::string cmd = env_or("LAMINA_GMSH", "/usr/bin/gmsh") + " " + args + " > " + log_path + " 2>&1";
  const double t0 = wall_now();
  if (std::system(cmd.c_str()) != 0) throw Error("gmsh failed: " + cmd + " (see " + log_path + ")");
  return wall_now() - t0;
}

struct Case {
  std::string name;
  Mesh mesh;
  LayerOptions options;
  double ref_length = 1;
  double mesh_seconds = 0;  // gmsh's volume meshing (wall time)
};

struct TagBox {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  Index tris = 0;
};

std::map<Index, TagBox> tag_boxes(const Mesh& m) {
  std::map<Index, TagBox> boxes;
  for (Index k = 0; k < m.num_tris(); ++k) {
    TagBox& b = boxes[m.tri2tag[k]];
    ++b.tris;
    for (int i = 0; i < 3; ++i) {
      const Vec3 p = m.point(m.tri(k)[i]);
      for (int d = 0; d < 3; ++d) {
        b.lo[d] = std::min(b.lo[d], p[d]);
        b.hi[d] = std::max(b.hi[d], p[d]);
      }
    }
  }
  return boxes;
}

Index wall_triangles(const Mesh& m, const std::vector<Index>& tags) {
  Index n = 0;
  for (Index k = 0; k < m.num_tris(); ++k) n += std::count(tags.begin(), tags.end(), m.tri2tag[k]) > 0;
  return n;
}

LayerOptions bench_options(int layers, double ref_length) {
  LayerOptions o;
  o.layers = layers;
  o.growth = 1.2;
  o.first_height = 1e-4 * ref_length;
  return o;
}

Case sphere_case(const std::string& cases, const std::string& dir, double hs, int layers) {
  Case c;
  c.name = "sphere";
  const std::string out = dir + "/lamina_layers_sphere.msh";
  c.mesh_seconds = run_gmsh("-3 " + cases + "/sphere_box.geo -setnumber hs " + std::to_string(hs) + " -o " + out +
                                " -format msh41 -bin",
                            dir + "/lamina_layers_sphere_gmsh.log", out);
  c.mesh = io::read_msh(out);
  c.mesh.build_adjacency();
  c.ref_length = 1.0;  // diameter
  c.options = bench_options(layers, c.ref_length);
  c.options.wall_tags = {7};
  return c;
}

// Wall = every surface tag but the symmetry plane (all vertices on y = 0)
// and the far field (reaching beyond 10 from the origin).
Case m6_case(const std::string& cases, const std::string& dir, double hw, int layers) {
  Case c;
  c.name = "m6";
  const std::string step = env_or("LAMINA_M6_STEP", "/work/shared/cases/onera-m6-sharp-te.stp");
  const std::string out = dir + "/lamina_layers_m6.msh";
  c.mesh_seconds = run_gmsh("-3 " + cases + "/m6_volume.geo -setstring cad " + step + " -setnumber hw " +
                                std::to_string(hw) + " -o " + out + " -format msh41 -bin",
                            dir + "/lamina_layers_m6_gmsh.log", out);
  c.mesh = io::read_msh(out);
  c.mesh.build_adjacency();
  c.options = bench_options(layers, 1.0);
  std::printf("m6 surface tags:\n");
  for (const auto& [tag, b] : tag_boxes(c.mesh)) {
    const bool symmetry = std::abs(b.lo[1]) < 1e-6 && std::abs(b.hi[1]) < 1e-6;
    double reach = 0;
    for (int d = 0; d < 3; ++d) reach = std::max({reach, std::abs(b.lo[d]), std::abs(b.hi[d])});
    const char* role = symmetry ? "symmetry (slide)" : (reach > 10 ? "far field" : "wall");
    std::printf("  tag %3d: %6d triangles, bbox [%.3g %.3g %.3g]-[%.3g %.3g %.3g]: %s\n", static_cast<int>(tag),
                static_cast<int>(b.tris), b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2], role);
    if (symmetry)
      c.options.slide_tags.push_back(tag);
    else if (reach <= 10)
      c.options.wall_tags.push_back(tag);
  }
  // Root chord: x extent of the wall vertices on the symmetry plane.
  double xmin = 1e300, xmax = -1e300;
  for (Index k = 0; k < c.mesh.num_tris(); ++k) {
    if (std::count(c.options.wall_tags.begin(), c.options.wall_tags.end(), c.mesh.tri2tag[k]) == 0) continue;
    for (int i = 0; i < 3; ++i) {
      const Vec3 p = c.mesh.point(c.mesh.tri(k)[i]);
      if (std::abs(p[1]) > 1e-9) continue;
      xmin = std::min(xmin, p[0]);
      xmax = std::max(xmax, p[0]);
    }
  }
  if (!(xmax > xmin)) throw Error(out + ": no wall vertex on the symmetry plane y = 0");
  c.ref_length = xmax - xmin;
  c.options.first_height = 1e-4 * c.ref_length;
  return c;
}

// The columns with the lowest first height over h0 (measured as the report
// does: min over the incident wall faces of the step along their inward
// normal), with their position, to see where they are.
void print_lowest_first_heights(const Mesh& m, const LayerBuilder& b, double h0, int count) {
  const Index nc = static_cast<Index>(b.wall_verts().size());
  std::vector<double> ratio(nc, 1e300);
  // Each wall face against its own three columns (a split vertex has one per sector).
  for (std::size_t f = 0; f < b.wall_tris().size(); ++f) {
    const Index k = b.wall_tris()[f];
    const Vec3 a = m.point(m.tri(k)[0]), p = m.point(m.tri(k)[1]), q = m.point(m.tri(k)[2]);
    const Vec3 n = unit(cross(sub(q, a), sub(p, a)));
    for (Index c : b.face_columns()[f]) {
      if (b.column_layers()[c] < 1) continue;
      const Vec3 step = sub(m.point(b.column_vertex(c, 1)), m.point(b.column_vertex(c, 0)));
      ratio[c] = std::min(ratio[c], dot(step, n) / h0);
    }
  }
  std::vector<Index> order;
  for (Index c = 0; c < nc; ++c)
    if (ratio[c] < 1e300) order.push_back(c);
  const std::size_t n = std::min<std::size_t>(count, order.size());
  std::partial_sort(order.begin(), order.begin() + n, order.end(), [&](Index x, Index y) { return ratio[x] < ratio[y]; });
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 p = m.point(b.column_vertex(order[i], 0));
    std::printf("  low first height: %.3f h0 at (%.4f, %.4f, %.4f)\n", ratio[order[i]], p[0], p[1], p[2]);
  }
}

// FNV-1a over the live tets (vertices, tag) in slot order and the vertex
// coordinates: equal digests before and after an optimisation mean the same
// mesh, bit for bit.
std::uint64_t mesh_digest(const Mesh& m) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, std::size_t n) {
    const unsigned char* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  };
  for (Index t = 0; t < m.num_tet_slots(); ++t)
    if (m.tet_alive(t)) {
      mix(m.tet(t), 4 * sizeof(Index));
      mix(&m.tet2tag[t], sizeof(Index));
    }
  mix(m.vert2coords.data(), m.vert2coords.size() * sizeof(double));
  mix(m.tri2verts.data(), m.tri2verts.size() * sizeof(Index));
  return h;
}

void print_distribution(const char* what, const Distribution& d) {
  std::printf("  %-34s n %7lld  min %.4g  mean %.4g  max %.4g\n", what, static_cast<long long>(d.count), d.min,
              d.mean, d.max);
}

// Builds the layers, one at a time, and prints the figures. Returns false
// when the result is invalid.
bool run_case(Case& c, const std::string& dir) {
  Mesh& m = c.mesh;
  const Index wall = wall_triangles(m, c.options.wall_tags);
  std::printf("\n== %s: %d vertices, %d tets, %d wall triangles (gmsh -3: %.2f s wall), ref length %.4g, h0 %.4g, "
              "%d layers, growth %.2f\n",
              c.name.c_str(), static_cast<int>(m.num_verts()), static_cast<int>(m.num_live_tets()),
              static_cast<int>(wall), c.mesh_seconds, c.ref_length, c.options.first_height, c.options.layers,
              c.options.growth);
  const ValidityReport input = check_mesh(m);
  if (!input.ok()) {
    std::printf("input mesh invalid: %s\n", input.summary().c_str());
    return false;
  }
  const double w0 = wall_now(), c0 = cpu_now();
  LayerBuilder b(m, c.options);
  std::printf("setup (columns, wall): %.3f s wall, %.3f s cpu\n", wall_now() - w0, cpu_now() - c0);
  std::printf("%5s %10s %9s %9s %8s %8s %8s %6s %8s %8s %11s %8s %7s\n", "layer", "height", "attempted", "inserted",
              "prisms", "pyramids", "tets", "sweeps", "wall s", "cpu s", "prisms/cpu-s", "faults", "sys s");
  Index prisms = 0;
  double cpu_total = 0, wall_total = 0;
  bool more = true;
  while (more) {
    const double w = wall_now(), t = cpu_now();
    const ThreadUsage u0 = usage_now();
    more = b.next_layer();
    const double cpu = cpu_now() - t, wl = wall_now() - w;
    const ThreadUsage u1 = usage_now();
    const LayerStats& s = b.stats().back();
    prisms += s.prisms;
    cpu_total += cpu;
    wall_total += wl;
    std::printf("%5d %10.3g %9d %9d %8d %8d %8d %6d %8.3f %8.3f %11.0f %8ld %7.3f\n", s.layer + 1, s.height,
                static_cast<int>(s.attempted), static_cast<int>(s.inserted), static_cast<int>(s.prisms),
                static_cast<int>(s.pyramids), static_cast<int>(s.tets), s.sweeps, wl, cpu,
                cpu > 0 ? s.prisms / cpu : 0.0, u1.faults - u0.faults, u1.sys - u0.sys);
  }
  std::printf("total: %d prisms in %.3f s wall, %.3f s cpu: %.0f prisms/cpu-s, %.0f prisms/wall-s\n",
              static_cast<int>(prisms), wall_total, cpu_total, prisms / cpu_total, prisms / wall_total);
  const unsigned long long layers_digest = mesh_digest(m);
  const double wi = wall_now(), ci = cpu_now();
  b.improve_volume();
  const ImproveStats& vi = b.volume_stats();
  std::printf("volume improvement outside K: %.3f s wall, %.3f s cpu; tets below mean ratio %.2f: %d -> %d, worst "
              "%.3g -> %.3g; %d edge removals, %d face swaps, %d vertex moves, %d new vertices, %d passes\n",
              wall_now() - wi, cpu_now() - ci, c.options.volume_target_mean_ratio, static_cast<int>(vi.below_before),
              static_cast<int>(vi.below_after), vi.worst_before, vi.worst_after, static_cast<int>(vi.edge_removals),
              static_cast<int>(vi.face_swaps), static_cast<int>(vi.moves), static_cast<int>(vi.insertions), vi.passes);
  const LayerReport r = make_layer_report(m, b, c.options);
  for (const auto& [tag, cov] : r.coverage)
    std::printf("  coverage tag %d: %d faces, %.2f%% with all layers, mean layers %.2f\n", static_cast<int>(tag),
                static_cast<int>(cov.faces), 100 * cov.full_fraction, cov.mean_layers);
  print_distribution("first height / requested", r.first_height_ratio);
  print_distribution("first height / requested, ridges", r.first_height_ratio_ridges);
  print_distribution("min dihedral (deg), layer tets", r.min_dihedral_deg);
  print_distribution("aspect ratio, layer tets", r.aspect_ratio);
  print_lowest_first_heights(m, b, c.options.first_height, 5);
  for (const auto& [why, n] : r.column_stops) std::printf("  stopped columns: %s: %d\n", why.c_str(), static_cast<int>(n));
  std::printf("  valid: %s (%zu problems)\n", r.valid ? "yes" : "NO", r.problems);
  print_distribution("min dihedral (deg), volume tets outside K", r.volume_min_dihedral_deg);
  std::printf("  mesh digest: %016llx after the layers, %016llx after the volume improvement (%d tets, %d vertices)\n",
              layers_digest, static_cast<unsigned long long>(mesh_digest(m)), static_cast<int>(m.num_live_tets()),
              static_cast<int>(m.num_verts()));
  const std::string json = dir + "/lamina_layers_" + c.name + "_report.json";
  std::ofstream os(json);
  write_layer_report_json(r, os);
  std::printf("  report: %s\n", json.c_str());
  return r.valid;
}

}  // namespace

int main(int argc, char** argv) {
  std::string which = "all";
  double hs = 0.012, hw = 0.04;
  int layers = 10;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--hs" && i + 1 < argc) hs = std::atof(argv[++i]);
    else if (a == "--hw" && i + 1 < argc) hw = std::atof(argv[++i]);
    else if (a == "--layers" && i + 1 < argc) layers = std::atoi(argv[++i]);
    else if (a == "sphere" || a == "m6" || a == "all") which = a;
    else if (a.rfind("--benchmark_", 0) == 0) continue;  // run.sh passes Google Benchmark flags
    else {
      std::fprintf(stderr, "usage: %s [sphere|m6|all] [--hs H] [--hw H] [--layers N]\n", argv[0]);
      return 2;
    }
  }
  log::set_level(LogLevel::Warning);
  const std::string dir = env_or("LAMINA_BENCH_DIR", "/tmp");
  const std::string cases = env_or("LAMINA_BENCH_CASES", (fs::path(__FILE__).parent_path() / "cases").string());
  bool ok = true;
  try {
    if (which != "m6") {
      Case c = sphere_case(cases, dir, hs, layers);
      const Index wall = wall_triangles(c.mesh, c.options.wall_tags);
      if (wall < 30000) std::printf("note: %d wall triangles, fewer than the 30k asked for\n", static_cast<int>(wall));
      ok = run_case(c, dir) && ok;
    }
    if (which != "sphere") {
      Case c = m6_case(cases, dir, hw, layers);
      ok = run_case(c, dir) && ok;
    }
  } catch (const Error& e) {
    std::fprintf(stderr, "layers_bench: %s\n", e.what());
    return 1;
  }
  return ok ? 0 : 1;
}
