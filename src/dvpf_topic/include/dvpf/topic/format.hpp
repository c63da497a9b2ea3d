// Message <-> text for dvpf_topic: every DVPF message flattened to (field path, value) pairs
// ("header.stamp_ns", "x_m", "kernels[3]"...), printed as YAML-like text or CSV, and filled from
// a YAML mapping (for `pub`). Generated from the field lists of dvpf/msg/fields.hpp, so a new
// field appears here without code. Header-only.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "dvpf/msg/fields.hpp"

namespace dvpf::topic {

/// One leaf of a message: path and value as text. Sequences longer than the print limit are
/// one entry "[a, b, ... (N values)]"; shorter ones are one entry "[a, b, c]".
using Field = std::pair<std::string, std::string>;

struct FlattenOptions {
  /// Sequence / array elements shown before "..." (0: all).
  std::size_t max_elements = 8;
};

namespace detail {

inline std::string text(bool v) { return v ? "true" : "false"; }
inline std::string text(const std::string& v) { return "\"" + v + "\""; }
template <class A>
requires std::is_arithmetic_v<A> std::string text(A v) {
  std::ostringstream o;
  if constexpr (std::is_floating_point_v<A>) {
    o << std::setprecision(std::numeric_limits<A>::max_digits10 - 2) << v;
  } else if constexpr (sizeof(A) == 1) {
    o << static_cast<int>(v);
  } else {
    o << v;
  }
  return o.str();
}

#define DVPF_TOPIC_DECL(T)                                                               \
  inline void flatten(const msg::T& m, const std::string& path, const FlattenOptions& o, \
                      std::vector<Field>& out);                                          \
  inline void fill(msg::T& m, const YAML::Node& n, const std::string& path);
DVPF_MSG_ALL_TYPES(DVPF_TOPIC_DECL)
#undef DVPF_TOPIC_DECL

template <class A>
requires(std::is_arithmetic_v<A> || std::is_same_v<A, std::string>) void flatten(
    const A& v, const std::string& path, const FlattenOptions&, std::vector<Field>& out) {
  out.emplace_back(path, text(v));
}

template <class Seq>
void flatten_sequence(const Seq& v, const std::string& path, const FlattenOptions& o,
                      std::vector<Field>& out) {
  using E = std::decay_t<decltype(v[0])>;
  if constexpr (std::is_arithmetic_v<E> || std::is_same_v<E, std::string>) {
    std::string s = "[";
    const std::size_t n = o.max_elements == 0 ? v.size() : std::min(v.size(), o.max_elements);
    for (std::size_t i = 0; i < n; ++i) {
      if (i > 0) s += ", ";
      s += text(v[i]);
    }
    if (n < v.size()) s += ", ... (" + std::to_string(v.size()) + " values)";
    out.emplace_back(path, s + "]");
  } else {
    const std::size_t n = o.max_elements == 0 ? v.size() : std::min(v.size(), o.max_elements);
    for (std::size_t i = 0; i < n; ++i) flatten(v[i], path + "[" + std::to_string(i) + "]", o, out);
    if (n < v.size()) out.emplace_back(path, "... (" + std::to_string(v.size()) + " elements)");
    if (v.size() == 0) out.emplace_back(path, "[]");
  }
}
template <class E>
void flatten(const std::vector<E>& v, const std::string& path, const FlattenOptions& o,
             std::vector<Field>& out) {
  flatten_sequence(v, path, o, out);
}
template <class E, std::size_t N>
void flatten(const std::array<E, N>& v, const std::string& path, const FlattenOptions& o,
             std::vector<Field>& out) {
  flatten_sequence(v, path, o, out);
}

[[noreturn]] inline void bad(const std::string& path, const std::string& what) {
  throw std::invalid_argument(path + ": " + what);
}

inline void fill(bool& v, const YAML::Node& n, const std::string& path) {
  try {
    v = n.as<bool>();
  } catch (const YAML::Exception&) {
    bad(path, "expected true or false");
  }
}
inline void fill(std::string& v, const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) bad(path, "expected a string");
  v = n.Scalar();
}
template <class A>
requires std::is_arithmetic_v<A>
void fill(A& v, const YAML::Node& n, const std::string& path) {
  try {
    if constexpr (std::is_floating_point_v<A>) {
      v = static_cast<A>(n.as<double>());
    } else if constexpr (std::is_signed_v<A>) {
      const auto x = n.as<long long>();
      if (x < static_cast<long long>(std::numeric_limits<A>::min()) ||
          x > static_cast<long long>(std::numeric_limits<A>::max())) {
        bad(path, "out of range");
      }
      v = static_cast<A>(x);
    } else {
      const auto x = n.as<unsigned long long>();
      if (x > static_cast<unsigned long long>(std::numeric_limits<A>::max())) {
        bad(path, "out of range");
      }
      v = static_cast<A>(x);
    }
  } catch (const YAML::Exception&) {
    bad(path, "expected a number, got '" + (n.IsScalar() ? n.Scalar() : std::string("?")) + "'");
  }
}
template <class E>
void fill(std::vector<E>& v, const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence()) bad(path, "expected a sequence");
  v.resize(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) fill(v[i], n[i], path + "[" + std::to_string(i) + "]");
}
template <class E, std::size_t N>
void fill(std::array<E, N>& v, const YAML::Node& n, const std::string& path) {
  if (!n.IsSequence() || n.size() != N) bad(path, "expected a sequence of " + std::to_string(N));
  for (std::size_t i = 0; i < N; ++i) fill(v[i], n[i], path + "[" + std::to_string(i) + "]");
}

#define DVPF_TOPIC_FLATTEN_FIELD(f) flatten(m.f, path.empty() ? #f : path + "." #f, o, out);
#define DVPF_TOPIC_NAME_FIELD(f) names.push_back(#f);
#define DVPF_TOPIC_FILL_FIELD(f) \
  if (const YAML::Node c = n[#f]) fill(m.f, c, path.empty() ? #f : path + "." #f);
#define DVPF_TOPIC_DEF(T)                                                                \
  inline void flatten(const msg::T& m, const std::string& path, const FlattenOptions& o, \
                      std::vector<Field>& out) {                                         \
    DVPF_FIELDS_##T(DVPF_TOPIC_FLATTEN_FIELD)                                            \
  }                                                                                      \
  inline void fill(msg::T& m, const YAML::Node& n, const std::string& path) {            \
    if (!n.IsMap()) bad(path.empty() ? std::string(#T) : path, "expected a mapping");    \
    std::vector<std::string> names;                                                      \
    DVPF_FIELDS_##T(DVPF_TOPIC_NAME_FIELD) for (const auto& kv : n) {                    \
      const std::string key = kv.first.as<std::string>();                                \
      bool known = false;                                                                \
      for (const auto& name : names) known = known || name == key;                       \
      if (!known) bad(path.empty() ? key : path + "." + key, "no such field in " #T);    \
    }                                                                                    \
    DVPF_FIELDS_##T(DVPF_TOPIC_FILL_FIELD)                                               \
  }
DVPF_MSG_ALL_TYPES(DVPF_TOPIC_DEF)
#undef DVPF_TOPIC_DEF
#undef DVPF_TOPIC_FLATTEN_FIELD
#undef DVPF_TOPIC_NAME_FIELD
#undef DVPF_TOPIC_FILL_FIELD

}  // namespace detail

/// Every leaf field of `m` in IDL order.
template <msg::TopicType T>
std::vector<Field> flatten(const T& m, const FlattenOptions& o = {}) {
  std::vector<Field> out;
  detail::flatten(m, "", o, out);
  return out;
}

/// The fields whose path is one of `selected` or lies under one (`header` selects
/// header.stamp_ns and header.frame_id); all when `selected` is empty. Throws
/// std::invalid_argument naming a selection that matches nothing.
inline std::vector<Field> select(const std::vector<Field>& fields,
                                 const std::vector<std::string>& selected) {
  if (selected.empty()) return fields;
  std::vector<Field> out;
  for (const std::string& s : selected) {
    bool any = false;
    for (const Field& f : fields) {
      if (f.first == s || f.first.rfind(s + ".", 0) == 0 || f.first.rfind(s + "[", 0) == 0) {
        out.push_back(f);
        any = true;
      }
    }
    if (!any) throw std::invalid_argument("--field " + s + ": no such field");
  }
  return out;
}

/// "path: value" lines (YAML-like), ending with "---".
inline std::string to_text(const std::vector<Field>& fields) {
  std::string s;
  for (const Field& f : fields) s += f.first + ": " + f.second + "\n";
  return s + "---\n";
}

/// One CSV cell (quoted when it holds a comma, a quote or a newline).
inline std::string csv_cell(const std::string& v) {
  if (v.find_first_of(",\"\n") == std::string::npos) return v;
  std::string q = "\"";
  for (char c : v) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}
inline std::string csv_header(const std::vector<Field>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) s += ',';
    s += csv_cell(fields[i].first);
  }
  return s + "\n";
}
inline std::string csv_row(const std::vector<Field>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    std::string v = fields[i].second;
    if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
    if (i > 0) s += ',';
    s += csv_cell(v);
  }
  return s + "\n";
}

/// A message from YAML text (a mapping of field names; missing fields keep their defaults).
/// Throws std::invalid_argument naming the field (unknown field, wrong type, bad YAML).
template <msg::TopicType T>
T from_yaml(const std::string& yaml) {
  YAML::Node n;
  try {
    n = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument(std::string("message YAML: ") + e.what());
  }
  T m;
  if (n.IsNull()) return m;
  detail::fill(m, n, "");
  return m;
}

}  // namespace dvpf::topic
