// Helpers shared by the libFuzzer targets (fuzz_*.cpp). A target calls a
// reader and catches lamina::Error only: any other exception escapes and
// libFuzzer reports it as a crash, like a sanitizer error. Data a reader
// accepts must pass the sanity rules of harness.hpp, else we abort.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "base/error.hpp"
#include "harness.hpp"

namespace lamina::fuzz {

[[noreturn]] inline void fuzz_abort(const char* what, const std::string& detail) {
  std::fprintf(stderr, "lamina fuzz: %s: %s\n", what, detail.c_str());
  std::abort();
}

inline std::string fuzz_input(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// The rule every lamina::Error must keep: a non-empty message naming the source.
inline void check_error(const Error& e, const std::string& source) {
  const std::string msg = e.what();
  if (msg.empty() || msg.find(source) == std::string::npos) fuzz_abort("error does not name the source", msg);
}

inline void check_sane(const std::string& problem) {
  if (!problem.empty()) fuzz_abort("accepted input is insane", problem);
}

}  // namespace lamina::fuzz
