#include "dvpf/io/yaml_reader.hpp"

namespace dvpf::io {

YAML::Node YamlReader::load(const std::string& text) const {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    if (raise_issue_ == nullptr) raise_(source_ + ": YAML syntax error: " + e.what());
    const std::string problem = std::string("YAML syntax error: ") + e.what();
    report({source_, "", problem});
  }
  throw YamlError(source_ + ": YAML syntax error");  // only if raise_ returned
}

void YamlReader::report(const YamlIssue& issue) const {
  if (raise_issue_ != nullptr) {
    raise_issue_(issue);
  } else {
    raise_(issue.source + ": " + issue.path + ": " + issue.problem);
  }
  throw YamlError(issue.source + ": " + issue.path + ": " + issue.problem);  // raise returned
}

void YamlReader::fail(const std::string& path, const std::string& problem) const {
  report({source_, path, problem});
}

void YamlReader::fail_at(const YAML::Node& node, const std::string& path,
                         const std::string& problem) const {
  const YAML::Mark m = node.Mark();
  report({source_, path, problem, m.line >= 0 ? static_cast<std::size_t>(m.line) + 1 : 0,
         m.column >= 0 ? static_cast<std::size_t>(m.column) + 1 : 0});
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
