#include "dvpf/node/node_support.hpp"

#include <cmath>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

#include "dvpf/core/duration.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf::node {

std::int64_t system_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void CommonParams::validate() const {
  if (node_name.empty()) throw ParamsError("node_name: must not be empty");
  if (!(heartbeat_hz >= 0.0 && heartbeat_hz <= 100.0)) {
    throw ParamsError("heartbeat_hz = " + std::to_string(heartbeat_hz) + ": must be in [0, 100]");
  }
  if (domain_id < 0 || domain_id > 232) {
    throw ParamsError("dds.domain_id = " + std::to_string(domain_id) + ": must be in [0, 232]");
  }
  try {
    (void)transport::parse_vendor(vendor);
  } catch (const std::exception& e) {
    throw ParamsError(std::string("dds.vendor: ") + e.what());
  }
}

void YamlReader::get(const YAML::Node& map, const std::string& path, const char* key,
                     double* out) const {
  io::YamlReader::get(map, path, key, out);
  if (!std::isfinite(*out)) fail(join(path, key), "must be finite");
}
void YamlReader::get(const YAML::Node& map, const std::string& path, const char* key,
                     int* out) const {
  io::YamlReader::get(map, path, key, out);
}
void YamlReader::get(const YAML::Node& map, const std::string& path, const char* key,
                     std::uint64_t* out) const {
  io::YamlReader::get(map, path, key, out);
}
void YamlReader::get(const YAML::Node& map, const std::string& path, const char* key,
                     bool* out) const {
  io::YamlReader::get(map, path, key, out);
}
void YamlReader::get(const YAML::Node& map, const std::string& path, const char* key,
                     std::string* out) const {
  io::YamlReader::get(map, path, key, out);
}

std::set<std::string> YamlReader::common_keys() {
  return {"node_name", "frame_id", "heartbeat_hz", "use_sim_time", "dds"};
}

void YamlReader::get_common(const YAML::Node& root, CommonParams* out) const {
  get(root, "", "node_name", &out->node_name);
  get(root, "", "frame_id", &out->frame_id);
  get(root, "", "heartbeat_hz", &out->heartbeat_hz);
  get(root, "", "use_sim_time", &out->use_sim_time);
  if (const YAML::Node n = root["dds"]) {
    check_keys(n, "dds", {"vendor", "domain_id"});
    get(n, "dds", "vendor", &out->vendor);
    get(n, "dds", "domain_id", &out->domain_id);
  }
}

std::string read_text_file(const std::filesystem::path& path) {
  try {
    io::check_file_size(path, io::kMaxConfigFileBytes);
  } catch (const io::IoError& e) {
    throw ParamsError(e.what());
  }
  std::ifstream in(path);
  if (!in) throw ParamsError(path.string() + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string read_text_file_or_empty(const std::filesystem::path& path) {
  return path.empty() ? std::string() : read_text_file(path);
}

std::filesystem::path resolve_path(const std::string& value,
                                   const std::filesystem::path& base_dir) {
  if (value.empty()) return {};
  const std::filesystem::path p(value);
  return p.is_absolute() ? p : base_dir / p;
}

std::string common_to_yaml(const CommonParams& p) {
  std::ostringstream o;
  o << "node_name: " << p.node_name << "\n"
    << "frame_id: " << p.frame_id << "\n"
    << "heartbeat_hz: " << p.heartbeat_hz << "\n"
    << "use_sim_time: " << (p.use_sim_time ? "true" : "false") << "\n"
    << "dds: {vendor: " << p.vendor << ", domain_id: " << p.domain_id << "}\n";
  return o.str();
}

transport::ParticipantOptions NodeCommandLine::participant_options(CommonParams& common) const {
  transport::ParticipantOptions defaults;
  defaults.vendor = transport::parse_vendor(common.vendor);
  defaults.domain_id = common.domain_id;
  defaults.name = common.node_name;
  const transport::ParticipantOptions o = transport::participant_options_from(argc, argv, defaults);
  common.vendor = transport::to_string(o.vendor);
  common.domain_id = o.domain_id;
  if (const char* env = std::getenv("DVPF_USE_SIM_TIME"); env && *env) {
    try {
      common.use_sim_time = parse_bool_env("DVPF_USE_SIM_TIME", env);
    } catch (const std::invalid_argument& e) {
      throw ParamsError(e.what());
    }
  }
  if (use_sim_time) common.use_sim_time = true;
  return o;
}

int node_main(const std::string& program, const std::string& description, int argc,
              const char* const* argv, const std::function<int(const NodeCommandLine&)>& body,
              const std::function<void(io::ArgParser&)>& extra_options) {
  try {
    NodeCommandLine cl;
    cl.argc = argc;
    cl.argv = argv;
    std::string dds;
    int domain_id = -1;
    io::ArgParser parser(program, description);
    parser.option("--params", "FILE.yaml", "parameter file (defaults in share/<package>/config)",
                  &cl.params_file);
    parser.option("--dds", "VENDOR",
                  "cyclonedds | fastdds | inprocess (default: env DVPF_DDS, then the params "
                  "file's dds.vendor, then cyclonedds)",
                  &dds);
    parser.option("--domain-id", "N",
                  "DDS domain id (default: env DVPF_DOMAIN_ID, then dds.domain_id, then 0)",
                  &domain_id);
    parser.flag("--use-sim-time",
                "take \"now\" from dvpf/clock (dvpf_bag play --clock) instead of the system "
                "clock (also env DVPF_USE_SIM_TIME=1, or use_sim_time: true in the params file)",
                &cl.use_sim_time);
    parser.flag("--print-params", "print the effective parameters as YAML and exit",
                &cl.print_params);
    io::add_log_level_option(parser);
    if (extra_options) extra_options(parser);
    const std::vector<std::string> args(argv + 1, argv + argc);
    if (!parser.parse(args)) {
      std::cout << parser.help();
      return 0;
    }
    io::install_stop_handlers();
    return body(cl);
  } catch (const io::UsageError& e) {
    std::cerr << program << ": " << e.what() << "\nTry '" << program << " --help'.\n";
    return 2;
  } catch (const std::exception& e) {
    io::log_error(program, ": ", e.what());
    return 1;
  }
}

std::unique_ptr<NodeClock> make_node_clock(const CommonParams& common,
                                           transport::Participant& participant) {
  if (!common.use_sim_time) return std::make_unique<NodeClock>();
  io::log_info(common.node_name, ": use_sim_time: stamps from ", topics::kClock,
               " (0 until the first clock message)");
  return std::make_unique<NodeClock>(participant);
}

void wait_for_stop(std::chrono::milliseconds period, const std::function<void()>& periodic) {
  auto next = std::chrono::steady_clock::now() + period;
  while (!io::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (periodic && std::chrono::steady_clock::now() >= next) {
      next += period;
      periodic();
    }
  }
}

HeartbeatPublisher::HeartbeatPublisher(transport::Participant& participant, std::string node_name,
                                       double rate_hz, HealthFn health, const NodeClock& clock)
    : node_name_(std::move(node_name)), health_(std::move(health)), clock_(&clock) {
  if (!(rate_hz > 0.0)) return;
  pub_ = participant.create_publisher<msg::Heartbeat>(topics::kHeartbeat, topics::heartbeat_qos());
  const auto period = core::to_duration(1.0 / rate_hz);
  thread_ = std::thread([this, period] { run(period); });
}

HeartbeatPublisher::HeartbeatPublisher(transport::Participant& participant, std::string node_name,
                                       Driven)
    : node_name_(std::move(node_name)), clock_(&NodeClock::system()) {
  pub_ = participant.create_publisher<msg::Heartbeat>(topics::kHeartbeat, topics::heartbeat_qos());
}

bool HeartbeatPublisher::beat(std::int64_t stamp_ns, msg::Health health, std::string detail) {
  return publish(stamp_ns, health, std::move(detail));
}

bool HeartbeatPublisher::publish(std::int64_t stamp_ns, msg::Health health, std::string detail) {
  msg::Heartbeat hb;
  hb.header.stamp_ns = stamp_ns;
  hb.node_name = node_name_;
  hb.counter = counter_.load() + 1;
  hb.health = static_cast<std::uint8_t>(health);
  hb.detail = std::move(detail);
  if (!pub_->publish(hb)) return false;
  counter_.store(hb.counter);
  return true;
}

HeartbeatPublisher::~HeartbeatPublisher() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void HeartbeatPublisher::run(std::chrono::nanoseconds period) {
  auto next = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  while (!stop_) {
    lock.unlock();
    const std::int64_t stamp_ns = clock_->now_ns();
    std::pair<msg::Health, std::string> h{msg::Health::kOk, std::string()};
    try {
      if (health_) h = health_();
    } catch (const std::exception& e) {
      h = {msg::Health::kError, std::string("health check threw: ") + e.what()};
    }
    publish(stamp_ns, h.first, std::move(h.second));
    next += period;
    lock.lock();
    cv_.wait_until(lock, next, [this] { return stop_; });
  }
}

}  // namespace dvpf::node
