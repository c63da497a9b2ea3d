#include "dvpf/io/json_writer.hpp"

#include <limits>
#include <sstream>

#include <gtest/gtest.h>

namespace dvpf::io {
namespace {

// Tests nesting, commas, indentation, escaping and null for non-finite numbers.
TEST(JsonWriterTest, WritesNestedDocument) {
  std::ostringstream out;
  JsonWriter j(out);
  j.begin_object()
      .key("a")
      .value(0.1)
      .key("nan")
      .value(std::numeric_limits<double>::quiet_NaN())
      .key("inf")
      .value(-std::numeric_limits<double>::infinity())
      .key("list")
      .begin_array()
      .value(1)
      .value(true)
      .null()
      .end_array()
      .key("empty")
      .begin_object()
      .end_object()
      .key("s\"q")
      .value("line\n\ttab\\ \x01")
      .end_object();
  EXPECT_TRUE(j.complete());
  EXPECT_EQ(out.str(),
            "{\n  \"a\": 0.1,\n  \"nan\": null,\n  \"inf\": null,\n  \"list\": [\n    1,\n    "
            "true,\n    null\n  ],\n  \"empty\": {},\n  \"s\\\"q\": \"line\\n\\ttab\\\\ "
            "\\u0001\"\n}\n");
}

// Tests that doubles are written in the shortest exact form.
TEST(JsonWriterTest, NumbersRoundTrip) {
  EXPECT_EQ(json_number(0.1), "0.1");
  EXPECT_EQ(json_number(1e300), "1e+300");
  EXPECT_EQ(json_number(-2.0), "-2");
  EXPECT_EQ(std::stod(json_number(0.9228857741520314)), 0.9228857741520314);
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
}

// Tests that misuse throws std::logic_error.
TEST(JsonWriterTest, RejectsMisuse) {
  std::ostringstream out;
  JsonWriter j(out);
  j.begin_object();
  EXPECT_THROW(j.value(1), std::logic_error);
  EXPECT_THROW(j.end_array(), std::logic_error);
  j.key("k");
  EXPECT_THROW(j.key("again"), std::logic_error);
  JsonWriter top(out);
  top.value(1);
  EXPECT_THROW(top.value(2), std::logic_error);
}

}  // namespace
}  // namespace dvpf::io
