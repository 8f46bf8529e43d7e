// lamina demo -o DIR: the default job on the built-in sphere-in-box case:
// generate, check, print the report, write DIR/sphere.msh and DIR/sphere.vtu.
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <iostream>
#include <sstream>

#include "base/error.hpp"
#include "base/log.hpp"
#include "cli.hpp"
#include "io/file.hpp"
#include "layers/run.hpp"
#include "mesh/generate.hpp"
#include "report.hpp"

namespace lamina::cli {
namespace {

const char* kDemoUsage =
    "usage: lamina demo -o DIR [--n N] [--json]\n"
    "\n"
    "The default job: generates the built-in curved-wall case (a sphere of\n"
    "radius 0.5 in the box [-2, 2]^3), checks it, prints its report and writes\n"
    "DIR/sphere.msh and DIR/sphere.vtu (with quality cell data); then inserts\n"
    "8 boundary layers on the sphere (first height 2e-3, growth 1.2) and writes\n"
    "DIR/layers.msh (prisms and tets), DIR/layers.vtu (cell data: layer index,\n"
    "quality) and DIR/layers.json (the layer report). Exit status 1 when a mesh\n"
    "is invalid.\n"
    "\n"
    "options:\n"
    "  -o, --output DIR  output directory (created if missing)\n"
    "  --n N             resolution, cells across the box (4..400, default 12)\n"
    "  --json            print the report as JSON\n"
    "  -h, --help        this help\n";

}  // namespace

int cmd_demo(const Context& ctx, const std::vector<std::string>& argv) {
  const Args args = parse_args(argv, {{"--output", true, "-o"}, {"--n", true, ""}, {"--json", false, ""}});
  if (args.help) {
    std::cout << kDemoUsage;
    return kExitOk;
  }
  expect_positional(args, 0, "no arguments");
  if (!args.has("--output")) throw UsageError("missing -o DIR");
  SphereCaseOptions options;
  if (args.has("--n")) options.n = parse_int(args.get("--n"), "--n", 4, 400);
  const std::string dir = args.get("--output");
  make_directory(dir);
  log::info("generating the sphere-in-box case (n = ", options.n, ")");
  const Mesh m = generate_sphere_in_box(options);
  log::info("checking and measuring");
  const MeshInfo info = mesh_info(m, "built-in sphere-in-box");
  if (args.has("--json"))
    print_info_json(info, std::cout);
  else
    print_info_text(info, std::cout);
  write_any(m, dir + "/sphere.msh");
  write_any(m, dir + "/sphere.vtu");
  if (!info.valid) {
    log::error("the built-in mesh is invalid");
    return kExitInvalid;
  }
  Mesh layered = m;
  LayerOptions lo;
  lo.wall_tags = {7};
  lo.layers = 8;
  lo.first_height = 2e-3;
  lo.growth = 1.2;
  log::info("boundary layers on the sphere: ", lo.layers, " layers, first height ", lo.first_height);
  const LayerRun run = build_layers(layered, lo, true);
  const auto& cov = run.report.coverage.at(7);
  std::cout << "layers: " << run.report.per_layer.size() << " layers, full coverage on " << 100.0 * cov.full_fraction
            << "% of the " << cov.faces << " wall faces, first height reached/requested "
            << run.report.first_height_ratio.min << ".." << run.report.first_height_ratio.max << ", mesh "
            << (run.report.valid ? "valid" : "INVALID") << ", " << run.report.seconds << " s\n";
  write_any(layered, dir + "/layers.msh", false, {}, &run.tet2layer);
  write_any(layered, dir + "/layers.vtu", false, {{"layer", layer_cell_data(layered, run.tet2layer)}});
  std::ostringstream json;
  write_layer_report_json(run.report, json);
  io::write_text_file(dir + "/layers.json", json.str());
  return run.report.valid ? kExitOk : kExitInvalid;
}

}  // namespace lamina::cli
