// Runs the nodes of a launch file as child processes and supervises them.
//
// - Each node runs in its own process group with stdin from /dev/null; its stdout and stderr
//   lines are copied to the launcher's stdout and stderr, prefixed with "[<node name>] ".
//   The launcher's own messages go to stderr prefixed with "[launch] ".
// - Environment: the launcher's, then the file's `env`, then the node's `env`, then
//   DVPF_DDS / DVPF_DOMAIN_ID when the file or the node sets `dds` / `domain_id`.
// - A node that exits (any status; status 0 too unless `oneshot`) is respawned when
//   `respawn` is set and its limit is not reached; otherwise the launcher fails fast: it
//   names the node and its exit status, stops all others and returns 1.
// - On SIGINT / SIGTERM (dvpf::io stop handlers) it sends SIGINT to every node's process
//   group, waits up to stop_timeout_s, then sends SIGKILL to what is left. Children are also
//   asked to receive SIGTERM if the launcher itself dies (PR_SET_PDEATHSIG).
#pragma once

#include <filesystem>
#include <vector>

#include "dvpf/launch/launch_file.hpp"

namespace dvpf::launch {

/// Exit statuses of run().
inline constexpr int kExitStopped = 0;   ///< stopped by a signal, every node exited in time
inline constexpr int kExitNodeDied = 1;  ///< a node died (or had to be killed on stop)

/// Starts every node of `file` (executables[i] for file.nodes[i], already resolved) and
/// supervises them until a stop signal, a fail-fast, or every node finished (oneshot).
/// Returns the exit status for main. `stop_timeout_s` < 0 keeps the file's value.
int run(const LaunchFile& file, const std::vector<std::filesystem::path>& executables,
        double stop_timeout_s = -1.0);

/// The command line and environment overrides of a node, for --check and messages.
std::vector<std::string> command_line(const NodeSpec& node, const std::filesystem::path& exe);

}  // namespace dvpf::launch
