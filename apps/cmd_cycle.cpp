// lamina demo cycle -o DIR: the solver coupling on the built-in sphere case
// (coupling/cycle.hpp), with an analytic field standing in for the solver.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "base/log.hpp"
#include "cli.hpp"
#include "coupling/cycle.hpp"
#include "coupling/plex_cycle.hpp"
#include "distributed.hpp"
#include "geometry/analytic.hpp"
#include "io/sol.hpp"
#include "layers/run.hpp"
#include "mesh/check.hpp"
#include "mesh/generate.hpp"
#include "plex/plex.hpp"

namespace lamina::cli {

int cmd_demo_cycle(const Context& ctx, const std::vector<std::string>& argv);

namespace {

const CommandRegistration kDemoCycle{"demo cycle", "-o DIR  adaptation cycles with layers on the sphere case",
                                     cmd_demo_cycle, true};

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
    "Under mpiexec the mesh is a distributed DMPlex and u a Vec on it, as a\n"
    "PETSc solver holds them (coupling::run_cycle_plex): each cycle gathers\n"
    "them onto rank 0, runs there and distributes the new mesh with u again.\n"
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

// After cycle k: the report, the transferred u against the next solve, the
// check, and the files. True when the mesh (and its layers) are valid.
bool report_cycle(int k, const Mesh& m, const std::vector<int>& tet2layer, const std::vector<double>& u,
                  const coupling::CycleReport& r, bool layers, const std::string& dir) {
  const std::vector<double> fresh = solve(m);
  double err = 0;
  for (Index v = 0; v < m.num_verts(); ++v) err = std::max(err, std::abs(fresh[v] - u[v]));
  std::cout << "cycle " << k << ":\n" << r.summary() << "transferred u against the next solve: largest difference "
            << err << "\n";
  const ValidityReport check = check_mesh(m);
  if (!check.ok()) std::cout << "the mesh is INVALID:\n" << check.summary();
  const std::string stem = dir + "/cycle_" + std::to_string(k);
  write_any(m, stem + ".msh", false, {}, tet2layer.empty() ? nullptr : &tet2layer);
  io::write_sol({io::SolField{io::SolType::Scalar, u}}, stem + ".solb");
  return check.ok() && (!layers || r.layers.valid);
}

// Under mpiexec: the mesh as a distributed DM and u as a Vec on it.
int distributed_cycles(const Context& ctx, const SphereCaseOptions& sphere, const coupling::CycleOptions& o, int cycles,
                       const std::string& dir) {
  Mesh m;
  std::vector<int> tet2layer;
  if (ctx.rank == 0) {
    m = generate_sphere_in_box(sphere);
    if (o.layers.layers > 0) tet2layer = build_layers(m, o.layers, false).tet2layer;
  }
  DM dm = distribute_mesh(m, tet2layer);
  int status = kExitOk;
  for (int k = 1; k <= cycles && status == kExitOk; ++k) {
    on_root(ctx, [&] { log::info("cycle ", k, " of ", cycles, " on ", ctx.size, " ranks"); });
    Vec u = nullptr;  // the solver's step
    PetscErrorCode ierr = plex::create_vertex_field(dm, 1, [](const PetscReal* x, PetscScalar* v) {
      v[0] = solution({x[0], x[1], x[2]});
    }, &u);
    DM next = nullptr;
    std::vector<Vec> moved;
    coupling::CycleReport r;
    if (!ierr) ierr = coupling::run_cycle_plex(dm, {u}, 0, 0, o, &next, &moved, &r);
    VecDestroy(&u);
    DMDestroy(&dm);
    petsc_check(ierr, "the cycle");
    dm = next;
    Mesh g;
    std::vector<int> layer_of;
    std::vector<double> values;
    PetscInt components = 0;
    ierr = plex::dmplex_to_mesh(dm, &g, &layer_of);
    if (!ierr) ierr = plex::gather_vertex_field(dm, moved[0], &components, &values);
    for (Vec& v : moved) VecDestroy(&v);
    if (ierr) DMDestroy(&dm);
    petsc_check(ierr, "gathering the new mesh and u");
    status = status_from_root(ctx, [&] {
      return report_cycle(k, g, layer_of, values, r, o.layers.layers > 0, dir) ? kExitOk : kExitInvalid;
    });
  }
  DMDestroy(&dm);
  return status;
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
  on_root(ctx, [&] { make_directory(dir); });
  const SphereCaseOptions sphere{0.5, 2.0, 10};
  const geom::AnalyticGeometry model = geom::sphere_in_box_model(sphere);
  coupling::CycleOptions o;
  o.geometry = &model;
  o.metric.complexity = complexity;
  o.metric.h_min = 0.01;
  o.layers.layers = layers;
  o.layers.first_height = 5e-3;
  o.layers.wall_tags = {7};
  if (ctx.size > 1) return distributed_cycles(ctx, sphere, o, cycles, dir);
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
    valid = report_cycle(k, s.mesh, s.tet2layer, s.fields[0], r, layers > 0, dir);
  }
  return valid ? kExitOk : kExitInvalid;
}

}  // namespace lamina::cli
