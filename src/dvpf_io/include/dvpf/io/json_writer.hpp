// A small streaming JSON writer (pretty-printed, 2-space indent).
//
//   JsonWriter j(out);
//   j.begin_object().key("samples").value(42).key("table1").begin_object() ... .end_object();
//
// Doubles are written in the shortest form that reads back exactly; NaN and +-Inf become
// null. Strings are escaped (quotes, backslash, control characters as \uXXXX). Misuse (a
// value where a key is expected, unbalanced end_*) throws std::logic_error.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace dvpf::io {

class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out);

  JsonWriter& begin_object();
  JsonWriter& end_object();
  JsonWriter& begin_array();
  JsonWriter& end_array();
  JsonWriter& key(std::string_view name);
  JsonWriter& value(double v);
  JsonWriter& value(std::int64_t v);
  JsonWriter& value(std::uint64_t v);
  JsonWriter& value(int v) { return value(static_cast<std::int64_t>(v)); }
  JsonWriter& value(bool v);
  JsonWriter& value(std::string_view v);
  JsonWriter& value(const char* v) { return value(std::string_view(v)); }
  JsonWriter& null();

  /// True when every object and array opened has been closed and one top value written.
  bool complete() const { return stack_.empty() && wrote_top_; }

 private:
  enum class Ctx { kObjectKey, kObjectValue, kArray };
  void before_value();
  void newline_indent();
  void write_string(std::string_view s);

  std::ostream& out_;
  std::vector<Ctx> stack_;
  std::vector<bool> first_;
  bool wrote_top_ = false;
};

/// Formats a double as JSON: shortest round-trip text, or null when not finite.
std::string json_number(double v);

}  // namespace dvpf::io
