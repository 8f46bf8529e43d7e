// Command-line parsing: options, strict numbers, x,y,z triples.
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "cli.hpp"

namespace lamina::cli {
namespace {

const OptionSpec* find_spec(const std::vector<OptionSpec>& specs, const std::string& word) {
  for (const auto& s : specs)
    if (s.name == word || (!s.alias.empty() && s.alias == word)) return &s;
  return nullptr;
}

}  // namespace

Args parse_args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& specs) {
  Args args;
  bool only_positional = false;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string word = argv[i];
    if (only_positional || word.size() < 2 || word[0] != '-') {
      args.positional.push_back(word);
      continue;
    }
    if (word == "--") {
      only_positional = true;
      continue;
    }
    if (word == "--help" || word == "-h") {
      args.help = true;
      continue;
    }
    std::string inline_value;
    bool has_inline = false;
    const auto eq = word.find('=');
    if (word.rfind("--", 0) == 0 && eq != std::string::npos) {
      inline_value = word.substr(eq + 1);
      word = word.substr(0, eq);
      has_inline = true;
    }
    const OptionSpec* spec = find_spec(specs, word);
    if (!spec) throw UsageError("unknown option '" + word + "' (see --help)");
    if (args.has(spec->name)) throw UsageError("option '" + spec->name + "' given twice");
    if (!spec->takes_value) {
      if (has_inline) throw UsageError("option '" + spec->name + "' takes no value");
      args.values[spec->name] = "";
      continue;
    }
    if (has_inline) {
      args.values[spec->name] = inline_value;
    } else {
      if (i + 1 >= argv.size()) throw UsageError("option '" + word + "' needs a value");
      args.values[spec->name] = argv[++i];
    }
  }
  return args;
}

void expect_positional(const Args& args, std::size_t count, const char* what) {
  if (args.positional.size() < count) throw UsageError(std::string("missing argument: expected ") + what);
  if (args.positional.size() > count)
    throw UsageError("unexpected argument '" + args.positional[count] + "' (expected " + what + ")");
}

int parse_int(const std::string& text, const std::string& option, int lo, int hi) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE)
    throw UsageError("option '" + option + "': '" + text + "' is not an integer");
  if (v < lo || v > hi)
    throw UsageError("option '" + option + "': " + text + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return static_cast<int>(v);
}

double parse_double(const std::string& text, const std::string& option) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    throw UsageError("option '" + option + "': '" + text + "' is not a finite number");
  return v;
}

Vec3 parse_vec3(const std::string& text, const std::string& option) {
  Vec3 out{};
  std::size_t start = 0;
  for (int d = 0; d < 3; ++d) {
    const auto comma = text.find(',', start);
    const bool last = d == 2;
    if (last != (comma == std::string::npos))
      throw UsageError("option '" + option + "': '" + text + "' is not of the form x,y,z");
    const std::string part = text.substr(start, last ? std::string::npos : comma - start);
    try {
      out[d] = parse_double(part, option);
    } catch (const UsageError&) {
      throw UsageError("option '" + option + "': '" + text + "' is not of the form x,y,z (finite numbers)");
    }
    start = comma + 1;
  }
  return out;
}

}  // namespace lamina::cli
