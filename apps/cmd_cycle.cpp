// lamina demo cycle -o DIR: the solver coupling on the built-in sphere case
// (coupling/cycle.hpp), with an analytic field standing in for the solver.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "base/log.hpp"
#include "cli.hpp"
#include "coupling/cycle.hpp"
#include "geometry/analytic.hpp"
#include "io/sol.hpp"
#include "layers/run.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"

namespace lamina::cli {

int cmd_demo_cycle(const Context& ctx, const std::vector<std::string>& argv);

namespace {

const CommandRegistration kDemoCycle{"demo cycle", "-o DIR  adaptation cycles with layers on the sphere case",
                                     cmd_demo_cycle};

const char* kCycleUsage =
    "usage: lamina demo cycle -o DIR [--cycles K] [--complexity N] [--layers L]\n"
    "\n"
    "The solver coupling on the built-in sphere-in-box case, with the field\n"
    "u = tanh((r - 0.8) / 0.15) + 0.1 x standing in for the solver's solution\n"
    "(a shear layer round the sphere). Boundary layers are built on the sphere,\n"
    "then each cycle: the solver \"solves\" (u at the vertices), the metric comes\n"
    "from u's Hessians (multiscale, complexity N), the old layers come off, the\n"
    "mesh is adapted with new wall points on the sphere, every boundary vertex\n"
    "is put on the model, the layers are built again and u is transferred to\n"
    "the new mesh; the transferred u is compared with the next solve.\n"
    "Writes DIR/cycle_K.msh (tets with the layer index) and DIR/cycle_K.solb\n"
    "(the transferred u) after cycle K. Exit 1 if a mesh is invalid.\n"
    "\n"
    "options:\n"
    "  -o, --output DIR     output directory (required)\n"
    "  --cycles K           cycles (default 2, at most 20)\n"
    "  --complexity N       the metric's complexity (default 4000)\n"
    "  --layers L           boundary layers (default 5; first height 0.005)\n"
    "  -h, --help           this help\n";

double solution(const Vec3& p) {
  const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
  return std::tanh((r - 0.8) / 0.15) + 0.1 * p[0];
}

std::vector<double> solve(const Mesh& m) {
  std::vector<double> u(m.num_verts());
  for (Index v = 0; v < m.num_verts(); ++v) u[v] = solution(m.point(v));
  return u;
}

}  // namespace

int cmd_demo_cycle(const Context& ctx, const std::vector<std::string>& argv) {
  const Args args = parse_args(argv, {{"--output", true, "-o"}, {"--cycles", true, ""}, {"--complexity", true, ""},
                                      {"--layers", true, ""}});
  if (args.help) {
    std::cout << kCycleUsage;
    return kExitOk;
  }
  expect_positional(args, 0, "no arguments");
  if (!args.has("--output")) throw UsageError("missing -o DIR");
  const int cycles = args.has("--cycles") ? parse_int(args.get("--cycles"), "--cycles", 1, 20) : 2;
  const int layers = args.has("--layers") ? parse_int(args.get("--layers"), "--layers", 0, 50) : 5;
  double complexity = 4000;
  if (args.has("--complexity")) {
    complexity = parse_double(args.get("--complexity"), "--complexity");
    if (!(complexity >= 100 && complexity <= 1e7)) throw UsageError("--complexity must be in [100, 1e7]");
  }
  const std::string dir = args.get("--output");
  make_directory(dir);
  const SphereCaseOptions sphere{0.5, 2.0, 10};
  const geom::AnalyticGeometry model = geom::sphere_in_box_model(sphere);
  coupling::CycleOptions o;
  o.geometry = &model;
  o.metric.complexity = complexity;
  o.metric.h_min = 0.01;
  o.layers.layers = layers;
  o.layers.first_height = 5e-3;
  o.layers.wall_tags = {7};
  coupling::CycleState s;
  s.mesh = generate_sphere_in_box(sphere);
  if (layers > 0) s.tet2layer = build_layers(s.mesh, o.layers, false).tet2layer;
  s.components = {1};
  s.fields = {solve(s.mesh)};
  bool valid = true;
  for (int k = 1; k <= cycles && valid; ++k) {
    log::info("cycle ", k, " of ", cycles);
    const std::vector<double> u = solve(s.mesh);  // the solver's step
    s.fields = {u};
    const coupling::CycleReport r = coupling::run_cycle(s, u, o);
    const std::vector<double> fresh = solve(s.mesh);
    double err = 0;
    for (Index v = 0; v < s.mesh.num_verts(); ++v) err = std::max(err, std::abs(fresh[v] - s.fields[0][v]));
    std::cout << "cycle " << k << ":\n" << r.summary() << "transferred u against the next solve: largest difference "
              << err << "\n";
    const ValidityReport check = check_mesh(s.mesh);
    if (!check.ok()) std::cout << "the mesh is INVALID:\n" << check.summary();
    valid = check.ok() && (layers == 0 || r.layers.valid);
    const std::string stem = dir + "/cycle_" + std::to_string(k);
    write_any(s.mesh, stem + ".msh", false, {}, s.tet2layer.empty() ? nullptr : &s.tet2layer);
    io::write_sol({io::SolField{io::SolType::Scalar, s.fields[0]}}, stem + ".solb");
  }
  (void)ctx;
  return valid ? kExitOk : kExitInvalid;
}

}  // namespace lamina::cli
