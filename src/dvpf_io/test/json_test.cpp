#include "dvpf/io/json.hpp"

#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace dvpf::io {
namespace {

std::string number_text(double v) {
  std::string s = json_text(Json(v));
  s.pop_back();  // the newline
  return s;
}

// Tests nesting, key order, indentation, escaping and null for non-finite numbers, and that
// the text reads back to the same document.
TEST(JsonTest, WritesNestedDocument) {
  Json j;
  j["a"] = 0.1;
  j["nan"] = std::numeric_limits<double>::quiet_NaN();
  j["inf"] = -std::numeric_limits<double>::infinity();
  j["list"] = {1, true, nullptr};
  j["empty"] = Json::object();
  j["s\"q"] = "line\n\ttab\\ \x01";
  const std::string text = json_text(j);
  EXPECT_EQ(text,
            "{\n  \"a\": 0.1,\n  \"nan\": null,\n  \"inf\": null,\n  \"list\": [\n    1,\n    "
            "true,\n    null\n  ],\n  \"empty\": {},\n  \"s\\\"q\": \"line\\n\\ttab\\\\ "
            "\\u0001\"\n}\n");
  const Json back = Json::parse(text);
  EXPECT_EQ(back["a"].get<double>(), 0.1);
  EXPECT_TRUE(back["nan"].is_null());
  EXPECT_TRUE(back["inf"].is_null());
  EXPECT_EQ(back["list"], (Json{1, true, nullptr}));
  EXPECT_EQ(back["s\"q"], "line\n\ttab\\ \x01");
  std::string keys;
  for (const auto& [k, v] : back.items()) keys += k + ',';
  EXPECT_EQ(keys, "a,nan,inf,list,empty,s\"q,");
}

// Tests that doubles are written in the shortest exact form, integral ones as integers.
TEST(JsonTest, NumbersRoundTrip) {
  EXPECT_EQ(number_text(0.1), "0.1");
  EXPECT_EQ(number_text(1e300), "1e+300");
  EXPECT_EQ(number_text(-2.0), "-2");
  EXPECT_EQ(number_text(1.0), "1");
  EXPECT_EQ(number_text(0.875), "0.875");
  EXPECT_EQ(std::stod(number_text(0.9228857741520314)), 0.9228857741520314);
  EXPECT_EQ(Json::parse(number_text(0.9228857741520314)).get<double>(), 0.9228857741520314);
  EXPECT_EQ(number_text(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(number_text(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(json_text(Json{{"n", std::uint64_t{18446744073709551615ULL}}}),
            "{\n  \"n\": 18446744073709551615\n}\n");
}

// Tests that bytes that are not UTF-8 (a file name, say) are replaced, never thrown on.
TEST(JsonTest, ReplacesInvalidUtf8) {
  std::string text;
  ASSERT_NO_THROW(text = json_text(Json{{"demo", "bad\xff.csv"}}));
  EXPECT_EQ(Json::parse(text)["demo"], "bad\xEF\xBF\xBD.csv");
}

}  // namespace
}  // namespace dvpf::io
