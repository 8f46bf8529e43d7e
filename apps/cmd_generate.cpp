// lamina generate box|sphere ... -o OUT: the built-in meshes.
#include <iostream>

#include "base/log.hpp"
#include "cli.hpp"
#include "mesh/generate.hpp"

namespace lamina::cli {
namespace {

const char* kGenerateUsage =
    "usage: lamina generate box --n N [--lower x,y,z --upper x,y,z] -o OUT\n"
    "       lamina generate sphere [--n N --radius R --half-width W] -o OUT\n"
    "\n"
    "box:    N x N x N cubes over [lower, upper] (default [0,1]^3), 6 tets per\n"
    "        cube, boundary tags 1..6 = xmin xmax ymin ymax zmin zmax.\n"
    "sphere: a sphere of radius R (default 0.5, tag 7 \"sphere\") inside the box\n"
    "        [-W, W]^3 (default W = 2, tags 1..6), N cells across (default 12).\n"
    "OUT: .msh, .mesh, .meshb, .vtu or .h5.\n"
    "\n"
    "options:\n"
    "  --n N           resolution (box: 1..400, sphere: 4..400)\n"
    "  --lower x,y,z   box corner (box only)\n"
    "  --upper x,y,z   box corner (box only)\n"
    "  --radius R      sphere radius (sphere only)\n"
    "  --half-width W  half width of the box around the sphere (sphere only)\n"
    "  --binary        write .msh as binary\n"
    "  -o, --output OUT\n"
    "  -h, --help      this help\n";

Mesh make_box(const Args& args) {
  if (args.has("--radius") || args.has("--half-width"))
    throw UsageError("--radius and --half-width apply to 'generate sphere' only");
  if (!args.has("--n")) throw UsageError("'generate box' needs --n N");
  const int n = parse_int(args.get("--n"), "--n", 1, 400);
  const Vec3 lower = args.has("--lower") ? parse_vec3(args.get("--lower"), "--lower") : Vec3{0, 0, 0};
  const Vec3 upper = args.has("--upper") ? parse_vec3(args.get("--upper"), "--upper") : Vec3{1, 1, 1};
  for (int d = 0; d < 3; ++d)
    if (!(upper[d] > lower[d])) throw UsageError("--upper must be greater than --lower in every coordinate");
  log::info("generating box: ", n, "^3 cubes, ", 6LL * n * n * n, " tets");
  return generate_box(n, lower, upper);
}

Mesh make_sphere(const Args& args) {
  if (args.has("--lower") || args.has("--upper"))
    throw UsageError("--lower and --upper apply to 'generate box' only");
  SphereCaseOptions options;
  if (args.has("--n")) options.n = parse_int(args.get("--n"), "--n", 4, 400);
  if (args.has("--radius")) options.radius = parse_double(args.get("--radius"), "--radius");
  if (args.has("--half-width")) options.half_width = parse_double(args.get("--half-width"), "--half-width");
  if (!(options.radius > 0)) throw UsageError("--radius must be positive");
  if (!(options.half_width > options.radius)) throw UsageError("--half-width must be greater than --radius");
  log::info("generating sphere in box: radius ", options.radius, ", half width ", options.half_width, ", n ",
            options.n);
  return generate_sphere_in_box(options);
}

}  // namespace

int cmd_generate(const Context& ctx, const std::vector<std::string>& argv) {
  const Args args = parse_args(argv, {{"--n", true, ""},
                                      {"--lower", true, ""},
                                      {"--upper", true, ""},
                                      {"--radius", true, ""},
                                      {"--half-width", true, ""},
                                      {"--binary", false, ""},
                                      {"--output", true, "-o"}});
  if (args.help) {
    std::cout << kGenerateUsage;
    return kExitOk;
  }
  expect_positional(args, 1, "box or sphere");
  const std::string& kind = args.positional[0];
  if (kind != "box" && kind != "sphere") throw UsageError("unknown mesh '" + kind + "' (box or sphere)");
  if (!args.has("--output")) throw UsageError("missing -o OUT");
  const Mesh m = kind == "box" ? make_box(args) : make_sphere(args);
  write_any(m, args.get("--output"), args.has("--binary"));
  return kExitOk;
}

}  // namespace lamina::cli
