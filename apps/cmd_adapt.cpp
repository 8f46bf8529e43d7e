// lamina adapt MESH --metric M -o OUT: metric-based adaptation with the local
// operators (adapt/metric_adapt.hpp).
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>

#include "adapt/analytic_metric.hpp"
#include "adapt/metric_adapt.hpp"
#include "base/log.hpp"
#include "cli.hpp"
#include "coupling/adapt.hpp"
#include "coupling/transfer.hpp"
#include "distributed.hpp"
#include "io/file.hpp"
#include "io/sol.hpp"
#include "plex/plex.hpp"
#include "mesh/check.hpp"
#include "model.hpp"

namespace lamina::cli {

int cmd_adapt(const Context& ctx, const std::vector<std::string>& argv);

namespace {

const CommandRegistration kAdapt{"adapt", "MESH --metric M -o OUT  adapt the mesh to a metric field", cmd_adapt,
                                 true};

const char* kAdaptUsage =
    "usage: lamina adapt MESH --metric M -o OUT [--cad MODEL] [--passes N]\n"
    "                    [--h0 H] [--stage S] [--metric-out F.solb] [--report R.json]\n"
    "\n"
    "Adapts MESH so that its edges have unit length in the metric M, by edge\n"
    "splits (the point inserter on the edge's shell, boundary edges re-fanned on\n"
    "their surface or ridge), edge collapses, swaps and smoothing, each applied\n"
    "only when the mesh stays valid. Boundary tags, feature edges, ridge and\n"
    "corner vertices are kept. With --cad, new boundary points go onto the\n"
    "model. Prints the UGAWG measures (edges of metric length in [1/sqrt2,\n"
    "sqrt2], metric mean ratio) before, after each pass and at the end. Exit 1\n"
    "if the result is invalid (never expected).\n"
    "\n"
    "Under mpiexec -n P the mesh is read on rank 0 and distributed (DMPlex);\n"
    "each rank adapts its partition interior, the interface frozen, then the\n"
    "interface moves and the rest is adapted, in rounds (--rounds); rank 0\n"
    "gathers, measures, checks and writes the result. A metric file goes to\n"
    "every rank with the input mesh, which each rank holds whole to\n"
    "interpolate it wherever a vertex is made or moved.\n"
    "\n"
    "M: uniform, linear, polar-1, polar-2 (the UGAWG benchmark's analytic\n"
    "metrics, evaluated at every vertex each pass), or a .sol/.solb file on\n"
    "MESH's vertices: a symmetric matrix field, or a scalar size field (an\n"
    "isotropic metric); new vertices get log-Euclidean interpolation.\n"
    "\n"
    "options:\n"
    "  --metric M            the metric (required)\n"
    "  -o, --output OUT      the adapted mesh (.msh .mesh .meshb .vtu .h5)\n"
    "  --h0 H                the analytic metrics' smallest size (default 0.001;\n"
    "                        uniform: the size)\n"
    "  --cad MODEL           project new boundary points (.step .iges .brep, or a\n"
    "                        discrete model .msh .mesh .meshb)\n"
    "  --map gmsh|nearest    mesh tags to CAD faces (default gmsh)\n"
    "  --passes N            at most N passes (default 12); passes end earlier\n"
    "                        when one changes fewer than 0.2 % of the vertices\n"
    "  --stage S             first adapt to the metric S times coarser, when it\n"
    "                        asks for more than S^3 times the tets (default 3;\n"
    "                        1: straight to the metric; serial runs)\n"
    "  --rounds R            under mpiexec: rounds of the interface (default 6)\n"
    "  --metric-out F        write the metric on the adapted mesh (.sol .solb)\n"
    "  --report R.json       write the measures and the passes as JSON\n"
    "  --binary              write .msh as binary\n"
    "  -h, --help            this help\n";

// The metric field of a .sol/.solb file on m's vertices: its first
// symmetric-matrix field, else its first scalar field as sizes.
std::vector<double> read_metric_file(const std::string& path, const Mesh& m) {
  const std::vector<io::SolField> fields = io::read_sol(path);
  for (const auto& f : fields)
    if (f.type == io::SolType::SymMatrix) {
      if (f.num_verts() != m.num_verts())
        throw_error(path, ": the metric has ", f.num_verts(), " vertices, the mesh ", m.num_verts());
      return f.values;
    }
  for (const auto& f : fields)
    if (f.type == io::SolType::Scalar) {
      if (f.num_verts() != m.num_verts())
        throw_error(path, ": the size field has ", f.num_verts(), " vertices, the mesh ", m.num_verts());
      std::vector<double> out(6 * static_cast<std::size_t>(m.num_verts()));
      for (Index v = 0; v < m.num_verts(); ++v) {
        const double h = f.values[v];
        if (!(h > 0 && std::isfinite(h))) throw_error(path, ": vertex ", v + 1, ": size ", h, " is not positive");
        set_metric(out, v, isotropic_metric(h));
      }
      return out;
    }
  throw_error(path, ": no symmetric-matrix or scalar field on the vertices");
}

// Writes the mesh, the metric on it and the report (rank 0).
void write_outputs(const Args& args, const Mesh& m, const std::vector<double>& field, const MetricAdaptReport& r);

// Under mpiexec, the metric file read on rank 0 (with the mesh) goes to
// every rank with the mesh as its background (coupling::background_metric).
void use_metric_file(const Context& ctx, const std::string& path, const Mesh& whole, MetricAdaptOptions* o) {
  std::vector<double> field;
  on_root(ctx, [&] {
    field = read_metric_file(path, whole);
    check_metric_field(whole, field, path);
  });
  Mesh background = ctx.rank == 0 ? whole : Mesh();
  petsc_check(plex::broadcast_mesh(PETSC_COMM_WORLD, &background), "broadcast_mesh");
  petsc_check(plex::broadcast_field(PETSC_COMM_WORLD, &field), "broadcast_field");
  o->metric_function = coupling::background_metric(std::move(background), std::move(field));
}

// Under mpiexec: distribute, adapt in rounds, gather on rank 0, measure,
// check and write there. Every rank returns rank 0's status.
int adapt_distributed_cli(const Context& ctx, const Args& args, MetricAdaptOptions o, const Mesh& whole) {
  const int rounds = args.has("--rounds") ? parse_int(args.get("--rounds"), "--rounds", 2, 100) : 6;
  DM dm = distribute_mesh(whole, {}), out = nullptr;
  coupling::DistributedAdaptReport dr;
  o.on_pass = nullptr;
  const auto start = std::chrono::steady_clock::now();
  const PetscErrorCode ierr = coupling::adapt_distributed(dm, o, rounds, &out, &dr);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  DMDestroy(&dm);
  petsc_check(ierr, "the distributed adaptation");
  Mesh m;
  const PetscErrorCode gathered = plex::dmplex_to_mesh(out, &m, nullptr);
  DMDestroy(&out);
  petsc_check(gathered, "dmplex_to_mesh");
  return status_from_root(ctx, [&] {
    m.region_names = whole.region_names;
    m.surface_names = whole.surface_names;
    MetricAdaptReport r;
    r.before = measure_in_metric(whole, sample_metric(whole, o.metric_function));
    const std::vector<double> field = sample_metric(m, o.metric_function);
    r.after = measure_in_metric(m, field);
    r.seconds = seconds;
    std::cout << "distributed over " << ctx.size << " ranks\n" << dr.summary() << r.summary();
    const ValidityReport v = check_mesh(m);
    if (!v.ok()) std::cout << "the adapted mesh is INVALID:\n" << v.summary();
    write_outputs(args, m, field, r);
    return v.ok() ? kExitOk : kExitInvalid;
  });
}

void write_report(const MetricAdaptReport& r, const std::string& path) {
  std::ostringstream json;
  write_metric_adapt_json(r, json);
  io::write_text_file(path, json.str());
  log::info("wrote ", path);
}

void write_outputs(const Args& args, const Mesh& m, const std::vector<double>& field, const MetricAdaptReport& r) {
  write_any(m, args.get("--output"), args.has("--binary"));
  if (args.has("--metric-out")) io::write_sol({io::SolField{io::SolType::SymMatrix, field}}, args.get("--metric-out"));
  if (args.has("--report")) write_report(r, args.get("--report"));
}

}  // namespace

int cmd_adapt(const Context& ctx, const std::vector<std::string>& argv) {
  const Args args = parse_args(argv, {{"--metric", true, ""},
                                      {"--output", true, "-o"},
                                      {"--h0", true, ""},
                                      {"--cad", true, ""},
                                      {"--map", true, ""},
                                      {"--passes", true, ""},
                                      {"--rounds", true, ""},
                                      {"--stage", true, ""},
                                      {"--metric-out", true, ""},
                                      {"--report", true, ""},
                                      {"--binary", false, ""}});
  if (args.help) {
    if (ctx.rank == 0) std::cout << kAdaptUsage;
    return kExitOk;
  }
  expect_positional(args, 1, "MESH");
  if (!args.has("--metric")) throw UsageError("missing --metric M");
  if (!args.has("--output")) throw UsageError("missing -o OUT");
  const std::string map_mode = map_mode_option(args);
  MetricAdaptOptions o;
  if (args.has("--passes")) o.max_passes = parse_int(args.get("--passes"), "--passes", 1, 1000);
  if (args.has("--stage")) {
    o.stage_scale = parse_double(args.get("--stage"), "--stage");
    if (!(o.stage_scale >= 1 && o.stage_scale <= 100)) throw UsageError("--stage must be in [1, 100]");
  }
  AnalyticMetricSpec spec;
  const std::string metric = args.get("--metric");
  const bool analytic = parse_analytic_metric(metric, &spec.kind);
  if (args.has("--h0")) {
    if (!analytic) throw UsageError("--h0 is for the analytic metrics, not a metric file");
    spec.h0 = parse_double(args.get("--h0"), "--h0");
    if (!(spec.h0 > 0 && spec.h0 <= 1)) throw UsageError("--h0 must be in (0, 1]");
  }
  const std::string ext = io::extension(metric);
  if (!analytic && ext != ".sol" && ext != ".solb")
    throw UsageError("--metric must be uniform, linear, polar-1, polar-2 or a .sol/.solb file, not '" + metric + "'");
  if (ctx.size == 1 && args.has("--rounds")) throw UsageError("--rounds is for runs under mpiexec");
  std::vector<int> tet2layer;
  Mesh m;
  on_root(ctx, [&] {
    for (const char* out : {"--output", "--metric-out", "--report"})
      if (args.has(out)) io::check_writable(args.get(out));
    m = read_any(args.positional[0], &tet2layer);
    if (!tet2layer.empty() || !m.hybrids.empty()) {
      log::warning("the adaptation re-meshes boundary layers: the layer index and prism records are dropped"
                   " (rebuild the layers with lamina layers)");
      m.hybrids.clear();
    }
  });
  if (analytic) o.metric_function = [spec](const Vec3& p) { return spec.at(p); };
  Model model;
  if (args.has("--cad")) {
    model = load_model(ctx, m, args.get("--cad"), map_mode, 1e-2);
    o.geometry = model.view;
  }
  if (ctx.size > 1) {
    if (!analytic) use_metric_file(ctx, metric, m, &o);
    return adapt_distributed_cli(ctx, args, o, m);
  }
  std::vector<double> field = analytic ? evaluate_metric(m, spec) : read_metric_file(metric, m);
  o.on_pass = [](int pass, const MetricMeasures& x) {
    log::info("pass ", pass + 1, ": ", x.verts, " vertices, ", x.tets, " tets, ", 100 * x.in_range,
              " % of edges in range, quality min ", x.min_quality);
  };
  const MetricAdaptReport r = adapt_to_metric(m, field, o, analytic ? std::string(to_string(spec.kind)) : metric);
  std::cout << r.summary();
  const ValidityReport v = check_mesh(m);
  if (!v.ok()) std::cout << "the adapted mesh is INVALID:\n" << v.summary();
  write_outputs(args, m, field, r);
  return v.ok() ? kExitOk : kExitInvalid;
}

}  // namespace lamina::cli
