// Private: dvpf_sim's YAML reading on the one YAML base of DVPF (io::YamlReader), in
// dvpf_sim's message layout "<file>: field '<path>': <problem>", thrown as FileFormatError.
#pragma once

#include <cmath>
#include <set>
#include <string>

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>

#include "dvpf/io/yaml_reader.hpp"
#include "dvpf/sim/error.hpp"

namespace dvpf::sim::detail {

[[noreturn]] inline void raise_file_format_error(const io::YamlIssue& issue) {
  throw FileFormatError(issue.source + ": field '" + issue.path + "': " + issue.problem);
}

class YamlReader {
 public:
  explicit YamlReader(std::string source) : base_(std::move(source), &raise_file_format_error) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    base_.fail(field, what);
  }

  const std::string& source() const { return base_.source(); }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node) fail(field, "expected a number");
    const double v = base_.value<double>(node, field, "a number");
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
    if (!node) fail(field, "expected a string");
    return base_.value<std::string>(node, field, "a string");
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

  /// Fails on keys of `map` outside `allowed` (catches typos): "unknown key (known: ...)".
  void only_keys(const YAML::Node& map, const std::string& field,
                 const std::set<std::string>& allowed) const {
    base_.check_keys(map, field, allowed);
  }

 private:
  io::YamlReader base_;
};

}  // namespace dvpf::sim::detail
