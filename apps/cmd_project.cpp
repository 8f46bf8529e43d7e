// lamina project MESH --cad MODEL [-o OUT]: moves every surface vertex onto
// its CAD entity with the reinsertion operator (adapt/reproject.hpp).
#include <exception>
#include <iostream>

#include <mpi.h>

#include "adapt/reproject.hpp"
#include "coupling/reproject.hpp"
#include "distributed.hpp"
#include "model.hpp"
#include "base/log.hpp"
#include "cli.hpp"
#include "layers/remove.hpp"
#include "layers/run.hpp"
#include "io/file.hpp"
#include "io/mesh_io.hpp"
#include "mesh/check.hpp"
#include "plex/plex.hpp"

namespace lamina::cli {

int cmd_project(const Context& ctx, const std::vector<std::string>& argv);

namespace {

const CommandRegistration kProject{"project", "MESH --cad MODEL [-o OUT]  move boundary vertices onto the CAD model",
                                   cmd_project, true};

const char* kProjectUsage =
    "usage: lamina project MESH --cad MODEL [-o OUT] [--map gmsh|nearest]\n"
    "\n"
    "Moves every boundary vertex of MESH onto the model with the point\n"
    "reinsertion operator: surface vertices onto the face of their tag, ridge\n"
    "vertices onto their curve (when the model has one), corners stay. Works\n"
    "through thin boundary layers: cells in the way are removed by the move.\n"
    "Prints the largest distance to the model before and after and how many\n"
    "moves were declined and why. Exit 1 if the result is invalid (never\n"
    "expected: declined moves leave the mesh untouched).\n"
    "\n"
    "Under mpiexec -n P the mesh is read on rank 0 and distributed (DMPlex);\n"
    "each rank moves the vertices of its partition interior, the interface\n"
    "frozen, then the interface moves and the rest is moved, in rounds until\n"
    "no vertex off the model is left (frozen or declined) or two rounds move\n"
    "nothing. Rank 0 gathers, checks and writes the result (tets only: prism\n"
    "and pyramid records of the input are not carried).\n"
    "\n"
    "MODEL: .stp/.step, .igs/.iges, .brep/.brp (OpenCASCADE), or a mesh\n"
    "(.msh, .mesh, .meshb) whose boundary triangles are the piecewise-linear\n"
    "model (tags must match MESH's).\n"
    "\n"
    "options:\n"
    "  --cad MODEL            the model (required)\n"
    "  -o, --output OUT       write the projected mesh (.msh .mesh .meshb .vtu .h5)\n"
    "  --map gmsh|nearest     mesh tags to CAD faces: gmsh entity tags (default,\n"
    "                         when gmsh meshed the same model) or nearest face\n"
    "  --map-tolerance REL    a tag maps when its vertices are within REL x the\n"
    "                         mesh's bounding-box diagonal of the face (default\n"
    "                         1e-2: the mesh is off the model before projection)\n"
    "  --passes N             passes over declined vertices (default 5)\n"
    "  --substeps K           retry a declined move in K steps (default 4, 1: off)\n"
    "  --feature-angle DEG    dihedral angle making a ridge (default 40)\n"
    "  --binary               write .msh as binary\n"
    "  -h, --help             this help\n";

ReprojectOptions project_options(const Args& args) {
  ReprojectOptions o;
  if (args.has("--passes")) o.max_passes = parse_int(args.get("--passes"), "--passes", 1, 1000);
  if (args.has("--substeps")) o.substeps = parse_int(args.get("--substeps"), "--substeps", 1, 1000);
  if (args.has("--feature-angle")) {
    o.classify_options.feature_angle_deg = parse_double(args.get("--feature-angle"), "--feature-angle");
    if (!(o.classify_options.feature_angle_deg > 0 && o.classify_options.feature_angle_deg < 180))
      throw UsageError("--feature-angle must be in (0, 180)");
  }
  return o;
}

// Under mpiexec: distribute, reproject in rounds, gather on rank 0, check
// and write there. Every rank returns rank 0's status.
int project_distributed(const Context& ctx, const Args& args, const ReprojectOptions& options,
                        const geom::Geometry& model, const Mesh& whole, const std::vector<int>& tet2layer) {
  if (ctx.rank == 0 && !whole.hybrids.empty())
    log::warning(whole.hybrids.size(), " prism/pyramid records of the input are not carried under mpiexec: the output is tets");
  DM dm = distribute_mesh(whole, tet2layer), out = nullptr;
  coupling::DistributedReprojectReport r;
  const PetscErrorCode ierr = coupling::reproject_distributed(dm, model, options, &out, &r);
  DMDestroy(&dm);
  petsc_check(ierr, "the distributed reprojection");
  Mesh m;
  std::vector<int> layers;
  const PetscErrorCode gathered = plex::dmplex_to_mesh(out, &m, &layers);
  DMDestroy(&out);
  petsc_check(gathered, "dmplex_to_mesh");
  return status_from_root(ctx, [&] {
    m.region_names = whole.region_names;
    m.surface_names = whole.surface_names;
    m.curve_names = whole.curve_names;
    std::cout << "distributed over " << ctx.size << " ranks\n" << r.summary();
    const ValidityReport v = check_mesh(m);
    if (!v.ok()) std::cout << "the projected mesh is INVALID:\n" << v.summary();
    if (args.has("--output")) write_any(m, args.get("--output"), args.has("--binary"), {}, layers.empty() ? nullptr : &layers);
    return v.ok() ? kExitOk : kExitInvalid;
  });
}

}  // namespace

int cmd_project(const Context& ctx, const std::vector<std::string>& argv) {
  const Args args = parse_args(argv, {{"--cad", true, ""},
                                      {"--output", true, "-o"},
                                      {"--map", true, ""},
                                      {"--map-tolerance", true, ""},
                                      {"--passes", true, ""},
                                      {"--substeps", true, ""},
                                      {"--feature-angle", true, ""},
                                      {"--binary", false, ""}});
  if (args.help) {
    if (ctx.rank == 0) std::cout << kProjectUsage;
    return kExitOk;
  }
  expect_positional(args, 1, "MESH");
  if (!args.has("--cad")) throw UsageError("missing --cad MODEL");
  const std::string map_mode = map_mode_option(args);
  const ReprojectOptions options = project_options(args);
  double map_tolerance = 1e-2;
  if (args.has("--map-tolerance")) {
    map_tolerance = parse_double(args.get("--map-tolerance"), "--map-tolerance");
    if (!(map_tolerance > 0)) throw UsageError("--map-tolerance must be positive");
  }
  std::vector<int> tet2layer;
  Mesh m;
  on_root(ctx, [&] {
    if (args.has("--output")) io::check_writable(args.get("--output"));
    m = read_any(args.positional[0], &tet2layer);
  });
  const Model model = load_model(ctx, m, args.get("--cad"), map_mode, map_tolerance);
  if (ctx.size > 1) return project_distributed(ctx, args, options, *model.view, m, tet2layer);
  const LayerIndexByVertices old_layers(m, tet2layer);
  const ReprojectReport r = reproject_surface(m, *model.view, options);
  std::cout << "largest distance to the model: before " << r.before.max << ", after " << r.after.max << "\n";
  std::cout << "declined moves: " << r.final_status.declined();
  for (int s = 1; s < kNumStatus; ++s)
    if (r.final_status.counts[s] > 0) std::cout << ", " << to_string(static_cast<Status>(s)) << " " << r.final_status.counts[s];
  std::cout << "\n" << r.summary();
  if (r.after.worst_vertex != kInvalid) {
    const Vec3 p = m.point(r.after.worst_vertex);
    log::info("farthest vertex after: ", r.after.worst_vertex, " at (", p[0], ", ", p[1], ", ", p[2], "), class ",
              static_cast<int>(m.vert2class[r.after.worst_vertex]), ", distance ", r.after.max);
  }
  for (Index v : r.declined_vertices) {
    const Vec3 p = m.point(v);
    log::debug("declined: vertex ", v, " at (", p[0], ", ", p[1], ", ", p[2], "), class ",
               static_cast<int>(m.vert2class[v]));
  }
  const ValidityReport v = check_mesh(m);
  if (!v.ok()) std::cout << "the projected mesh is INVALID:\n" << v.summary();
  if (args.has("--output")) {
    // The layer index goes on for the tets the moves kept (cavities re-mesh
    // the others: they lose it).
    const std::vector<int> layers = old_layers.after(m);
    const std::vector<Index> old2new = m.compact();  // drop the vertices the moves removed
    const std::vector<int> compacted = compacted_layers(layers, old2new, m.num_tet_slots());
    write_any(m, args.get("--output"), args.has("--binary"), {}, old_layers.empty() ? nullptr : &compacted);
  }
  return v.ok() ? kExitOk : kExitInvalid;
}

}  // namespace lamina::cli
