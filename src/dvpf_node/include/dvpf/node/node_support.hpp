// What every DVPF node executable shares (estimator, planner, learner service, vehicle link):
// the common command line (--help, --params, --dds, --domain-id, --log-level), a YAML
// parameter reader that names the offending key, the heartbeat publisher and the system and
// steady clocks. The throttled-log rule is log_throttle.hpp, the node's clock node_clock.hpp.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "dvpf/io/args.hpp"
#include "dvpf/io/yaml_reader.hpp"
#include "dvpf/msg/messages.hpp"
#include "dvpf/node/node_clock.hpp"
#include "dvpf/transport/options.hpp"
#include "dvpf/transport/participant.hpp"

namespace dvpf::node {

/// Nanoseconds of CLOCK_REALTIME (the stamp clock of every DVPF topic, see topics.hpp).
std::int64_t system_now_ns();
/// Nanoseconds of CLOCK_MONOTONIC (durations: never jumps with the wall clock).
std::int64_t steady_now_ns();

/// Error in a parameter file: "<source>: <key path>: <problem>".
class ParamsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parameters every node has (YAML keys `node_name`, `frame_id`, `heartbeat_hz`,
/// `use_sim_time`, `dds`).
struct CommonParams {
  std::string node_name;
  std::string frame_id = "world";
  double heartbeat_hz = 1.0;
  /// Read "now" from topics::kClock (a replay's time) instead of the system clock: see
  /// NodeClock. Also env DVPF_USE_SIM_TIME and --use-sim-time.
  bool use_sim_time = false;
  std::string vendor = "cyclonedds";
  int domain_id = 0;
  static CommonParams named(std::string name) {
    CommonParams p;
    p.node_name = std::move(name);
    return p;
  }
  /// Throws ParamsError naming the field.
  void validate() const;
};

/// Reads typed values from a YAML mapping, rejecting unknown keys and wrong types with the key
/// path named (e.g. "planner.yaml: expert.radius_m: expected a number, got 'big'"): the shared
/// io::YamlReader throwing ParamsError, plus the CommonParams keys.
class YamlReader : public io::YamlReader {
 public:
  explicit YamlReader(std::string source)
      : io::YamlReader(std::move(source), io::throw_as<ParamsError>) {}
  /// A double must be finite (also a default that is left when the key is absent).
  void get(const YAML::Node& map, const std::string& path, const char* key, double* out) const;
  void get(const YAML::Node& map, const std::string& path, const char* key, int* out) const;
  void get(const YAML::Node& map, const std::string& path, const char* key,
           std::uint64_t* out) const;
  void get(const YAML::Node& map, const std::string& path, const char* key, bool* out) const;
  void get(const YAML::Node& map, const std::string& path, const char* key, std::string* out) const;
  /// The keys of CommonParams at the top level of `root` (add them to check_keys' list).
  static std::set<std::string> common_keys();
  void get_common(const YAML::Node& root, CommonParams* out) const;
};

/// Reads a whole text file. Throws ParamsError naming the file.
std::string read_text_file(const std::filesystem::path& path);
/// read_text_file, or "" for an empty path.
std::string read_text_file_or_empty(const std::filesystem::path& path);
/// A path from a parameter file: absolute as is, relative to `base_dir`, empty stays empty.
std::filesystem::path resolve_path(const std::string& value, const std::filesystem::path& base_dir);
/// The CommonParams as YAML lines.
std::string common_to_yaml(const CommonParams& p);

/// The parsed common command line of a node.
struct NodeCommandLine {
  std::string params_file;  ///< empty: defaults only
  bool print_params = false;
  bool use_sim_time = false;  ///< --use-sim-time given
  int argc = 0;
  const char* const* argv = nullptr;
  /// Vendor, domain and name from (in rising priority) `common`, DVPF_DDS / DVPF_DOMAIN_ID,
  /// and --dds / --domain-id. Also writes the result back into `common`, with use_sim_time
  /// from `common`, then DVPF_USE_SIM_TIME, then --use-sim-time (ParamsError for a bad
  /// DVPF_USE_SIM_TIME).
  transport::ParticipantOptions participant_options(CommonParams& common) const;
};

/// The main() of a node executable: adds --params, --dds, --domain-id, --use-sim-time,
/// --print-params and --log-level (plus `extra_options`), handles --help, installs the
/// SIGINT/SIGTERM handlers and maps exceptions to exit codes (usage error 2, any other error 1).
/// `body` returns the status.
int node_main(const std::string& program, const std::string& description, int argc,
              const char* const* argv, const std::function<int(const NodeCommandLine&)>& body,
              const std::function<void(io::ArgParser&)>& extra_options = {});

/// The node's clock: sim time on `participant` when common.use_sim_time, else the system
/// clock (logged when sim time is on).
std::unique_ptr<NodeClock> make_node_clock(const CommonParams& common,
                                           transport::Participant& participant);

/// Blocks until SIGINT / SIGTERM (dvpf::io::stop_requested), calling `periodic` about every
/// `period` (e.g. for debug counters).
void wait_for_stop(std::chrono::milliseconds period = std::chrono::milliseconds(1000),
                   const std::function<void()>& periodic = {});

/// Publishes msg::Heartbeat on topics::kHeartbeat from its own thread at `rate_hz` (0: off;
/// the period is on the steady clock: liveness is the process's), stamped by `clock` (which
/// must outlive the publisher). `health` is asked for each beat (health and detail).
///
/// Or driven: no thread, the owner calls beat() (a node that is its own time source, as the
/// vehicle link: it beats at its backend's time, and stepped by hand in its tests).
class HeartbeatPublisher {
 public:
  using HealthFn = std::function<std::pair<msg::Health, std::string>()>;
  HeartbeatPublisher(transport::Participant& participant, std::string node_name, double rate_hz,
                     HealthFn health, const NodeClock& clock = NodeClock::system());
  struct Driven {};
  HeartbeatPublisher(transport::Participant& participant, std::string node_name, Driven);
  /// Driven: publishes one beat stamped `stamp_ns` now (its counter is the beats published so
  /// far + 1, as from the thread). True when published. Not thread-safe: one caller.
  bool beat(std::int64_t stamp_ns, msg::Health health, std::string detail);
  ~HeartbeatPublisher();
  HeartbeatPublisher(const HeartbeatPublisher&) = delete;
  HeartbeatPublisher& operator=(const HeartbeatPublisher&) = delete;
  std::uint64_t published() const { return counter_.load(); }

 private:
  void run(std::chrono::nanoseconds period);
  bool publish(std::int64_t stamp_ns, msg::Health health, std::string detail);
  std::unique_ptr<transport::Publisher<msg::Heartbeat>> pub_;
  std::string node_name_;
  HealthFn health_;
  const NodeClock* clock_;
  std::atomic<std::uint64_t> counter_{0};
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace dvpf::node
