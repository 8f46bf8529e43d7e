// Shared plumbing of the readers and writers.
//
// AtomicFile: writers write to "<target>.tmp-<pid>-<n>" and rename onto the
// target only on commit(), so a failed or interrupted write never leaves a
// half-written file under the target name.
//
// TextReader: whole-file tokenizer that knows the line of every token, so
// every parse error names "file:line: problem".
//
// BinaryReader: bounds-checked reads that name "file: byte N: problem".
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.hpp"

namespace lamina::io {

// Reads a whole file; throws Error naming the path when it cannot be read.
std::string read_file(const std::string& path);

// Lower-case extension including the dot (".msh"), "" when none.
std::string extension(const std::string& path);

// Throws Error naming the path when a file cannot be created there: its
// directory is missing, is not a directory or is not writable, or the path
// is a directory. Lets a long run fail before its work, not after it.
void check_writable(const std::string& path);

// Writes text to path whole or not at all (an AtomicFile, committed).
void write_text_file(const std::string& path, std::string_view text);

class AtomicFile {
 public:
  // binary selects "wb" over "w" (matters only for portability).
  explicit AtomicFile(const std::string& target, bool binary = true);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  FILE* stream() { return fp_; }
  void write(const void* data, std::size_t bytes);
  void write(std::string_view text) { write(text.data(), text.size()); }
  void printf(const char* fmt, ...) __attribute__((format(printf, 2, 3)));
  // Flushes, closes and renames onto the target. Throws on any I/O error
  // (the temporary is removed, the target is untouched).
  void commit();

 private:
  std::string target_, temp_;
  FILE* fp_ = nullptr;
  bool committed_ = false;
};

class TextReader {
 public:
  TextReader(std::string source_name, std::string text);
  static TextReader from_file(const std::string& path);

  const std::string& source() const { return source_; }
  bool at_end();  // skips whitespace first
  int line() const { return line_; }
  // Next whitespace-separated token; throws at end of file naming `what`.
  std::string_view token(const char* what);
  // Peek without consuming (empty at end).
  std::string_view peek();
  std::int64_t integer(const char* what);
  // Finite double; NaN/Inf and malformed numbers throw.
  double real(const char* what);
  // Rest of the current line (without newline), consuming it.
  std::string_view rest_of_line();
  // Skips until after the next newline.
  void skip_line();
  // Throws Error "source:line: message".
  template <typename... Parts>
  [[noreturn]] void fail(const Parts&... parts) const {
    throw_error(source_, ":", line_, ": ", parts...);
  }
  // Raw access for readers that switch to binary after a text header.
  std::size_t offset() const { return pos_; }
  void set_offset(std::size_t pos);
  const std::string& text() const { return text_; }

 private:
  void skip_space();
  std::string source_, text_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

class BinaryReader {
 public:
  BinaryReader(std::string source_name, const std::string& data, std::size_t offset = 0, bool swap = false);
  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return size_ - pos_; }
  void set_swap(bool swap) { swap_ = swap; }
  void skip(std::size_t bytes, const char* what);
  void bytes(void* out, std::size_t n, const char* what);
  template <typename T>
  T get(const char* what) {
    T v;
    bytes(&v, sizeof(T), what);
    if (swap_) swap_bytes(&v, sizeof(T));
    return v;
  }
  double real(const char* what);  // checks finiteness
  template <typename... Parts>
  [[noreturn]] void fail(const Parts&... parts) const {
    throw_error(source_, ": byte ", pos_, ": ", parts...);
  }
  static void swap_bytes(void* p, std::size_t n);

 private:
  std::string source_;
  const char* data_;
  std::size_t size_, pos_;
  bool swap_;
};

}  // namespace lamina::io
