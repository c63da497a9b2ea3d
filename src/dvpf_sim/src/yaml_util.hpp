// Private helpers for reading YAML with errors that name the source and the field.
#pragma once

#include <cmath>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim::detail {

class YamlReader {
 public:
  explicit YamlReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw FileFormatError(source_ + ": field '" + field + "': " + what);
  }

  const std::string& source() const { return source_; }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node || !node.IsScalar()) fail(field, "expected a number");
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(field, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(field, "expected a finite number, got '" + node.Scalar() + "'");
    return v;
  }

  double number_or(const YAML::Node& map, const char* key, const std::string& prefix,
                   double fallback) const {
    const YAML::Node n = map[key];
    if (!n) return fallback;
    return number(n, prefix + key);
  }

  std::string text(const YAML::Node& node, const std::string& field) const {
    if (!node || !node.IsScalar()) fail(field, "expected a string");
    return node.Scalar();
  }

  template <int N>
  Eigen::Matrix<double, N, 1> vec(const YAML::Node& node, const std::string& field) const {
    if (!node || !node.IsSequence() || node.size() != static_cast<std::size_t>(N)) {
      fail(field, "expected a list of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) {
      v(i) = number(node[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]");
    }
    return v;
  }

  /// Fails on keys of `map` outside `allowed` (catches typos).
  void only_keys(const YAML::Node& map, const std::string& field,
                 const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(field.empty() ? "<root>" : field, "expected a mapping");
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      if (!allowed.count(key)) {
        fail(field.empty() ? key : field + "." + key, "unknown key");
      }
    }
  }

 private:
  std::string source_;
};

}  // namespace dvpf::sim::detail
