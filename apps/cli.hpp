// The lamina command-line tool: shared declarations of the commands.
//
// Exit codes: 0 success (check: the mesh is valid); 1 the mesh is invalid
// (check, demo); 2 bad usage (unknown option, missing or bad value) or an
// error reading/writing a file (the lamina::Error message is printed).
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/mesh_io.hpp"
#include "io/vtu.hpp"
#include "mesh/mesh.hpp"

namespace lamina::cli {

constexpr int kExitOk = 0;
constexpr int kExitInvalid = 1;
constexpr int kExitUsage = 2;

// Bad command-line usage: reported as "lamina <command>: <message>", exit 2.
class UsageError : public std::runtime_error {
 public:
  explicit UsageError(const std::string& what) : std::runtime_error(what) {}
};

// One option of a command: "--n" (with value) or "--json" (flag). An alias
// such as "-o" maps to the same name.
struct OptionSpec {
  std::string name;
  bool takes_value = false;
  std::string alias;
};

struct Args {
  std::vector<std::string> positional;
  std::map<std::string, std::string> values;  // by OptionSpec::name
  bool help = false;
  bool has(const std::string& name) const { return values.count(name) > 0; }
  const std::string& get(const std::string& name) const { return values.at(name); }
};

// Parses argv of one command (the command words already removed). "--help"
// / "-h" set help. Options may be given as "--n 4" or "--n=4". Throws
// UsageError for unknown options, missing values and repeated options.
Args parse_args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& specs);
// Throws UsageError when there are not exactly `count` positional arguments.
void expect_positional(const Args& args, std::size_t count, const char* what);

// Strict value parsers (the whole text must parse; finite; in range).
int parse_int(const std::string& text, const std::string& option, int lo, int hi);
double parse_double(const std::string& text, const std::string& option);
Vec3 parse_vec3(const std::string& text, const std::string& option);

// MPI context of the run (PETSc initialised in main).
struct Context {
  int rank = 0;
  int size = 1;
};

// Creates a directory (fine if it exists); Error when it cannot.
void make_directory(const std::string& dir);
// Reads .msh/.mesh/.meshb through io::read_mesh, .h5 through plex; with
// tet2layer, the layer index a .msh or .h5 carries (empty when none).
Mesh read_any(const std::string& path, std::vector<int>* tet2layer = nullptr);
// Writes by extension; .vtu gets quality cell data plus extra_vtu_data
// (per volume cell, in io::volume_cells order; ignored by other formats);
// .msh and .h5 get tet2layer (per tet slot) as their layer index when given.
void write_any(const Mesh& m, const std::string& path, bool msh_binary = false,
               const std::vector<io::CellArray>& extra_vtu_data = {}, const std::vector<int>* tet2layer = nullptr);

// Commands: argv after the command word. Each handles its own --help.
int cmd_info(const Context& ctx, const std::vector<std::string>& argv);
int cmd_check(const Context& ctx, const std::vector<std::string>& argv);
int cmd_convert(const Context& ctx, const std::vector<std::string>& argv);
int cmd_generate(const Context& ctx, const std::vector<std::string>& argv);
int cmd_demo(const Context& ctx, const std::vector<std::string>& argv);

// Top-level usage text (built-in commands, then registered ones).
std::string main_usage();

// Commands defined in their own file register themselves, so main.cpp need
// not change when one is added. A name is one word ("layers") or two words
// ("demo wedge": `lamina demo wedge ...` gets argv after both words). The
// command runs on rank 0 only unless all_ranks is set (then it is collective).
//   static const CommandRegistration kLayers{"layers", "boundary layers", cmd_layers};
using CommandFn = int (*)(const Context& ctx, const std::vector<std::string>& argv);
struct RegisteredCommand {
  std::string name;
  std::string summary;
  CommandFn run = nullptr;
  bool all_ranks = false;
};
struct CommandRegistration {
  CommandRegistration(const char* name, const char* summary, CommandFn run, bool all_ranks = false);
};
// The registered commands, in registration order.
const std::vector<RegisteredCommand>& registered_commands();
// The command registered under name, or nullptr.
const RegisteredCommand* find_command(const std::string& name);

}  // namespace lamina::cli
