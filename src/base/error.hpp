// Errors for bad input and broken invariants.
//
// Library functions that read user data throw lamina::Error with a message
// that names the source (file, line or byte offset, element) and the problem.
// Local mesh operators do not throw for a declined operation: they return a
// status (see operators/). Only bad input or a broken invariant is an error.
#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace lamina {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

// Builds a message from streamable parts: throw_error("file.msh:12: ", "bad count ", n).
template <typename... Parts>
[[noreturn]] void throw_error(const Parts&... parts) {
  std::ostringstream os;
  (os << ... << parts);
  throw Error(os.str());
}

}  // namespace lamina
