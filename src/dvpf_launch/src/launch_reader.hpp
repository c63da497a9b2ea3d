// The YAML reader of dvpf_launch's files (launch files, deployment files): messages
// "<source>: <path>: <problem>", thrown as LaunchError. Private to the package.
#pragma once

#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "dvpf/io/yaml_reader.hpp"
#include "dvpf/launch/launch_file.hpp"

namespace dvpf::launch::detail {

class Reader : public io::YamlReader {
 public:
  explicit Reader(std::string source)
      : io::YamlReader(std::move(source), io::throw_as<LaunchError>,
                       io::NonScalarText::kNotAScalar) {}

  std::string string(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "expected a string");
    return n.Scalar();
  }
  bool boolean(const YAML::Node& n, const std::string& path) const {
    return value<bool>(n, path, "true or false");
  }
  std::vector<std::string> strings(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence()) fail(path, "expected a list of strings");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n.size(); ++i) {
      out.push_back(string(n[i], path + "[" + std::to_string(i) + "]"));
    }
    return out;
  }
  std::map<std::string, std::string> env(const YAML::Node& n, const std::string& path) const {
    if (!n.IsMap()) fail(path, "expected a mapping of variable names to values");
    std::map<std::string, std::string> out;
    static const std::regex kName("[A-Za-z_][A-Za-z0-9_]*");
    for (const auto& kv : n) {
      const std::string key = kv.first.as<std::string>();
      if (!std::regex_match(key, kName)) fail(join(path, key), "not a valid variable name");
      out[key] = string(kv.second, join(path, key));
    }
    return out;
  }
  int domain(const YAML::Node& n, const std::string& path) const {
    const int d = value<int>(n, path, "an integer");
    if (d < 0 || d > 232) fail(path, std::to_string(d) + " is not in [0, 232]");
    return d;
  }
  std::string vendor(const YAML::Node& n, const std::string& path) const {
    const std::string v = string(n, path);
    static const std::set<std::string> kKnown = {"cyclonedds", "cyclone", "fastdds", "fastrtps",
                                                 "inprocess"};
    if (!kKnown.contains(v)) fail(path, "'" + v + "' is not one of cyclonedds, fastdds, inprocess");
    return v;
  }
};

}  // namespace dvpf::launch::detail
