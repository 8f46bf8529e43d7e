// lamina info MESH [--json]: counts by element type and tag, bounding box,
// validity report and quality summary (serial or under mpiexec).
#include <iostream>

#include "cli.hpp"
#include "distributed.hpp"
#include "report.hpp"

namespace lamina::cli {
namespace {

const char* kInfoUsage =
    "usage: lamina info MESH [--json]\n"
    "\n"
    "Prints counts by element type (tets, prisms, pyramids, triangles, quads,\n"
    "edges) and by tag with names, the bounding box, the validity report and a\n"
    "quality summary (mean ratio, dihedral angles, aspect ratio; per region).\n"
    "MESH: .msh, .mesh, .meshb or .h5. Under mpiexec the mesh is distributed and\n"
    "each rank checks its part.\n"
    "\n"
    "options:\n"
    "  --json      machine-readable output\n"
    "  -h, --help  this help\n";

}  // namespace

int cmd_info(const Context& ctx, const std::vector<std::string>& argv) {
  const Args args = parse_args(argv, {{"--json", false, ""}});
  if (args.help) {
    if (ctx.rank == 0) std::cout << kInfoUsage;
    return kExitOk;
  }
  expect_positional(args, 1, "MESH");
  const std::string& path = args.positional[0];
  const MeshInfo info = ctx.size > 1 ? distributed_info(ctx, path, true) : mesh_info(read_any(path), path);
  if (ctx.rank != 0) return kExitOk;
  if (args.has("--json"))
    print_info_json(info, std::cout);
  else
    print_info_text(info, std::cout);
  return kExitOk;
}

}  // namespace lamina::cli
