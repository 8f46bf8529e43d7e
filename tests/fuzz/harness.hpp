// Shared by the mutation test, the libFuzzer targets and the seed writer:
// which reader a format goes to, and what "the reader behaved" means.
//
// A reader behaves when, for any input, it either returns data that passes
// basic sanity (sizes consistent, vertex ids in range, finite values, and
// check_mesh / build_adjacency do not crash on it) or throws lamina::Error
// with a non-empty message naming the source. Any other exception, a
// violated sanity rule, or a crash is misbehaviour.
#pragma once

#include <string>
#include <vector>

#include "io/sol.hpp"
#include "mesh/mesh.hpp"

namespace lamina::fuzz {

enum class Format { Msh, Medit, MeditBinary, Sol, SolBinary };
constexpr Format kAllFormats[] = {Format::Msh, Format::Medit, Format::MeditBinary, Format::Sol,
                                  Format::SolBinary};

// "msh", "mesh", "meshb", "sol", "solb" (also the file extension).
const char* format_name(Format f);
// The reader family, which names the regression folder: "msh", "medit", "sol".
const char* format_family(Format f);
bool format_is_binary(Format f);
// Formats read by a family (medit: ASCII and binary; sol: likewise).
std::vector<Format> family_formats(const std::string& family);

// "" when m is sane, else the first problem found.
std::string mesh_problem(const Mesh& m);
std::string sol_problem(const std::vector<io::SolField>& fields);

struct ParseResult {
  bool accepted = false;  // the reader returned data
  std::string error;      // the lamina::Error message when it threw one
  std::string failure;    // non-empty when the reader misbehaved
};

// Runs the reader of `f` on contents, never throws.
ParseResult parse_checked(Format f, const std::string& contents, const std::string& source);

}  // namespace lamina::fuzz
