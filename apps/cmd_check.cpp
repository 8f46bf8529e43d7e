// lamina check MESH: exit 0 when valid, 1 with the report when not, 2 when
// the file cannot be read (serial or under mpiexec).
#include <iostream>

#include "cli.hpp"
#include "distributed.hpp"
#include "mesh/check.hpp"
#include "report.hpp"

namespace lamina::cli {
namespace {

const char* kCheckUsage =
    "usage: lamina check MESH\n"
    "\n"
    "Checks the mesh (.msh, .mesh, .meshb, .h5): positive tets, symmetric\n"
    "adjacency, faces shared by two tets, boundary triangles outward on one tet\n"
    "face, closed manifold boundary, no unreferenced vertices or duplicate tets.\n"
    "Exit status: 0 valid, 1 invalid (report printed), 2 unreadable file or bad\n"
    "usage. Under mpiexec the mesh is distributed and each rank checks its part.\n"
    "\n"
    "options:\n"
    "  -h, --help  this help\n";

}  // namespace

int cmd_check(const Context& ctx, const std::vector<std::string>& argv) {
  const Args args = parse_args(argv, {});
  if (args.help) {
    if (ctx.rank == 0) std::cout << kCheckUsage;
    return kExitOk;
  }
  expect_positional(args, 1, "MESH");
  const std::string& path = args.positional[0];
  MeshInfo info;
  if (ctx.size > 1) {
    info = distributed_info(ctx, path, false);
  } else {
    const Mesh m = read_any(path);
    info = count_mesh(m);
    const ValidityReport report = check_mesh(m);
    info.valid = report.ok();
    info.problems = static_cast<std::int64_t>(report.num_problems());
    info.validity_summary = report.summary();
  }
  if (ctx.rank != 0) return info.valid ? kExitOk : kExitInvalid;
  if (info.valid) {
    std::cout << path << ": valid (" << info.vertices << " vertices, " << info.simplex_tets << " tets, "
              << info.simplex_triangles << " boundary triangles";
    if (ctx.size > 1) std::cout << ", checked on " << ctx.size << " ranks";
    std::cout << ")\n";
    return kExitOk;
  }
  std::cout << path << ": INVALID: " << info.problems << " problems\n" << info.validity_summary << "\n";
  return kExitInvalid;
}

}  // namespace lamina::cli
