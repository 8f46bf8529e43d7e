// The tiny JSON writer: structure, commas, escaping, misuse.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "base/error.hpp"
#include "base/json.hpp"

namespace lamina {
namespace {

std::string compact(void (*fill)(JsonWriter&)) {
  std::ostringstream os;
  JsonWriter j(os, false);
  fill(j);
  EXPECT_TRUE(j.complete());
  return os.str();
}

TEST(Json, ObjectsArraysAndNumbers) {
  const std::string s = compact([](JsonWriter& j) {
    j.begin_object();
    j.key("n").value(3).key("x").value(0.5).key("ok").value(true);
    j.key("list").begin_array().value(1).value(2LL).begin_object().end_object().begin_array().end_array();
    j.end_array();
    j.key("none").null();
    j.end_object();
  });
  EXPECT_EQ(s, R"({"n":3,"x":0.5,"ok":true,"list":[1,2,{},[]],"none":null})");
}

TEST(Json, DoublesRoundTripAndNonFiniteIsNull) {
  const std::string s = compact([](JsonWriter& j) {
    j.begin_array().value(0.1).value(1e300).value(std::nan("")).value(-INFINITY).end_array();
  });
  EXPECT_EQ(s, "[0.10000000000000001,1.0000000000000001e+300,null,null]");
}

TEST(Json, StringsAreEscaped) {
  EXPECT_EQ(json_escape("a\"b\\c"), R"("a\"b\\c")");
  EXPECT_EQ(json_escape("line\nnext\ttab\r"), R"("line\nnext\ttab\r")");
  EXPECT_EQ(json_escape(std::string("\x01\x1f", 2)), R"("\u0001\u001f")");
  EXPECT_EQ(json_escape("caf\xc3\xa9"), "\"caf\xc3\xa9\"");  // UTF-8 passes through
  const std::string s = compact([](JsonWriter& j) { j.begin_object().key("k\"ey").value("v\\al").end_object(); });
  EXPECT_EQ(s, R"({"k\"ey":"v\\al"})");
}

TEST(Json, PrettyOutputIsIndented) {
  std::ostringstream os;
  JsonWriter j(os);
  j.begin_object().key("a").begin_array().value(1).value(2).end_array().end_object();
  EXPECT_EQ(os.str(), "{\n  \"a\": [\n    1,\n    2\n  ]\n}\n");
}

TEST(Json, MisuseThrows) {
  std::ostringstream os;
  {
    JsonWriter j(os);
    j.begin_object();
    EXPECT_THROW(j.value(1), Error);  // value without a key
    EXPECT_THROW(j.end_array(), Error);
  }
  {
    JsonWriter j(os);
    j.begin_array();
    EXPECT_THROW(j.key("k"), Error);  // key in an array
    j.end_array();
    EXPECT_TRUE(j.complete());
    EXPECT_THROW(j.value(2), Error);  // second root
  }
  {
    JsonWriter j(os);
    j.begin_object().key("k");
    EXPECT_THROW(j.end_object(), Error);  // key without value
    EXPECT_FALSE(j.complete());
  }
}

}  // namespace
}  // namespace lamina
