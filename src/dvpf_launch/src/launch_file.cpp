#include "dvpf/launch/launch_file.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <system_error>

#include <yaml-cpp/yaml.h>

#include "launch_reader.hpp"

namespace dvpf::launch {
namespace {

namespace fs = std::filesystem;
using detail::Reader;

bool is_executable_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0;
}

void split_into(const char* value, std::vector<fs::path>& out) {
  if (value == nullptr) return;
  std::stringstream s(value);
  std::string item;
  while (std::getline(s, item, ':')) {
    if (!item.empty()) out.emplace_back(item);
  }
}

}  // namespace

LaunchFile parse_launch_file(std::string_view yaml, const fs::path& source,
                             const fs::path& base_dir) {
  Reader r(source.string());
  const YAML::Node root = r.load(std::string(yaml));
  LaunchFile f;
  f.source = source;
  f.base_dir = base_dir;
  r.check_keys(root, "", {"name", "dds", "domain_id", "stop_timeout_s", "env", "nodes"});
  if (root["name"]) f.name = r.string(root["name"], "name");
  if (root["dds"]) f.dds = r.vendor(root["dds"], "dds");
  if (root["domain_id"]) f.domain_id = r.domain(root["domain_id"], "domain_id");
  if (root["stop_timeout_s"]) {
    f.stop_timeout_s = r.value<double>(root["stop_timeout_s"], "stop_timeout_s", "a number");
    if (!std::isfinite(f.stop_timeout_s) || f.stop_timeout_s < 0.0 || f.stop_timeout_s > 600.0) {
      r.fail("stop_timeout_s", "must be in [0, 600]");
    }
  }
  if (root["env"]) f.env = r.env(root["env"], "env");
  const YAML::Node nodes = root["nodes"];
  if (!nodes) r.fail("nodes", "missing (a list of nodes)");
  if (!nodes.IsSequence() || nodes.size() == 0) r.fail("nodes", "expected a non-empty list");
  static const std::regex kNodeName("[A-Za-z0-9_.-]+");
  std::set<std::string> names;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const YAML::Node n = nodes[i];
    const std::string path = "nodes[" + std::to_string(i) + "]";
    r.check_keys(n, path,
                 {"name", "executable", "package", "args", "params", "env", "dds", "domain_id",
                  "respawn", "respawn_limit", "respawn_delay_s", "oneshot"});
    NodeSpec s;
    if (!n["name"]) r.fail(path + ".name", "missing");
    s.name = r.string(n["name"], path + ".name");
    if (!std::regex_match(s.name, kNodeName)) {
      r.fail(path + ".name", "'" + s.name + "' is not [A-Za-z0-9_.-]+");
    }
    if (!names.insert(s.name).second) r.fail(path + ".name", "'" + s.name + "' is used twice");
    if (!n["executable"]) r.fail(path + ".executable", "missing");
    s.executable = r.string(n["executable"], path + ".executable");
    if (s.executable.empty()) r.fail(path + ".executable", "empty");
    if (n["package"]) s.package = r.string(n["package"], path + ".package");
    if (n["args"]) s.args = r.strings(n["args"], path + ".args");
    if (n["params"]) {
      const fs::path p = r.string(n["params"], path + ".params");
      s.params = p.is_absolute() ? p : fs::absolute(base_dir / p).lexically_normal();
    }
    if (n["env"]) s.env = r.env(n["env"], path + ".env");
    if (n["dds"]) s.dds = r.vendor(n["dds"], path + ".dds");
    if (n["domain_id"]) s.domain_id = r.domain(n["domain_id"], path + ".domain_id");
    if (n["respawn"]) s.respawn = r.boolean(n["respawn"], path + ".respawn");
    if (n["respawn_limit"]) {
      s.respawn_limit = r.value<int>(n["respawn_limit"], path + ".respawn_limit", "an integer");
      if (s.respawn_limit < 0) r.fail(path + ".respawn_limit", "must be >= 0");
    }
    if (n["respawn_delay_s"]) {
      s.respawn_delay_s =
          r.value<double>(n["respawn_delay_s"], path + ".respawn_delay_s", "a number");
      if (!std::isfinite(s.respawn_delay_s) || s.respawn_delay_s < 0.0 ||
          s.respawn_delay_s > 600.0) {
        r.fail(path + ".respawn_delay_s", "must be in [0, 600]");
      }
    }
    if (n["oneshot"]) s.oneshot = r.boolean(n["oneshot"], path + ".oneshot");
    f.nodes.push_back(std::move(s));
  }
  return f;
}

LaunchFile load_launch_file(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw LaunchError(path.string() + ": cannot open the launch file");
  std::stringstream text;
  text << in.rdbuf();
  return parse_launch_file(text.str(), path, fs::absolute(path).parent_path());
}

SearchPath SearchPath::from_environment(const std::vector<fs::path>& extra_prefixes) {
  SearchPath s;
  split_into(std::getenv("PATH"), s.path_dirs);
  s.prefixes = extra_prefixes;
  split_into(std::getenv("COLCON_PREFIX_PATH"), s.prefixes);
  split_into(std::getenv("AMENT_PREFIX_PATH"), s.prefixes);
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // <base>/dvpf_launch/bin/dvpf_launch (isolated) or <base>/bin/dvpf_launch (merged).
    const fs::path bin = self.parent_path();
    s.prefixes.push_back(bin.parent_path().parent_path());
    s.prefixes.push_back(bin.parent_path());
  }
  return s;
}

fs::path resolve_executable(const NodeSpec& node, const LaunchFile& file,
                            const SearchPath& search) {
  const std::string where = file.source.string() + ": node '" + node.name + "'";
  if (node.executable.find('/') != std::string::npos) {
    const fs::path p = fs::path(node.executable).is_absolute()
                           ? fs::path(node.executable)
                           : fs::absolute(file.base_dir / node.executable).lexically_normal();
    if (!is_executable_file(p)) {
      throw LaunchError(where + ": executable '" + p.string() +
                        "' does not exist or is not executable");
    }
    return p;
  }
  std::vector<fs::path> searched;
  for (const fs::path& d : search.path_dirs) {
    const fs::path p = d / node.executable;
    if (is_executable_file(p)) return fs::absolute(p);
  }
  for (const fs::path& prefix : search.prefixes) {
    std::vector<fs::path> candidates{prefix / "bin" / node.executable};
    if (!node.package.empty())
      candidates.push_back(prefix / node.package / "bin" / node.executable);
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator(prefix, ec)) {
      candidates.push_back(entry.path() / "bin" / node.executable);
    }
    for (const fs::path& p : candidates) {
      if (is_executable_file(p)) return fs::absolute(p);
    }
    searched.push_back(prefix);
  }
  std::string list;
  for (const fs::path& p : searched) list += "\n    " + p.string();
  throw LaunchError(where + ": executable '" + node.executable + "' not found on PATH or in " +
                    "the install prefixes" + (list.empty() ? std::string(" (none)") : ":" + list) +
                    (node.package.empty()
                         ? std::string()
                         : "\n  build and install package '" + node.package +
                               "' (colcon build --packages-up-to " + node.package + ")"));
}

}  // namespace dvpf::launch
