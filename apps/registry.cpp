// The registry of commands defined in their own files (see cli.hpp).
#include <stdexcept>

#include "cli.hpp"

namespace lamina::cli {
namespace {

// Function-local, so registrations from any file's static initialisers work.
std::vector<RegisteredCommand>& registry() {
  static std::vector<RegisteredCommand> commands;
  return commands;
}

}  // namespace

CommandRegistration::CommandRegistration(const char* name, const char* summary, CommandFn run, bool all_ranks) {
  if (find_command(name)) throw std::logic_error(std::string("lamina: command registered twice: ") + name);
  registry().push_back(RegisteredCommand{name, summary, run, all_ranks});
}

const std::vector<RegisteredCommand>& registered_commands() { return registry(); }

const RegisteredCommand* find_command(const std::string& name) {
  for (const auto& c : registry())
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace lamina::cli
