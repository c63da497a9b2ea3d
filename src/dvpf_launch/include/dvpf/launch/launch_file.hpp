// Launch files of dvpf_launch: the set of nodes to start, in YAML.
//
//   name: sim_single_host          # optional, shown in the launcher's messages
//   dds: cyclonedds                # default vendor of every node (DVPF_DDS in its environment)
//   domain_id: 0                   # default domain id (DVPF_DOMAIN_ID)
//   stop_timeout_s: 5.0            # SIGINT, then SIGKILL after this long
//   env: {KEY: value}              # for every node
//   nodes:
//     - name: vehicle_link         # required, unique, [A-Za-z0-9_.-]+
//       executable: dvpf_vehicle_link   # a name (searched on PATH, then in the install
//                                       # prefixes) or a path (relative: to the launch file)
//       package: dvpf_vehicle_link # optional: the package that installs it (error hints,
//                                  # isolated install layout <prefix>/<package>/bin)
//       args: [--log-level, info]
//       params: ../config/vehicle_link.yaml  # optional: passed as `--params <absolute path>`
//                                            # (relative to the launch file)
//       env: {KEY: value}          # over the launch file's env
//       dds: fastdds               # vendor override
//       domain_id: 3               # domain override
//       respawn: false             # restart when it exits ...
//       respawn_limit: 3           # ... at most this many times, then fail fast
//       respawn_delay_s: 1.0
//       oneshot: false             # true: exiting with status 0 is expected (no shutdown)
//
// Unknown keys and wrong types are errors naming the key path.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace dvpf::launch {

/// A mistake in a launch file, or an executable that cannot be found. The message names the
/// file, the key path or node, and the value.
class LaunchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct NodeSpec {
  std::string name;
  std::string executable;
  std::string package;
  std::vector<std::string> args;
  std::filesystem::path params;  ///< absolute, empty when none
  std::map<std::string, std::string> env;
  std::optional<std::string> dds;
  std::optional<int> domain_id;
  bool respawn = false;
  int respawn_limit = 3;
  double respawn_delay_s = 1.0;
  bool oneshot = false;
};

struct LaunchFile {
  std::string name;
  std::filesystem::path source;    ///< the file, for messages
  std::filesystem::path base_dir;  ///< relative paths resolve against this
  std::optional<std::string> dds;
  std::optional<int> domain_id;
  double stop_timeout_s = 5.0;
  std::map<std::string, std::string> env;
  std::vector<NodeSpec> nodes;
};

/// Parses YAML text; `source` names it in errors, relative paths resolve against `base_dir`.
/// Throws LaunchError.
LaunchFile parse_launch_file(std::string_view yaml, const std::filesystem::path& source,
                             const std::filesystem::path& base_dir);
/// Reads and parses a file. Throws LaunchError.
LaunchFile load_launch_file(const std::filesystem::path& path);

/// Where executables are looked for, in order.
struct SearchPath {
  std::vector<std::filesystem::path> path_dirs;  ///< $PATH
  /// Install prefixes: each is tried as `<prefix>/bin`, `<prefix>/<package>/bin` and
  /// `<prefix>/*/bin` (colcon's isolated layout).
  std::vector<std::filesystem::path> prefixes;

  /// $PATH, then --prefix folders, then $COLCON_PREFIX_PATH, $AMENT_PREFIX_PATH and the
  /// install base that holds this launcher (found from /proc/self/exe).
  static SearchPath from_environment(const std::vector<std::filesystem::path>& extra_prefixes);
};

/// The executable of `node`, absolute. Throws LaunchError naming the node, the executable,
/// the package and every folder searched when it is missing or not executable.
std::filesystem::path resolve_executable(const NodeSpec& node, const LaunchFile& file,
                                         const SearchPath& search);

}  // namespace dvpf::launch
