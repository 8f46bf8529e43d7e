// A tiny streaming JSON writer (objects, arrays, numbers, strings, booleans).
//
//   JsonWriter j(os);
//   j.begin_object();
//   j.key("tets").value(42);
//   j.key("names").begin_array().value("a").value("b").end_array();
//   j.end_object();
//
// Commas are placed automatically; keys and strings are escaped (quotes,
// backslash, control characters as \uXXXX). Non-finite numbers are written
// as null (JSON has no NaN). Misuse (a value where a key is expected,
// unbalanced end_*) throws lamina::Error.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "base/error.hpp"

namespace lamina {

inline std::string json_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  for (char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  out += '"';
  return out;
}

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& os, bool pretty = true) : os_(os), pretty_(pretty) {}

  JsonWriter& begin_object() { open('{', true); return *this; }
  JsonWriter& end_object() { close('}', true); return *this; }
  JsonWriter& begin_array() { open('[', false); return *this; }
  JsonWriter& end_array() { close(']', false); return *this; }

  JsonWriter& key(std::string_view k) {
    if (stack_.empty() || !stack_.back().is_object || stack_.back().expect_value)
      throw Error("JsonWriter: key '" + std::string(k) + "' outside an object or after a key");
    separate();
    os_ << json_escape(k) << (pretty_ ? ": " : ":");
    stack_.back().expect_value = true;
    return *this;
  }

  JsonWriter& value(std::string_view s) { return raw(json_escape(s)); }
  JsonWriter& value(const char* s) { return value(std::string_view(s)); }
  JsonWriter& value(const std::string& s) { return value(std::string_view(s)); }
  JsonWriter& value(bool b) { return raw(b ? "true" : "false"); }
  JsonWriter& value(int v) { return raw(std::to_string(v)); }
  JsonWriter& value(long v) { return raw(std::to_string(v)); }
  JsonWriter& value(long long v) { return raw(std::to_string(v)); }
  JsonWriter& value(unsigned v) { return raw(std::to_string(v)); }
  JsonWriter& value(unsigned long v) { return raw(std::to_string(v)); }
  JsonWriter& value(unsigned long long v) { return raw(std::to_string(v)); }
  JsonWriter& value(double v) {
    if (!std::isfinite(v)) return raw("null");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    return raw(buf);
  }
  JsonWriter& null() { return raw("null"); }

  // True when every object and array opened has been closed.
  bool complete() const { return stack_.empty() && wrote_root_; }

 private:
  struct Level {
    bool is_object = false;
    bool empty = true;
    bool expect_value = false;
  };

  void separate() {
    Level& top = stack_.back();
    if (!top.empty) os_ << ',';
    if (pretty_) os_ << '\n' << std::string(2 * stack_.size(), ' ');
    top.empty = false;
  }
  // Position for a value: after a key in an object, anywhere in an array, or the root.
  void before_value() {
    if (stack_.empty()) {
      if (wrote_root_) throw Error("JsonWriter: second root value");
      wrote_root_ = true;
      return;
    }
    Level& top = stack_.back();
    if (top.is_object) {
      if (!top.expect_value) throw Error("JsonWriter: value in an object without a key");
      top.expect_value = false;
    } else {
      separate();
    }
  }
  JsonWriter& raw(std::string_view text) {
    before_value();
    os_ << text;
    return *this;
  }
  void open(char bracket, bool is_object) {
    before_value();
    os_ << bracket;
    stack_.push_back(Level{is_object, true, false});
  }
  void close(char bracket, bool is_object) {
    if (stack_.empty() || stack_.back().is_object != is_object || stack_.back().expect_value)
      throw Error(std::string("JsonWriter: unbalanced '") + bracket + "'");
    const bool was_empty = stack_.back().empty;
    stack_.pop_back();
    if (pretty_ && !was_empty) os_ << '\n' << std::string(2 * stack_.size(), ' ');
    os_ << bracket;
    if (stack_.empty() && pretty_) os_ << '\n';
  }

  std::ostream& os_;
  bool pretty_;
  bool wrote_root_ = false;
  std::vector<Level> stack_;
};

}  // namespace lamina
