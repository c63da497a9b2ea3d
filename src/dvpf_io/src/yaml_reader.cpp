#include "dvpf/io/yaml_reader.hpp"

namespace dvpf::io {

YAML::Node YamlReader::load(const std::string& text) const {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    raise_(source_ + ": YAML syntax error: " + e.what());
  }
  throw YamlError(source_ + ": YAML syntax error");  // only if raise_ returned
}

void YamlReader::fail(const std::string& path, const std::string& problem) const {
  const std::string message = source_ + ": " + path + ": " + problem;
  raise_(message);
  throw YamlError(message);  // only if raise_ returned
}

void YamlReader::check_keys(const YAML::Node& map, const std::string& path,
                            const std::set<std::string>& allowed) const {
  if (!map.IsMap()) fail(path.empty() ? "<document>" : path, "expected a mapping");
  for (const auto& kv : map) {
    // A complex key (`? [a, b]: 1`, `{a: b}: c`) is valid YAML but no DVPF key.
    if (!kv.first.IsScalar())
      fail(path.empty() ? "<document>" : path, "a key that is not a scalar");
    const std::string key = kv.first.Scalar();
    if (!allowed.contains(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(join(path, key), "unknown key (known: " + list + ")");
    }
  }
}

std::string YamlReader::join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string YamlReader::non_scalar_suffix(const YAML::Node& n) const {
  switch (non_scalar_) {
    case NonScalarText::kOmit:
      return "";
    case NonScalarText::kNotAScalar:
      return ", got '<not a scalar>'";
    case NonScalarText::kKind:
      return n.IsSequence() ? ", got '<sequence>'" : ", got '<mapping>'";
  }
  return "";
}

}  // namespace dvpf::io
