// lamina: the command-line tool. Dispatches to one file per command.
//
// Global options anywhere before "--": -v/--verbose (Debug), --quiet (errors
// only); the default level is Info. PETSc (and MPI) are initialised for every
// run so info/check work under mpiexec and .h5 goes through DMPlex.
#include <petscsys.h>

#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "base/error.hpp"
#include "base/log.hpp"
#include "cli.hpp"

namespace lamina::cli {

namespace {
const char* kBuiltinUsage =
         "usage: lamina [-v|--verbose] [--quiet] COMMAND [options]\n"
         "\n"
         "Boundary layers and point reinsertion inside tetrahedral meshes.\n"
         "\n"
         "commands:\n"
         "  info MESH [--json]        counts, tags, bounding box, validity, quality\n"
         "  check MESH                exit 0 when valid, 1 when not (report printed)\n"
         "  convert IN OUT [--binary] convert by extension (.msh .mesh .meshb .vtu .h5)\n"
         "  generate box|sphere ...   built-in meshes (see lamina generate --help)\n"
         "  demo -o DIR [--n N]       the default job: sphere-in-box case, checked,\n"
         "                            reported, written, then 8 boundary layers on it\n"
         "\n"
         "global options:\n"
         "  -v, --verbose   debug messages\n"
         "  --quiet         errors only\n"
         "  -h, --help      this help (also after each command)\n"
         "\n"
         "exit status: 0 ok, 1 invalid mesh, 2 bad usage or unreadable/unwritable file.\n"
         "info and check also run distributed: mpiexec -n 2 lamina check MESH\n";
}  // namespace

std::string main_usage() {
  std::string usage = kBuiltinUsage;
  if (registered_commands().empty()) return usage;
  usage += "\nmore commands:\n";
  for (const auto& c : registered_commands()) {
    std::string name = "  " + c.name;
    if (name.size() < 28) name.resize(28, ' ');
    usage += name + c.summary + "\n";
  }
  return usage;
}

namespace {

struct GlobalOptions {
  LogLevel level = LogLevel::Info;
  std::vector<std::string> rest;
};

GlobalOptions strip_global_options(int argc, char** argv) {
  GlobalOptions g;
  bool literal = false;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--") literal = true;
    if (!literal && (word == "-v" || word == "--verbose")) {
      g.level = LogLevel::Debug;
    } else if (!literal && word == "--quiet") {
      g.level = LogLevel::Error;
    } else {
      g.rest.push_back(word);
    }
  }
  return g;
}

int dispatch(const Context& ctx, const std::vector<std::string>& words) {
  if (words.empty()) {
    if (ctx.rank == 0) std::cerr << main_usage();
    return kExitUsage;
  }
  const std::string& command = words[0];
  // Registered commands first: two words ("demo wedge"), then one.
  const RegisteredCommand* registered = nullptr;
  std::size_t used = 1;
  if (words.size() >= 2) registered = find_command(command + " " + words[1]);
  if (registered) {
    used = 2;
  } else {
    registered = find_command(command);
  }
  if (registered) {
    if (!registered->all_ranks && ctx.rank != 0) return kExitOk;
    if (!registered->all_ranks && ctx.size > 1)
      log::warning("lamina ", registered->name, " runs on rank 0 only (of ", ctx.size, " ranks)");
    return registered->run(ctx, std::vector<std::string>(words.begin() + used, words.end()));
  }
  const std::vector<std::string> argv(words.begin() + 1, words.end());
  if (command == "--help" || command == "-h" || command == "help") {
    if (ctx.rank == 0) std::cout << main_usage();
    return kExitOk;
  }
  if (command == "info") return cmd_info(ctx, argv);
  if (command == "check") return cmd_check(ctx, argv);
  // The other commands are serial: rank 0 works, the others wait for its status.
  const bool serial_command = command == "convert" || command == "generate" || command == "demo";
  if (serial_command && ctx.rank != 0) return kExitOk;
  if (serial_command && ctx.size > 1)
    log::warning("lamina ", command, " runs on rank 0 only (of ", ctx.size, " ranks)");
  if (command == "convert") return cmd_convert(ctx, argv);
  if (command == "generate") return cmd_generate(ctx, argv);
  if (command == "demo") return cmd_demo(ctx, argv);
  if (command[0] == '-') throw UsageError("unknown option '" + command + "' (see lamina --help)");
  throw UsageError("unknown command '" + command + "' (see lamina --help)");
}

int run(const Context& ctx, const std::vector<std::string>& words) {
  const std::string command = words.empty() ? std::string() : words[0];
  const std::string prefix = command.empty() || command[0] == '-' ? "lamina: " : "lamina " + command + ": ";
  try {
    return dispatch(ctx, words);
  } catch (const UsageError& e) {
    if (ctx.rank == 0) std::cerr << prefix << e.what() << "\n";
    return kExitUsage;
  } catch (const Error& e) {
    // Errors in the distributed commands are agreed (every rank throws the
    // same message): rank 0 speaks for all.
    if (ctx.rank == 0) std::cerr << prefix << "error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << prefix << "internal error (rank " << ctx.rank << "): " << e.what() << "\n";
    return kExitUsage;
  }
}

}  // namespace
}  // namespace lamina::cli

int main(int argc, char** argv) {
  using namespace lamina;
  const cli::GlobalOptions global = cli::strip_global_options(argc, argv);
  if (PetscInitializeNoArguments() != 0) {
    std::cerr << "lamina: could not initialise PETSc/MPI\n";
    return cli::kExitUsage;
  }
  cli::Context ctx;
  MPI_Comm_rank(PETSC_COMM_WORLD, &ctx.rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &ctx.size);
  // Rank 0 speaks; other ranks report errors only (and debug when asked).
  log::set_level(ctx.rank == 0 || global.level == LogLevel::Debug ? global.level : LogLevel::Error);
  int status = cli::run(ctx, global.rest);
  // Every rank leaves with the same status.
  int agreed = status;
  MPI_Allreduce(&status, &agreed, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  PetscFinalize();
  return agreed;
}
