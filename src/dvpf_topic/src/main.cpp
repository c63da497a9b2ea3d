// dvpf_topic: topic introspection, as `ros2 topic` does for ROS 2 (list, echo, hz, bw, info,
// pub), on either DDS vendor. Discovery and raw (serialized) samples come from the transport
// (dvpf/transport/raw.hpp); samples are decoded with the DVPF field lists (dvpf/msg/cdr.hpp).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dvpf/io/args.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/msg/cdr.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/topic/format.hpp"
#include "dvpf/topic/monitor.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/raw.hpp"
#include "dvpf/transport/topics.hpp"

namespace {

namespace tr = dvpf::transport;
namespace msg = dvpf::msg;
namespace io = dvpf::io;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------- parameters

// dvpf_topic parameters (--params FILE.yaml; every key optional; config/dvpf_topic.yaml):
//   wait_s: 2.0          # how long list / info / echo / pub wait for discovery
//   max_elements: 8      # echo: sequence elements shown (0: all)
//   window: 100          # hz / bw: samples in the statistics window
//   dds: {vendor: cyclonedds, domain_id: 0}   # --dds / --domain-id / DVPF_DDS win
struct Params {
  double wait_s = 2.0;
  int max_elements = 8;
  int window = 100;
  dvpf::node::CommonParams common = dvpf::node::CommonParams::named("dvpf_topic");
};

Params load_params(const std::string& file) {
  Params p;
  if (file.empty()) return p;
  const dvpf::node::YamlReader r(file);
  const YAML::Node root = r.load(dvpf::node::read_text_file(file));
  if (root.IsNull()) return p;
  auto keys = dvpf::node::YamlReader::common_keys();
  keys.insert({"wait_s", "max_elements", "window"});
  r.check_keys(root, "", keys);
  r.get_common(root, &p.common);
  r.get(root, "", "wait_s", &p.wait_s);
  r.get(root, "", "max_elements", &p.max_elements);
  r.get(root, "", "window", &p.window);
  if (!(p.wait_s >= 0.0)) r.fail("wait_s", "must be >= 0");
  if (p.max_elements < 0) r.fail("max_elements", "must be >= 0");
  if (p.window < 2) r.fail("window", "must be >= 2");
  return p;
}

// What every subcommand takes. `wait_s` < 0: from the params.
struct Common {
  std::string params_file;
  std::string dds;
  int domain_id = -1;
  double wait_s = -1.0;
};

void add_common(io::ArgParser& p, Common& c) {
  p.option("--params", "FILE.yaml", "parameters (wait_s, max_elements, window, dds)",
           &c.params_file);
  p.option("--dds", "VENDOR", "cyclonedds | fastdds (default: env DVPF_DDS, then dds.vendor)",
           &c.dds);
  p.option("--domain-id", "N", "DDS domain id (default: env DVPF_DOMAIN_ID, then dds.domain_id)",
           &c.domain_id);
  p.option("--wait-s", "S", "how long to wait for discovery (default: wait_s, 2 s)", &c.wait_s);
  io::add_log_level_option(p);
}

// The subcommand's positional arguments (before the first option), then its options.
struct Split {
  std::vector<std::string> positional;
  std::vector<std::string> options;
};
Split split_args(std::span<const std::string> args, std::size_t n_positional) {
  Split s;
  std::size_t i = 0;
  for (; i < args.size() && s.positional.size() < n_positional; ++i) {
    if (args[i].rfind("--", 0) == 0 || args[i] == "-h") break;
    s.positional.push_back(args[i]);
  }
  s.options.assign(args.begin() + static_cast<std::ptrdiff_t>(i), args.end());
  return s;
}

struct Session {
  Params params;
  std::unique_ptr<tr::Participant> participant;
  double wait_s = 2.0;
  bool wait_given = false;  ///< --wait-s on the command line
};

Session open_session(const Common& c, std::span<const std::string> all_args) {
  Session s;
  s.params = load_params(c.params_file);
  tr::ParticipantOptions defaults;
  defaults.vendor = tr::parse_vendor(s.params.common.vendor);
  defaults.domain_id = s.params.common.domain_id;
  defaults.name = "dvpf_topic";
  std::vector<const char*> argv{"dvpf_topic"};
  for (const std::string& a : all_args) argv.push_back(a.c_str());
  const tr::ParticipantOptions o =
      tr::participant_options_from(static_cast<int>(argv.size()), argv.data(), defaults);
  s.participant = tr::make_participant(o);
  s.wait_s = c.wait_s >= 0.0 ? c.wait_s : s.params.wait_s;
  s.wait_given = c.wait_s >= 0.0;
  return s;
}

std::vector<tr::EndpointInfo> endpoints_on(const tr::Participant& p, const std::string& topic) {
  std::vector<tr::EndpointInfo> out;
  for (auto& e : p.discovered_endpoints()) {
    if (e.topic == topic) out.push_back(std::move(e));
  }
  return out;
}

// Polls discovery until `done` holds or `wait_s` passes (or SIGINT).
template <class F>
void wait_discovery(double wait_s, F done) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(wait_s));
  while (!done() && Clock::now() < deadline && !io::stop_requested()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

// The type of a topic: --type, else a discovered writer's (or reader's), else the DVPF name
// table (topics.hpp).
std::string topic_type(const Session& s, const std::string& topic, const std::string& given,
                       bool want_writer) {
  if (!given.empty()) return given;
  std::string type;
  // Looking up a type stops as soon as it is found, so it may wait longer than list / info do
  // (Fast DDS can take a few seconds to announce a remote writer): 10 s unless --wait-s.
  const double wait_s = s.wait_given ? s.wait_s : std::max(s.wait_s, 10.0);
  wait_discovery(wait_s, [&] {
    for (const auto& e : endpoints_on(*s.participant, topic)) {
      if (e.is_writer || !want_writer) {
        type = e.type_name;
        return true;
      }
    }
    return false;
  });
  if (!type.empty()) return type;
  static const std::map<std::string, std::string> known = {
      {dvpf::topics::kPose, msg::MsgTraits<msg::PoseStamped>::name},
      {dvpf::topics::kVehicleStatus, msg::MsgTraits<msg::VehicleStatus>::name},
      {dvpf::topics::kCameraCloud, msg::MsgTraits<msg::PointCloud>::name},
      {dvpf::topics::kVelocityCommand, msg::MsgTraits<msg::VelocityCommand>::name},
      {dvpf::topics::kHeartbeat, msg::MsgTraits<msg::Heartbeat>::name},
      {dvpf::topics::kClock, msg::MsgTraits<msg::Clock>::name},
      {dvpf::topics::kVoxelGrid, msg::MsgTraits<msg::VoxelGrid>::name},
      {dvpf::topics::kBelief, msg::MsgTraits<msg::SparseBelief>::name},
      {dvpf::topics::kEstimate, msg::MsgTraits<msg::Odometry>::name},
      {dvpf::topics::kTransitionModel, msg::MsgTraits<msg::TransitionModel>::name},
      {dvpf::topics::kPolicyField, msg::MsgTraits<msg::PolicyField>::name},
  };
  if (!want_writer) {
    if (auto it = known.find(topic); it != known.end()) return it->second;
  }
  throw std::runtime_error(
      "no " + std::string(want_writer ? "publisher" : "publisher or subscriber") + " of '" + topic +
      "' discovered within " + std::to_string(wait_s) + " s (give --type, or --wait-s longer)");
}

// A reader QoS that matches the topic's writers: their reliability and durability (a
// transient-local reader gets the latched sample; it would not match a volatile writer).
tr::Qos reader_qos(const Session& s, const std::string& topic, int depth) {
  tr::Qos q = tr::Qos::sensor(depth);
  bool all_reliable = true, all_latched = true, any = false;
  for (const auto& e : endpoints_on(*s.participant, topic)) {
    if (!e.is_writer) continue;
    any = true;
    all_reliable = all_reliable && e.qos.reliability == tr::Reliability::kReliable;
    all_latched = all_latched && e.qos.durability == tr::Durability::kTransientLocal;
  }
  if (any && all_reliable) q.reliability = tr::Reliability::kReliable;
  if (any && all_latched) q.durability = tr::Durability::kTransientLocal;
  return q;
}

std::string qos_text(const tr::Qos& q) {
  std::ostringstream o;
  o << "{reliability: "
    << (q.reliability == tr::Reliability::kReliable ? "reliable" : "best_effort")
    << ", durability: "
    << (q.durability == tr::Durability::kTransientLocal ? "transient_local" : "volatile")
    << ", deadline: ";
  if (q.deadline > tr::Duration::zero()) {
    o << std::chrono::duration<double, std::milli>(q.deadline).count() << " ms";
  } else {
    o << "none";
  }
  if (q.depth >= 0) o << ", depth: " << q.depth;
  return o.str() + "}";
}

msg::MsgKind kind_or_throw(const std::string& type) {
  const auto k = tr::kind_of_type_name(type);
  if (!k) throw std::runtime_error("type '" + type + "' is not a DVPF message type");
  return *k;
}

// Collects raw samples on the middleware thread as they arrive (arrival times for hz / bw).
class Collector {
 public:
  Collector(tr::Participant& p, const std::string& topic, const std::string& type,
            const tr::Qos& qos) {
    reader_ = p.create_raw_reader(topic, type, qos, [this] { drain(true); });
    ready_.store(true);
    drain(false);
  }
  // No drain may run once the reader goes: a callback already in drain() finishes under
  // drain_mutex_ first, a later one sees ready_ false (unique_ptr::reset nulls reader_ before it
  // deletes the reader, so a drain running across the reset would dereference null: seen as a
  // SIGSEGV of `dvpf_topic echo` when it was stopped).
  ~Collector() {
    {
      std::lock_guard guard(drain_mutex_);
      ready_.store(false);
    }
    reader_.reset();
  }
  /// Waits up to `timeout` for samples; returns all collected so far.
  std::deque<tr::RawSample> wait(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    cv_.wait_for(lock, timeout, [&] { return !samples_.empty(); });
    std::deque<tr::RawSample> out;
    out.swap(samples_);
    return out;
  }

 private:
  // From the middleware's thread only try the lock: Fast DDS calls on_data_available holding
  // the reader's lock that take() needs, so waiting here for a drain of another thread (which
  // waits for that lock in take()) would deadlock; that drain takes the samples anyway.
  void drain(bool from_middleware) {
    std::unique_lock guard(drain_mutex_, std::defer_lock);
    if (from_middleware) {
      if (!guard.try_lock()) return;
    } else {
      guard.lock();
    }
    if (!ready_.load()) return;
    bool any = false;
    while (auto s = reader_->take()) {
      std::lock_guard lock(mutex_);
      samples_.push_back(std::move(*s));
      any = true;
    }
    if (any) cv_.notify_all();
  }
  std::unique_ptr<tr::RawReader> reader_;
  std::atomic<bool> ready_{false};
  std::mutex drain_mutex_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<tr::RawSample> samples_;
};

// ---------------------------------------------------------------- list / info

int cmd_list(std::span<const std::string> args) {
  Common c;
  bool counts = false;
  io::ArgParser p("dvpf_topic list",
                  "Lists the topics on the domain with their type names, the vendors of their "
                  "publishers and the number of publishers and subscribers.");
  add_common(p, c);
  p.flag("--no-endpoints", "names and types only", &counts);
  if (!p.parse(args)) {
    std::cout << p.help();
    return 0;
  }
  Session s = open_session(c, args);
  // Discovery has no end: wait the discovery period (endpoints keep arriving during it).
  wait_discovery(s.wait_s, [] { return false; });
  struct Row {
    std::set<std::string> types, writer_vendors;
    int writers = 0, readers = 0;
  };
  std::map<std::string, Row> rows;
  for (const auto& e : s.participant->discovered_endpoints()) {
    Row& r = rows[e.topic];
    r.types.insert(e.type_name);
    if (e.is_writer) {
      ++r.writers;
      r.writer_vendors.insert(e.vendor);
    } else {
      ++r.readers;
    }
  }
  for (const auto& [topic, r] : rows) {
    std::string types, vendors;
    for (const auto& t : r.types) {
      if (!types.empty()) types += '|';
      types += t;
    }
    for (const auto& v : r.writer_vendors) {
      if (!vendors.empty()) vendors += ',';
      vendors += v;
    }
    std::cout << topic << " [" << types << "]";
    if (!counts) {
      std::cout << " publishers " << r.writers << (vendors.empty() ? "" : " (" + vendors + ")")
                << ", subscribers " << r.readers;
    }
    std::cout << "\n";
  }
  if (rows.empty()) std::cerr << "no topics discovered within " << s.wait_s << " s\n";
  return 0;
}

int cmd_info(std::span<const std::string> args) {
  const Split sp = split_args(args, 1);
  Common c;
  io::ArgParser p("dvpf_topic info TOPIC",
                  "Shows a topic's type, the QoS each publisher offers and each subscriber "
                  "requests, and which of them match.");
  add_common(p, c);
  if (!p.parse(sp.options)) {
    std::cout << p.help();
    return 0;
  }
  if (sp.positional.empty()) throw io::UsageError("info: missing TOPIC");
  const std::string& topic = sp.positional[0];
  Session s = open_session(c, args);
  wait_discovery(s.wait_s, [] { return false; });
  const auto eps = endpoints_on(*s.participant, topic);
  if (eps.empty()) {
    std::cerr << "no publisher or subscriber of '" << topic << "' discovered within " << s.wait_s
              << " s\n";
    return 1;
  }
  std::set<std::string> types;
  std::vector<tr::EndpointInfo> writers, readers;
  for (const auto& e : eps) {
    types.insert(e.type_name);
    (e.is_writer ? writers : readers).push_back(e);
  }
  std::cout << "topic: " << topic << "\ntype:";
  for (const auto& t : types) std::cout << " " << t;
  std::cout << (types.size() > 1 ? "   # WARNING: several types on one topic" : "") << "\n";
  std::cout << "publishers: " << writers.size() << "\n";
  for (const auto& w : writers) {
    int matched = 0;
    for (const auto& r : readers) matched += tr::qos_compatible(w.qos, r.qos) ? 1 : 0;
    std::cout << "  - guid: " << w.guid << "\n    vendor: " << w.vendor
              << "\n    participant: " << w.participant_guid << "\n    qos: " << qos_text(w.qos)
              << "\n    matched subscribers: " << matched << " of " << readers.size() << "\n";
  }
  std::cout << "subscribers: " << readers.size() << "\n";
  for (const auto& r : readers) {
    int matched = 0;
    for (const auto& w : writers) matched += tr::qos_compatible(w.qos, r.qos) ? 1 : 0;
    std::cout << "  - guid: " << r.guid << "\n    vendor: " << r.vendor
              << "\n    participant: " << r.participant_guid << "\n    qos: " << qos_text(r.qos)
              << "\n    matched publishers: " << matched << " of " << writers.size() << "\n";
  }
  return 0;
}

// ---------------------------------------------------------------- echo

int cmd_echo(std::span<const std::string> args) {
  const Split sp = split_args(args, 1);
  Common c;
  bool once = false, csv = false, all = false;
  std::uint64_t count = 0;
  double timeout_s = 0.0;
  std::vector<std::string> fields;
  std::string type;
  io::ArgParser p("dvpf_topic echo TOPIC",
                  "Prints the messages of a topic, decoded (one YAML-like block per message, or "
                  "CSV rows), until Ctrl-C, --once or --count.");
  add_common(p, c);
  p.flag("--once", "print one message and exit", &once);
  p.option("--count", "N", "exit after N messages", &count);
  p.list("--field", "PATH", "print only these fields (e.g. x_m header.stamp_ns)", &fields);
  p.flag("--csv", "CSV: a header line, then one row per message", &csv);
  p.flag("--all-elements", "print every element of sequences (default: max_elements)", &all);
  p.option("--timeout-s", "S", "fail (exit 1) when no message came for S seconds (0: wait)",
           &timeout_s);
  p.option("--type", "TYPE", "type name when no publisher is discovered yet", &type);
  if (!p.parse(sp.options)) {
    std::cout << p.help();
    return 0;
  }
  if (sp.positional.empty()) throw io::UsageError("echo: missing TOPIC");
  if (once) count = 1;
  const std::string& topic = sp.positional[0];
  Session s = open_session(c, args);
  type = topic_type(s, topic, type, true);
  const msg::MsgKind kind = kind_or_throw(type);
  Collector col(*s.participant, topic, type, reader_qos(s, topic, 100));
  dvpf::topic::FlattenOptions fo;
  fo.max_elements = all ? 0 : static_cast<std::size_t>(s.params.max_elements);
  std::uint64_t printed = 0, undecodable = 0;
  bool header_done = false;
  auto last = Clock::now();
  while (!io::stop_requested() && (count == 0 || printed < count)) {
    for (tr::RawSample& raw : col.wait(std::chrono::milliseconds(100))) {
      if (count != 0 && printed >= count) break;
      std::vector<dvpf::topic::Field> f;
      try {
        msg::visit_kind(kind, [&](auto t) {
          using T = typename decltype(t)::type;
          f = dvpf::topic::flatten(msg::cdr::decode<T>(raw.bytes), fo);
        });
      } catch (const msg::cdr::DecodeError& e) {
        if (++undecodable <= 5) io::log_warn("undecodable sample on ", topic, ": ", e.what());
        continue;
      }
      f = dvpf::topic::select(f, fields);
      if (csv) {
        if (!header_done) std::cout << dvpf::topic::csv_header(f);
        header_done = true;
        std::cout << dvpf::topic::csv_row(f);
      } else {
        std::cout << dvpf::topic::to_text(f);
      }
      std::cout << std::flush;
      ++printed;
      last = Clock::now();
    }
    if (timeout_s > 0.0 && Clock::now() - last > std::chrono::duration<double>(timeout_s)) {
      std::cerr << "no message on '" << topic << "' for " << timeout_s << " s\n";
      return 1;
    }
  }
  return 0;
}

// ---------------------------------------------------------------- hz / bw

struct Stats {
  double rate_hz = 0.0, mean_ms = 0.0, min_ms = 0.0, max_ms = 0.0, std_ms = 0.0;
  double bytes_per_s = 0.0, mean_bytes = 0.0;
  std::size_t min_bytes = 0, max_bytes = 0, n = 0;
};

Stats window_stats(const std::deque<std::pair<std::int64_t, std::size_t>>& w) {
  Stats st;
  st.n = w.size();
  if (w.size() < 2) return st;
  std::vector<double> dt;
  for (std::size_t i = 1; i < w.size(); ++i)
    dt.push_back(static_cast<double>(w[i].first - w[i - 1].first) * 1e-6);
  double sum = 0.0;
  for (double d : dt) sum += d;
  st.mean_ms = sum / static_cast<double>(dt.size());
  st.min_ms = *std::min_element(dt.begin(), dt.end());
  st.max_ms = *std::max_element(dt.begin(), dt.end());
  double var = 0.0;
  for (double d : dt) var += (d - st.mean_ms) * (d - st.mean_ms);
  st.std_ms = std::sqrt(var / static_cast<double>(dt.size()));
  st.rate_hz = st.mean_ms > 0.0 ? 1000.0 / st.mean_ms : 0.0;
  std::size_t bytes = 0;
  st.min_bytes = w.front().second;
  for (const auto& [t, b] : w) {
    bytes += b;
    st.min_bytes = std::min(st.min_bytes, b);
    st.max_bytes = std::max(st.max_bytes, b);
  }
  st.mean_bytes = static_cast<double>(bytes) / static_cast<double>(w.size());
  const double span_s = static_cast<double>(w.back().first - w.front().first) * 1e-9;
  // Bytes of the samples after the first over the span they arrived in.
  st.bytes_per_s = span_s > 0.0 ? static_cast<double>(bytes - w.front().second) / span_s : 0.0;
  return st;
}

int rate_command(std::span<const std::string> args, bool bandwidth) {
  const Split sp = split_args(args, 1);
  Common c;
  int window = 0;
  double duration_s = 0.0, period_s = 1.0;
  std::string type;
  io::ArgParser p(bandwidth ? "dvpf_topic bw TOPIC" : "dvpf_topic hz TOPIC",
                  bandwidth ? "Prints a topic's bandwidth (bytes per second, message sizes) and "
                              "arrival jitter over a sliding window, every period."
                            : "Prints a topic's message rate and its jitter (period mean, min, "
                              "max, standard deviation) over a sliding window, every period.");
  add_common(p, c);
  p.option("--window", "N", "samples in the window (default: window, 100)", &window);
  p.option("--duration-s", "S", "exit after S seconds (0: until Ctrl-C)", &duration_s);
  p.option("--period-s", "S", "print every S seconds (default 1)", &period_s);
  p.option("--type", "TYPE", "type name when no publisher is discovered yet", &type);
  if (!p.parse(sp.options)) {
    std::cout << p.help();
    return 0;
  }
  if (sp.positional.empty()) throw io::UsageError("missing TOPIC");
  if (!(period_s > 0.0)) throw io::UsageError("--period-s must be > 0");
  const std::string& topic = sp.positional[0];
  Session s = open_session(c, args);
  if (window == 0) window = s.params.window;
  if (window < 2) throw io::UsageError("--window must be >= 2");
  type = topic_type(s, topic, type, true);
  Collector col(*s.participant, topic, type, reader_qos(s, topic, 1000));
  std::deque<std::pair<std::int64_t, std::size_t>> w;  // (received ns, bytes)
  const auto start = Clock::now();
  auto next =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
  std::uint64_t total = 0;
  while (!io::stop_requested()) {
    for (const tr::RawSample& r : col.wait(std::chrono::milliseconds(20))) {
      w.emplace_back(r.received_ns, r.bytes.size());
      ++total;
      while (w.size() > static_cast<std::size_t>(window)) w.pop_front();
    }
    const auto now = Clock::now();
    if (now >= next) {
      next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
      const Stats st = window_stats(w);
      if (st.n < 2) {
        std::cout << "no messages yet (" << total << " received)\n" << std::flush;
      } else if (bandwidth) {
        std::printf(
            "bandwidth %.1f B/s, message size mean %.0f B, min %zu B, max %zu B; "
            "arrival jitter std dev %.3f ms (window %zu, %llu received)\n",
            st.bytes_per_s, st.mean_bytes, st.min_bytes, st.max_bytes, st.std_ms, st.n,
            static_cast<unsigned long long>(total));
        std::fflush(stdout);
      } else {
        std::printf(
            "average rate %.3f Hz, period mean %.3f ms, min %.3f ms, max %.3f ms, "
            "std dev %.3f ms (window %zu, %llu received)\n",
            st.rate_hz, st.mean_ms, st.min_ms, st.max_ms, st.std_ms, st.n,
            static_cast<unsigned long long>(total));
        std::fflush(stdout);
      }
    }
    if (duration_s > 0.0 && now - start >= std::chrono::duration<double>(duration_s)) break;
  }
  return 0;
}

// ---------------------------------------------------------------- pub

// The QoS of a DVPF topic (topics.hpp), or one that every discovered subscriber accepts.
tr::Qos writer_qos(const Session& s, const std::string& topic) {
  static const std::map<std::string, tr::Qos (*)()> known = {
      {dvpf::topics::kPose, dvpf::topics::pose_qos},
      {dvpf::topics::kVehicleStatus, dvpf::topics::status_qos},
      {dvpf::topics::kCameraCloud, dvpf::topics::cloud_qos},
      {dvpf::topics::kVelocityCommand, dvpf::topics::command_qos},
      {dvpf::topics::kHeartbeat, dvpf::topics::heartbeat_qos},
      {dvpf::topics::kClock, dvpf::topics::clock_qos},
      {dvpf::topics::kBelief, dvpf::topics::pose_qos},
      {dvpf::topics::kEstimate, dvpf::topics::pose_qos},
      {dvpf::topics::kTransitionModel, dvpf::topics::model_qos},
      {dvpf::topics::kPolicyField, dvpf::topics::model_qos},
  };
  if (auto it = known.find(topic); it != known.end()) return it->second();
  tr::Qos q = tr::Qos::status(10);
  for (const auto& e : endpoints_on(*s.participant, topic)) {
    if (e.is_writer) continue;
    if (e.qos.durability == tr::Durability::kTransientLocal) {
      q.durability = tr::Durability::kTransientLocal;
    }
    if (e.qos.deadline > tr::Duration::zero() &&
        (q.deadline == tr::Duration::zero() || e.qos.deadline < q.deadline)) {
      q.deadline = e.qos.deadline;
    }
  }
  return q;
}

int cmd_pub(std::span<const std::string> args) {
  const Split sp = split_args(args, 2);
  Common c;
  double rate_hz = 0.0, linger_s = 0.5;
  std::uint64_t count = 0;
  std::string type;
  bool keep_stamp = false;
  io::ArgParser p("dvpf_topic pub TOPIC YAML",
                  "Publishes a message given as YAML (e.g. '{vx_mps: 0.2}'; missing fields are "
                  "0 / empty; header.stamp_ns 0 becomes the current time) once, or at a rate "
                  "until Ctrl-C or --count. For testing: publishing on dvpf/vehicle/cmd_vel "
                  "moves the vehicle.");
  add_common(p, c);
  p.option("--rate", "HZ", "publish at this rate (0: once)", &rate_hz);
  p.option("--count", "N", "with --rate: stop after N messages", &count);
  p.option("--type", "TYPE", "type name (default: discovered, or the DVPF topic table)", &type);
  p.option("--linger-s", "S", "stay on the bus this long after the last message (delivery)",
           &linger_s);
  p.flag("--keep-stamp", "do not replace header.stamp_ns 0 with the current time", &keep_stamp);
  if (!p.parse(sp.options)) {
    std::cout << p.help();
    return 0;
  }
  if (sp.positional.size() < 2) throw io::UsageError("pub: needs TOPIC and YAML");
  if (!(rate_hz >= 0.0)) throw io::UsageError("--rate must be >= 0");
  const std::string& topic = sp.positional[0];
  if (topic == dvpf::topics::kVelocityCommand) {
    std::cerr << "WARNING: publishing on " << topic
              << " commands the vehicle: the vehicle link flies these velocities (saturated to "
                 "its limits) and holds, then lands, when they stop. Use only on a simulated "
                 "vehicle or with the vehicle secured.\n";
  }
  Session s = open_session(c, args);
  type = topic_type(s, topic, type, false);
  const msg::MsgKind kind = kind_or_throw(type);
  std::vector<std::uint8_t> bytes;
  const auto encode = [&](std::int64_t now_ns) {
    msg::visit_kind(kind, [&](auto t) {
      using T = typename decltype(t)::type;
      T m = dvpf::topic::from_yaml<T>(sp.positional[1]);
      if constexpr (requires { m.header.stamp_ns; }) {  // every type but Clock
        if (!keep_stamp && m.header.stamp_ns == 0) m.header.stamp_ns = now_ns;
      }
      bytes = msg::cdr::encode(m);
    });
  };
  encode(0);  // validates the YAML before anything is published
  auto writer = s.participant->create_raw_writer(topic, type, writer_qos(s, topic));
  // Wait for the subscribers discovery knows of (bounded), so a single message is not lost.
  int readers = 0;
  for (const auto& e : endpoints_on(*s.participant, topic)) readers += e.is_writer ? 0 : 1;
  wait_discovery(s.wait_s, [&] { return writer->matched() >= std::max(1, readers); });
  std::uint64_t sent = 0, failed = 0;
  const auto period = rate_hz > 0.0 ? std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(1.0 / rate_hz))
                                    : Clock::duration::zero();
  auto next = Clock::now();
  while (!io::stop_requested()) {
    encode(dvpf::node::system_now_ns());
    (writer->write(bytes) ? sent : failed) += 1;
    if (rate_hz <= 0.0 || (count > 0 && sent + failed >= count)) break;
    next += period;
    std::this_thread::sleep_until(next);  // the publishing rate, not a wait for a condition
  }
  std::cerr << "published " << sent << " message(s) of " << type << " on " << topic << " to "
            << writer->matched() << " subscriber(s)" << (failed ? ", failed " : "")
            << (failed ? std::to_string(failed) : "") << "\n";
  wait_discovery(linger_s, [] { return io::stop_requested(); });
  return failed == 0 ? 0 : 1;
}

// ---------------------------------------------------------------- monitor

int cmd_monitor(std::span<const std::string> args) {
  Common c;
  double lost_after_s = 3.0, table_period_s = 5.0, duration_s = 0.0;
  io::ArgParser p("dvpf_topic monitor",
                  "Watches the system: every node's heartbeat (dvpf/heartbeat: up, LOST after "
                  "--lost-after-s without one, back; health and detail) and the vehicle status "
                  "(mode, failsafe). Prints one line per event as it happens and the table of "
                  "all nodes every --table-period-s, until Ctrl-C or --duration-s; a summary at "
                  "the end.");
  add_common(p, c);
  p.option("--lost-after-s", "S", "a node is LOST after S s without a heartbeat (default 3)",
           &lost_after_s);
  p.option("--table-period-s", "S", "print the table every S s (0: only at the end; default 5)",
           &table_period_s);
  p.option("--duration-s", "S", "stop after S seconds (0: until Ctrl-C)", &duration_s);
  if (!p.parse(args)) {
    std::cout << p.help();
    return 0;
  }
  if (!(table_period_s >= 0.0)) throw io::UsageError("monitor: --table-period-s must be >= 0");
  if (!(duration_s >= 0.0)) throw io::UsageError("monitor: --duration-s must be >= 0");
  dvpf::topic::SystemMonitor mon(lost_after_s);
  Session s = open_session(c, args);
  auto beats = s.participant->create_subscriber<msg::Heartbeat>(dvpf::topics::kHeartbeat,
                                                                dvpf::topics::heartbeat_qos());
  auto statuses = s.participant->create_subscriber<msg::VehicleStatus>(dvpf::topics::kVehicleStatus,
                                                                       dvpf::topics::status_qos());
  const auto start = Clock::now();
  auto next_table = start + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(table_period_s));
  auto print = [](const std::vector<std::string>& events) {
    for (const std::string& e : events) std::cout << "[monitor] " << e << "\n";
    if (!events.empty()) std::cout << std::flush;
  };
  while (!io::stop_requested()) {
    const auto now = Clock::now();
    if (duration_s > 0.0 && now - start >= std::chrono::duration<double>(duration_s)) break;
    // Waits on the heartbeats (the busier topic), at most 50 ms, then drains both.
    if (auto hb = beats->wait_take(std::chrono::milliseconds(50))) {
      print(mon.on_heartbeat(*hb, Clock::now()));
    }
    while (auto hb = beats->take()) print(mon.on_heartbeat(*hb, Clock::now()));
    while (auto st = statuses->take()) print(mon.on_status(*st, Clock::now()));
    print(mon.tick(Clock::now()));
    if (table_period_s > 0.0 && now >= next_table) {
      std::cout << mon.table(now) << std::flush;
      next_table += std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(table_period_s));
    }
  }
  std::cout << "[monitor] summary after "
            << std::chrono::duration<double>(Clock::now() - start).count() << " s\n"
            << mon.table(Clock::now()) << std::flush;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<io::Subcommand> commands = {
      {"list", "topics on the domain: type names, publishers (vendors), subscribers", cmd_list},
      {"echo", "print a topic's messages (decoded; --once, --field, --csv)", cmd_echo},
      {"hz", "message rate and jitter", [](auto a) { return rate_command(a, false); }},
      {"bw", "bandwidth, message sizes and jitter", [](auto a) { return rate_command(a, true); }},
      {"info", "type, QoS per publisher and subscriber, matches", cmd_info},
      {"pub", "publish a message (YAML) once or at a rate", cmd_pub},
      {"monitor", "every node's heartbeat (up, LOST, back, health) and the vehicle status",
       cmd_monitor},
  };
  return io::run_subcommands("dvpf_topic",
                             "Topic introspection on the DVPF DDS domain (either vendor).",
                             commands, argc, argv);
}
