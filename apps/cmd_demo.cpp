// lamina demo -o DIR: the default job on the built-in sphere-in-box case:
// generate, check, print the report, write DIR/sphere.msh and DIR/sphere.vtu.
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "base/error.hpp"
#include "base/log.hpp"
#include "cli.hpp"
#include "mesh/generate.hpp"
#include "report.hpp"

namespace lamina::cli {
namespace {

const char* kDemoUsage =
    "usage: lamina demo -o DIR [--n N] [--json]\n"
    "\n"
    "The default job: generates the built-in curved-wall case (a sphere of\n"
    "radius 0.5 in the box [-2, 2]^3), checks it, prints its report and writes\n"
    "DIR/sphere.msh and DIR/sphere.vtu (with quality cell data). Exit status 1\n"
    "when the mesh is invalid.\n"
    "\n"
    "options:\n"
    "  -o, --output DIR  output directory (created if missing)\n"
    "  --n N             resolution, cells across the box (4..400, default 12)\n"
    "  --json            print the report as JSON\n"
    "  -h, --help        this help\n";

void make_directory(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0777) == 0 || errno == EEXIST) {
    struct stat st {};
    if (::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return;
    throw_error(dir, ": exists and is not a directory");
  }
  throw_error(dir, ": cannot create directory: ", std::strerror(errno));
}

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
  return kExitOk;
}

}  // namespace lamina::cli
