#include "io/file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdarg>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace lamina::io {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_error(path, ": cannot open for reading: ", std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw_error(path, ": read error");
  return ss.str();
}

std::string extension(const std::string& path) {
  auto slash = path.find_last_of('/');
  auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot);
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void check_writable(const std::string& path) {
  if (path.empty()) throw_error("output path is empty");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) throw_error(path, ": is a directory, not a file");
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
  if (::stat(dir.c_str(), &st) != 0)
    throw_error(path, ": cannot write: directory ", dir, ": ", std::strerror(errno));
  if (!S_ISDIR(st.st_mode)) throw_error(path, ": cannot write: ", dir, " is not a directory");
  if (::access(dir.c_str(), W_OK) != 0)
    throw_error(path, ": cannot write in directory ", dir, ": ", std::strerror(errno));
}

// ---------------------------------------------------------------- AtomicFile

AtomicFile::AtomicFile(const std::string& target, bool binary) : target_(target) {
  static std::atomic<int> counter{0};
  temp_ = target + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  fp_ = std::fopen(temp_.c_str(), binary ? "wb" : "w");
  if (!fp_) throw_error(target, ": cannot open for writing: ", std::strerror(errno));
}

AtomicFile::~AtomicFile() {
  if (fp_) std::fclose(fp_);
  if (!committed_) std::remove(temp_.c_str());
}

void AtomicFile::write(const void* data, std::size_t bytes) {
  if (bytes && std::fwrite(data, 1, bytes, fp_) != bytes)
    throw_error(target_, ": write failed: ", std::strerror(errno));
}

void AtomicFile::printf(const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int r = std::vfprintf(fp_, fmt, ap);
  va_end(ap);
  if (r < 0) throw_error(target_, ": write failed: ", std::strerror(errno));
}

void AtomicFile::commit() {
  bool ok = std::fflush(fp_) == 0 && !std::ferror(fp_);
  ok = (std::fclose(fp_) == 0) && ok;
  fp_ = nullptr;
  if (!ok) throw_error(target_, ": write failed: ", std::strerror(errno));
  if (std::rename(temp_.c_str(), target_.c_str()) != 0)
    throw_error(target_, ": cannot rename temporary file into place: ", std::strerror(errno));
  committed_ = true;
}

// ---------------------------------------------------------------- TextReader

TextReader::TextReader(std::string source_name, std::string text)
    : source_(std::move(source_name)), text_(std::move(text)) {}

TextReader TextReader::from_file(const std::string& path) { return TextReader(path, read_file(path)); }

void TextReader::skip_space() {
  while (pos_ < text_.size()) {
    char c = text_[pos_];
    if (c == '\n') ++line_;
    else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') break;
    ++pos_;
  }
}

bool TextReader::at_end() {
  skip_space();
  return pos_ >= text_.size();
}

std::string_view TextReader::peek() {
  skip_space();
  std::size_t e = pos_;
  while (e < text_.size() && !std::isspace(static_cast<unsigned char>(text_[e]))) ++e;
  return std::string_view(text_).substr(pos_, e - pos_);
}

std::string_view TextReader::token(const char* what) {
  std::string_view t = peek();
  if (t.empty()) fail("unexpected end of file while reading ", what);
  pos_ += t.size();
  return t;
}

std::int64_t TextReader::integer(const char* what) {
  std::string_view t = token(what);
  std::string s(t);
  char* end = nullptr;
  errno = 0;
  long long v = std::strtoll(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || errno == ERANGE)
    fail("expected an integer for ", what, ", found '", s.substr(0, 40), "'");
  return v;
}

double TextReader::real(const char* what) {
  std::string_view t = token(what);
  std::string s(t);
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0')
    fail("expected a number for ", what, ", found '", s.substr(0, 40), "'");
  if (!std::isfinite(v)) fail("non-finite value '", s.substr(0, 40), "' for ", what);
  return v;
}

std::string_view TextReader::rest_of_line() {
  while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  std::size_t e = text_.find('\n', pos_);
  if (e == std::string::npos) e = text_.size();
  std::string_view r = std::string_view(text_).substr(pos_, e - pos_);
  if (!r.empty() && r.back() == '\r') r.remove_suffix(1);
  pos_ = e;
  return r;
}

void TextReader::skip_line() {
  std::size_t e = text_.find('\n', pos_);
  if (e == std::string::npos) {
    pos_ = text_.size();
  } else {
    pos_ = e + 1;
    ++line_;
  }
}

void TextReader::set_offset(std::size_t pos) {
  if (pos > text_.size()) fail("offset past end of file");
  for (std::size_t i = pos_; i < pos; ++i)
    if (text_[i] == '\n') ++line_;
  pos_ = pos;
}

// -------------------------------------------------------------- BinaryReader

BinaryReader::BinaryReader(std::string source_name, const std::string& data, std::size_t offset, bool swap)
    : source_(std::move(source_name)), data_(data.data()), size_(data.size()), pos_(offset), swap_(swap) {}

void BinaryReader::skip(std::size_t n, const char* what) {
  if (n > remaining()) fail("file truncated while reading ", what);
  pos_ += n;
}

void BinaryReader::bytes(void* out, std::size_t n, const char* what) {
  if (n > remaining()) fail("file truncated while reading ", what);
  std::memcpy(out, data_ + pos_, n);
  pos_ += n;
}

double BinaryReader::real(const char* what) {
  double v = get<double>(what);
  if (!std::isfinite(v)) {
    pos_ -= sizeof(double);
    fail("non-finite value for ", what);
  }
  return v;
}

void BinaryReader::swap_bytes(void* p, std::size_t n) {
  auto* b = static_cast<unsigned char*>(p);
  for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
}

void write_text_file(const std::string& path, std::string_view text) {
  AtomicFile f(path, false);
  f.write(text);
  f.commit();
}

}  // namespace lamina::io
