// The logging facility: silent by default, level filter, callback sink, progress.
#include "base/log.hpp"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "base/error.hpp"

using namespace lamina;


TEST(Log, SilentByDefault) {
  EXPECT_EQ(log::level(), LogLevel::Silent);
  EXPECT_FALSE(log::enabled(LogLevel::Error));
  std::vector<std::string> got;
  log::set_callback([&](LogLevel, const std::string& s) { got.push_back(s); });
  log::error("nothing");
  EXPECT_TRUE(got.empty());
  log::set_callback({});
}

TEST(Log, LevelFiltersAndCallbackReceives) {
  std::vector<std::pair<LogLevel, std::string>> got;
  log::set_callback([&](LogLevel l, const std::string& s) { got.emplace_back(l, s); });
  log::set_level(LogLevel::Info);
  log::debug("hidden");
  log::info("shown ", 42);
  log::warning("careful");
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].first, LogLevel::Info);
  EXPECT_EQ(got[0].second, "shown 42");
  EXPECT_EQ(got[1].first, LogLevel::Warning);
  log::set_level(LogLevel::Silent);
  log::set_callback({});
}

TEST(Log, ProgressIsRateLimited) {
  std::vector<std::string> got;
  log::set_callback([&](LogLevel, const std::string& s) { got.push_back(s); });
  log::set_level(LogLevel::Info);
  Progress p("work", 1000, 0.05);
  for (int i = 0; i < 1000; ++i) p.step(i);  // fast loop: at most a line or two
  EXPECT_LE(got.size(), 2u);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  p.step(500);
  ASSERT_FALSE(got.empty());
  EXPECT_NE(got.back().find("work: 500/1000 (50%)"), std::string::npos) << got.back();
  p.finish();
  EXPECT_NE(got.back().find("done"), std::string::npos);
  log::set_level(LogLevel::Silent);
  log::set_callback({});
}

TEST(Error, ThrowErrorJoinsParts) {
  try {
    throw_error("file.msh:", 12, ": bad count ", -3);
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "file.msh:12: bad count -3");
    return;
  }
  FAIL() << "no exception";
}
