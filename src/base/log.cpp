#include "base/log.hpp"

#include <cstdio>
#include <mutex>

namespace lamina {
namespace log {
namespace {

struct Sink {
  std::mutex mutex;
  LogLevel level = LogLevel::Silent;
  LogCallback callback;
};

Sink& sink() {
  static Sink s;
  return s;
}

const char* prefix(LogLevel level) {
  switch (level) {
    case LogLevel::Error: return "error: ";
    case LogLevel::Warning: return "warning: ";
    case LogLevel::Debug: return "debug: ";
    default: return "";
  }
}

}  // namespace

void set_level(LogLevel lvl) {
  std::lock_guard<std::mutex> lock(sink().mutex);
  sink().level = lvl;
}

LogLevel level() {
  std::lock_guard<std::mutex> lock(sink().mutex);
  return sink().level;
}

void set_callback(LogCallback callback) {
  std::lock_guard<std::mutex> lock(sink().mutex);
  sink().callback = std::move(callback);
}

bool enabled(LogLevel lvl) {
  std::lock_guard<std::mutex> lock(sink().mutex);
  return lvl != LogLevel::Silent && static_cast<int>(lvl) <= static_cast<int>(sink().level);
}

void emit(LogLevel lvl, const std::string& message) {
  std::lock_guard<std::mutex> lock(sink().mutex);
  if (lvl == LogLevel::Silent || static_cast<int>(lvl) > static_cast<int>(sink().level)) return;
  if (sink().callback) {
    sink().callback(lvl, message);
    return;
  }
  std::fprintf(stderr, "%s%s\n", prefix(lvl), message.c_str());
}

}  // namespace log

Progress::Progress(std::string what, std::int64_t total, double interval_seconds)
    : what_(std::move(what)), total_(total), interval_(interval_seconds),
      start_(std::chrono::steady_clock::now()), last_(start_) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::step(std::int64_t done) {
  auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_).count() < interval_) return;
  last_ = now;
  double pct = total_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 0.0;
  log::info(what_, ": ", done, "/", total_, " (", static_cast<int>(pct), "%)");
}

void Progress::finish() {
  log::info(what_, ": done, ", total_, " in ", elapsed(), " s");
}

}  // namespace lamina
