// lamina convert IN OUT [--binary]: formats by extension.
#include <iostream>

#include "base/log.hpp"
#include "cli.hpp"
#include "layers/run.hpp"
#include "io/file.hpp"

namespace lamina::cli {
namespace {

const char* kConvertUsage =
    "usage: lamina convert IN OUT [--binary]\n"
    "\n"
    "Converts a mesh between formats, chosen by extension:\n"
    "  .msh (Gmsh 4.1; reads 2.2 too)   .mesh / .meshb (INRIA/Gamma)\n"
    "  .h5 (DMPlex HDF5 + .xmf)         .vtu (VTK XML, write only, with quality)\n"
    "\n"
    "options:\n"
    "  --binary    write .msh as binary\n"
    "  -h, --help  this help\n";

}  // namespace

int cmd_convert(const Context& ctx, const std::vector<std::string>& argv) {
  const Args args = parse_args(argv, {{"--binary", false, ""}});
  if (args.help) {
    std::cout << kConvertUsage;
    return kExitOk;
  }
  expect_positional(args, 2, "IN OUT");
  const std::string& in = args.positional[0];
  const std::string& out = args.positional[1];
  const bool binary = args.has("--binary");
  if (binary && io::extension(out) != ".msh") throw UsageError("--binary applies to .msh output only");
  io::check_writable(out);
  if (io::extension(in) == ".vtu") throw UsageError("cannot read '" + in + "': .vtu is write-only");
  std::vector<int> tet2layer;  // a .msh's layer index goes on to a .msh (and a .vtu)
  const Mesh m = read_any(in, &tet2layer);
  log::info("read ", in, ": ", m.num_verts(), " vertices, ", m.num_live_tets(), " tets, ", m.num_tris(),
            " triangles");
  if (tet2layer.empty()) write_any(m, out, binary);
  else write_any(m, out, binary, {{"layer", layer_cell_data(m, tet2layer)}}, &tet2layer);
  return kExitOk;
}

}  // namespace lamina::cli
