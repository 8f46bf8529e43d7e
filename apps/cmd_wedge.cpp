// lamina demo wedge [-o DIR]: the paper's Fig. 5, the bottom of a box moved
// along its normal by a sine and by a parabola (inward, then outward), one
// reinsertion call per vertex (adapt/wedge.hpp).
#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <iostream>

#include "adapt/wedge.hpp"
#include "base/error.hpp"
#include "base/log.hpp"
#include "cli.hpp"

namespace lamina::cli {

int cmd_demo_wedge(const Context& ctx, const std::vector<std::string>& argv);

namespace {

const CommandRegistration kDemoWedge{"demo wedge", "[-o DIR]  the paper's Fig. 5: a moving bottom removes layers",
                                     cmd_demo_wedge};

const char* kWedgeUsage =
    "usage: lamina demo wedge [-o DIR] [--nx N --ny N --nz N] [--amplitude A]\n"
    "\n"
    "The paper's Fig. 5: a box [0,3]x[0,1]x[0,1] of nx x ny x nz Kuhn cubes\n"
    "(default 30 x 10 x 10) whose bottom (z = 0, tag 5) is moved along its\n"
    "normal with one reinsertion call per vertex:\n"
    "  run 1: z = a sin(pi x / 3), into the volume;\n"
    "  run 2: z = 4 a t (1 - t), t = x / 3, into the volume, then from there\n"
    "         out to z = -4 a t (1 - t), below the original bottom.\n"
    "Several layers of vertices and elements disappear in one shot. Prints one\n"
    "line per step (moves applied/declined by reason, vertices removed,\n"
    "validity) and writes DIR/wedge_sine.{msh,vtu} and\n"
    "DIR/wedge_parabola.{msh,vtu}. Exit 1 when a result is invalid.\n"
    "\n"
    "options:\n"
    "  -o, --output DIR   output directory (created if missing); none: no files\n"
    "  --nx N, --ny N, --nz N   cubes per direction (1..200)\n"
    "  --amplitude A      profile amplitude a (default 0.3, 0 < a < 1)\n"
    "  -h, --help         this help\n";

}  // namespace

int cmd_demo_wedge(const Context& ctx, const std::vector<std::string>& argv) {
  const Args args = parse_args(argv, {{"--output", true, "-o"},
                                      {"--nx", true, ""},
                                      {"--ny", true, ""},
                                      {"--nz", true, ""},
                                      {"--amplitude", true, ""}});
  if (args.help) {
    std::cout << kWedgeUsage;
    return kExitOk;
  }
  expect_positional(args, 0, "no arguments");
  WedgeOptions o;
  if (args.has("--nx")) o.nx = parse_int(args.get("--nx"), "--nx", 1, 200);
  if (args.has("--ny")) o.ny = parse_int(args.get("--ny"), "--ny", 1, 200);
  if (args.has("--nz")) o.nz = parse_int(args.get("--nz"), "--nz", 1, 200);
  const double a = args.has("--amplitude") ? parse_double(args.get("--amplitude"), "--amplitude") : 0.3;
  if (!(a > 0 && a < 1)) throw UsageError("--amplitude must be in (0, 1)");
  const std::string dir = args.has("--output") ? args.get("--output") : "";
  if (!dir.empty()) make_directory(dir);
  log::info("wedge demo: ", o.nx, " x ", o.ny, " x ", o.nz, " cubes, amplitude ", a);
  const std::vector<WedgeRun> runs = run_wedge_demo(o, a);
  bool valid = true;
  for (const WedgeRun& run : runs) {
    for (const WedgeStepReport& s : run.steps) {
      std::cout << s.summary() << "\n";
      if (!s.valid) std::cout << s.validity;
      valid = valid && s.valid;
    }
    if (dir.empty()) continue;
    write_any(run.mesh, dir + "/wedge_" + run.name + ".msh");
    write_any(run.mesh, dir + "/wedge_" + run.name + ".vtu");
  }
  return valid ? kExitOk : kExitInvalid;
}

}  // namespace lamina::cli
