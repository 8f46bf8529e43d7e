// The one logging facility of Lamina.
//
// The library is quiet by default: nothing is printed unless the application
// raises the level or installs a callback. The CLI maps -v / --quiet onto the
// level. Long steps report progress through lamina::Progress, which emits at
// most one line per interval.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <sstream>
#include <string>

namespace lamina {

enum class LogLevel : int { Silent = 0, Error = 1, Warning = 2, Info = 3, Debug = 4 };

using LogCallback = std::function<void(LogLevel, const std::string&)>;

namespace log {

// Messages above this level are dropped. Default: Silent.
void set_level(LogLevel level);
LogLevel level();
// Replaces the sink (default: stderr); the level still filters. An empty
// callback restores stderr.
void set_callback(LogCallback callback);
bool enabled(LogLevel level);
void emit(LogLevel level, const std::string& message);

template <typename... Parts>
void write(LogLevel lvl, const Parts&... parts) {
  if (!enabled(lvl)) return;
  std::ostringstream os;
  (os << ... << parts);
  emit(lvl, os.str());
}
template <typename... Parts> void error(const Parts&... p) { write(LogLevel::Error, p...); }
template <typename... Parts> void warning(const Parts&... p) { write(LogLevel::Warning, p...); }
template <typename... Parts> void info(const Parts&... p) { write(LogLevel::Info, p...); }
template <typename... Parts> void debug(const Parts&... p) { write(LogLevel::Debug, p...); }

}  // namespace log

// Progress of a long loop: step(i) prints "<what>: i/total (pct%)" at Info
// level at most once per interval; finish() prints the total time.
class Progress {
 public:
  Progress(std::string what, std::int64_t total, double interval_seconds = 2.0);
  void step(std::int64_t done);
  void finish();
  double elapsed() const;

 private:
  std::string what_;
  std::int64_t total_;
  double interval_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace lamina
