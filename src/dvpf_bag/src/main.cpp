// dvpf_bag: record, info, play, reindex and export of DVPF DDS traffic, as `ros2 bag` does for
// ROS 2, on either vendor, in rosbag2's sqlite3 layout (see README.md).
#include <chrono>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <set>
#include <span>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "dvpf/bag/bag_reader.hpp"
#include "dvpf/bag/error.hpp"
#include "dvpf/bag/export_csv.hpp"
#include "dvpf/bag/player.hpp"
#include "dvpf/bag/recorder.hpp"
#include "dvpf/core/duration.hpp"
#include "dvpf/io/args.hpp"
#include "dvpf/io/atomic_file.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/stop_signal.hpp"
#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/host.hpp"
#include "dvpf/transport/topics.hpp"

namespace {

namespace tr = dvpf::transport;
namespace io = dvpf::io;
namespace bag = dvpf::bag;
using Clock = std::chrono::steady_clock;

// ---------------------------------------------------------------- parameters

// dvpf_bag parameters (--params FILE.yaml; every key optional; config/dvpf_bag.yaml):
//   reader_depth: 1000          # record: keep-last depth of each raw reader
//   max_bag_size: 0             # record: split at this many bytes (0: never)
//   max_bag_duration_s: 0.0     # record: split after this many seconds (0: never)
//   wait_for_readers_s: 2.0     # play: wait for discovered readers to match before playing
//   delay_s: 0.5                # play: then this long more (the readers' side of the match)
//   clock_hz: 100.0             # play --clock: rate of the published clock
//   dds: {vendor: cyclonedds, domain_id: 0}   # --dds / --domain-id / DVPF_DDS win
struct Params {
  int reader_depth = 1000;
  std::uint64_t max_bag_size = 0;
  double max_bag_duration_s = 0.0;
  double wait_for_readers_s = 2.0;
  double delay_s = 0.5;
  double clock_hz = 100.0;
  dvpf::node::CommonParams common = dvpf::node::CommonParams::named("dvpf_bag");
};

Params load_params(const std::string& file) {
  Params p;
  if (file.empty()) return p;
  const dvpf::node::YamlReader r(file);
  const YAML::Node root = r.load(dvpf::node::read_text_file(file));
  if (root.IsNull()) return p;
  auto keys = dvpf::node::YamlReader::common_keys();
  keys.insert({"reader_depth", "max_bag_size", "max_bag_duration_s", "wait_for_readers_s",
               "delay_s", "clock_hz"});
  r.check_keys(root, "", keys);
  r.get_common(root, &p.common);
  r.get(root, "", "reader_depth", &p.reader_depth);
  r.get(root, "", "max_bag_size", &p.max_bag_size);
  r.get(root, "", "max_bag_duration_s", &p.max_bag_duration_s);
  r.get(root, "", "wait_for_readers_s", &p.wait_for_readers_s);
  r.get(root, "", "delay_s", &p.delay_s);
  r.get(root, "", "clock_hz", &p.clock_hz);
  if (p.reader_depth < 1) r.fail("reader_depth", "must be >= 1");
  if (!(p.max_bag_duration_s >= 0.0)) r.fail("max_bag_duration_s", "must be >= 0");
  if (!(p.wait_for_readers_s >= 0.0)) r.fail("wait_for_readers_s", "must be >= 0");
  if (!(p.delay_s >= 0.0 && p.delay_s <= 60.0)) r.fail("delay_s", "must be in [0, 60]");
  if (!(p.clock_hz > 0.0 && p.clock_hz <= 10000.0)) r.fail("clock_hz", "must be in (0, 10000]");
  p.common.validate();
  return p;
}

struct Common {
  std::string params_file;
  std::string dds;
  int domain_id = -1;
};

void add_common(io::ArgParser& p, Common& c, bool dds) {
  p.option("--params", "FILE.yaml", "parameters (see config/dvpf_bag.yaml)", &c.params_file);
  if (dds) {
    p.option("--dds", "VENDOR", "cyclonedds | fastdds (default: env DVPF_DDS, then dds.vendor)",
             &c.dds);
    p.option("--domain-id", "N", "DDS domain id (default: env DVPF_DOMAIN_ID, then dds.domain_id)",
             &c.domain_id);
  }
  io::add_log_level_option(p);
}

// Splits positional arguments (anywhere) from options: "-o X" becomes "--output X"; options
// not in `flags` take one value.
struct Split {
  std::vector<std::string> positional;
  std::vector<std::string> options;
};
Split split_args(std::span<const std::string> args, const std::set<std::string>& flags) {
  Split s;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i];
    if (a == "-o") a = "--output";
    if (a == "-h" || a == "--help") {
      s.options.push_back("--help");
    } else if (a.rfind("--", 0) == 0) {
      s.options.push_back(a);
      if (!flags.count(a) && a.find('=') == std::string::npos && i + 1 < args.size()) {
        s.options.push_back(args[++i]);
      }
    } else {
      s.positional.push_back(a);
    }
  }
  return s;
}

std::unique_ptr<tr::Participant> open_participant(const Params& params,
                                                  std::span<const std::string> all_args) {
  tr::ParticipantOptions defaults;
  defaults.vendor = tr::parse_vendor(params.common.vendor);
  defaults.domain_id = params.common.domain_id;
  defaults.name = "dvpf_bag";
  std::vector<const char*> argv{"dvpf_bag"};
  for (const std::string& a : all_args) argv.push_back(a.c_str());
  const tr::ParticipantOptions o =
      tr::participant_options_from(static_cast<int>(argv.size()), argv.data(), defaults);
  if (o.vendor == tr::Vendor::kInProcess) throw io::UsageError("--dds inprocess has no raw access");
  return tr::make_participant(o);
}

// ---------------------------------------------------------------- record

// Who recorded a bag (its metadata's custom_data): the tool and its version, the host, when
// the recording started (system clock, ns) and the command line.
std::vector<std::pair<std::string, std::string>> recorded_by(std::span<const std::string> args) {
  std::string line = "dvpf_bag record";
  for (const std::string& a : args) {
    const bool plain = !a.empty() && a.find_first_of(" \t\"'\\") == std::string::npos;
    line += " " + (plain ? a : "'" + a + "'");
  }
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return {{"dvpf.recorded_by", std::string("dvpf_bag ") + DVPF_BAG_VERSION},
          {"dvpf.host", tr::host_name()},
          {"dvpf.record_started_ns",
           std::to_string(std::chrono::duration_cast<std::chrono::nanoseconds>(now).count())},
          {"dvpf.command_line", line}};
}

// `--output` with {time} (UTC start time, YYYY_MM_DD-HH_MM_SS) and {host} replaced.
std::string expand_output_name(std::string out) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y_%m_%d-%H_%M_%S", &utc);
  std::string host = dvpf::transport::host_name();
  if (host.empty()) host = "host";
  for (const auto& [key, value] : {std::pair<std::string, std::string>{"{time}", stamp},
                                   std::pair<std::string, std::string>{"{host}", host}}) {
    for (auto at = out.find(key); at != std::string::npos; at = out.find(key, at + value.size())) {
      out.replace(at, key.size(), value);
    }
  }
  return out;
}

int cmd_record(std::span<const std::string> args) {
  const Split sp = split_args(args, {"--all", "--use-sim-time"});
  Common c;
  bag::RecorderOptions ro;
  bool use_sim_time = false;
  double clock_wait_s = 10.0;
  std::string out, max_size_text;
  double max_duration_s = -1.0, duration_s = 0.0, status_s = 0.0;
  io::ArgParser p("dvpf_bag record -o DIR [--all | TOPIC...]",
                  "Records DDS topics (raw serialized samples, any DVPF type, writers of both "
                  "vendors) into a rosbag2-layout bag folder until Ctrl-C or --duration-s. "
                  "Topics are subscribed as soon as they are discovered, with a QoS every "
                  "writer accepts (latched topics from their transient-local sample).");
  p.option("--output", "DIR",
           "bag folder to create (also -o); must not exist or be empty; {time} in it becomes "
           "the start time (UTC, YYYY_MM_DD-HH_MM_SS, as rosbag2 names bags) and {host} this "
           "host's name, so a launch file can record a new bag at every start",
           &out)
      .required();
  p.flag("--all", "record every topic discovered", &ro.all);
  p.option("--exclude", "REGEX", "never record topics matching it", &ro.exclude_regex);
  p.option("--max-bag-size", "BYTES", "split into the next file at this size (0: never)",
           &max_size_text);
  p.option("--max-bag-duration", "S", "split into the next file after S seconds (0: never)",
           &max_duration_s);
  p.option("--duration-s", "S", "stop after S seconds (0: until Ctrl-C)", &duration_s);
  p.option("--status-period-s", "S", "log the counts every S seconds (0: only at the end)",
           &status_s);
  p.flag("--use-sim-time",
         "stamp messages with the time on dvpf/clock (dvpf_bag play --clock) instead of their "
         "receive time; recording starts with the first clock message",
         &use_sim_time);
  p.option("--clock-wait-s", "S",
           "with --use-sim-time: give up when no clock arrives within S seconds (default 10)",
           &clock_wait_s);
  add_common(p, c, true);
  if (!p.parse(sp.options)) {
    std::cout << p.help() << "  TOPIC...                  topics to record (DDS names)\n";
    return 0;
  }
  out = expand_output_name(out);
  ro.topics = sp.positional;
  if (ro.all && !ro.topics.empty())
    throw io::UsageError("record: --all and TOPICs exclude each other");
  if (!ro.all && ro.topics.empty()) throw io::UsageError("record: give TOPICs or --all");
  const Params params = load_params(c.params_file);
  ro.reader_depth = params.reader_depth;
  ro.writer.max_bag_size_bytes = params.max_bag_size;
  if (!max_size_text.empty()) {
    try {
      ro.writer.max_bag_size_bytes = std::stoull(max_size_text);
    } catch (const std::exception&) {
      throw io::UsageError("--max-bag-size '" + max_size_text + "': expected bytes");
    }
  }
  const double dur = max_duration_s >= 0.0 ? max_duration_s : params.max_bag_duration_s;
  if (!(dur >= 0.0)) throw io::UsageError("--max-bag-duration must be >= 0");
  if (!(dur <= dvpf::core::kMaxDurationSeconds)) {
    throw io::UsageError("--max-bag-duration must be at most 9.2e9 s");
  }
  ro.writer.max_bag_duration_ns = dvpf::core::to_nanos(dur);
  ro.writer.custom_data = recorded_by(args);
  if (!(clock_wait_s > 0.0)) throw io::UsageError("--clock-wait-s: must be > 0");
  auto participant = open_participant(params, args);
  std::unique_ptr<dvpf::node::NodeClock> clock;
  if (use_sim_time) {
    clock = std::make_unique<dvpf::node::NodeClock>(*participant);
    io::log_info("waiting up to ", clock_wait_s, " s for the clock on ", dvpf::topics::kClock);
    if (!clock->wait_started(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(clock_wait_s)))) {
      io::log_error("dvpf_bag record --use-sim-time: no clock on ", dvpf::topics::kClock,
                    " within ", clock_wait_s, " s (is a 'dvpf_bag play --clock' running?)");
      return 1;
    }
    ro.now_ns = [&clock] { return clock->now_ns(); };
  }
  bag::Recorder rec(*participant, out, ro);
  io::log_info("recording into ", out, " (", participant->vendor(), ", domain ",
               participant->domain_id(), "); Ctrl-C stops");
  const auto start = Clock::now();
  auto next_status = start;
  while (!io::stop_requested()) {
    if (duration_s > 0.0 && Clock::now() - start >= std::chrono::duration<double>(duration_s))
      break;
    if (!rec.error().empty()) break;
    if (status_s > 0.0 && Clock::now() >= next_status) {
      next_status +=
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(status_s));
      const auto st = rec.stats();
      io::log_info("topics ", st.topics.size(), ", received ", st.received, ", written ",
                   st.written);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the stop / status loop
  }
  try {
    rec.stop();
  } catch (const bag::BagError& e) {
    io::log_error("dvpf_bag record: ", e.what());
    return 1;
  }
  const auto st = rec.stats();
  std::string per;
  for (const auto& [t, n] : st.per_topic) per += " " + t + "=" + std::to_string(n);
  io::log_info("recorded ", st.written, " messages of ", st.topics.size(), " topics into ", out,
               ":", per);
  return 0;
}

// ---------------------------------------------------------------- info / reindex

int cmd_info(std::span<const std::string> args) {
  const Split sp = split_args(args, {"--count"});
  Common c;
  bool count = false;
  io::ArgParser p("dvpf_bag info DIR",
                  "Shows a bag's files, size, duration, start and end, message count and its "
                  "topics with type, count and serialization format (like ros2 bag info).");
  p.flag("--count",
         "count the messages in the files too (slow for big bags; correct after "
         "a crash)",
         &count);
  add_common(p, c, false);
  if (!p.parse(sp.options)) {
    std::cout << p.help();
    return 0;
  }
  if (sp.positional.size() != 1) throw io::UsageError("info: give one bag folder");
  bag::BagReader r(sp.positional[0]);
  std::cout << bag::info_text(r);
  if (count) {
    std::cout << "Messages in the files:\n";
    for (const auto& [t, n] : r.count_messages()) std::cout << "  " << t << ": " << n << "\n";
  }
  return 0;
}

int cmd_reindex(std::span<const std::string> args) {
  const Split sp = split_args(args, {});
  Common c;
  io::ArgParser p("dvpf_bag reindex DIR",
                  "Rebuilds metadata.yaml from the bag's database files (after a crash or a "
                  "kill: the files hold every committed message).");
  add_common(p, c, false);
  if (!p.parse(sp.options)) {
    std::cout << p.help();
    return 0;
  }
  if (sp.positional.size() != 1) throw io::UsageError("reindex: give one bag folder");
  const bag::BagMetadata m = bag::reindex(sp.positional[0]);
  io::log_info("reindexed ", sp.positional[0], ": ", m.files.size(), " file(s), ", m.message_count,
               " messages, ", m.topics_with_message_count.size(), " topics");
  return 0;
}

// ---------------------------------------------------------------- play

int cmd_play(std::span<const std::string> args) {
  Common c;
  bag::PlayerOptions po;
  std::vector<std::string> remaps;
  double wait_s = -1.0, delay_s = -1.0, clock_hz = -1.0;
  bool clock = false;
  io::ArgParser p("dvpf_bag play DIR",
                  "Publishes a bag's messages with the recorded QoS and timing (scaled by the "
                  "rate), latched topics first, on either vendor (independent of the one that "
                  "recorded). Ctrl-C stops.");
  p.option("--rate", "R", "playback speed factor (> 0; default 1)", &po.rate);
  p.flag("--loop", "start over at the end, until Ctrl-C", &po.loop);
  p.option("--start-offset", "S", "skip the first S seconds", &po.start_offset_s);
  p.list("--topics", "TOPIC", "play only these topics", &po.topics);
  p.list("--remap", "FROM:=TO", "publish a recorded topic on another name", &remaps);
  p.option("--wait-for-readers-s", "S",
           "wait up to S for each topic to match a reader and every discovered one (default "
           "wait_for_readers_s, 2)",
           &wait_s);
  p.option("--delay-s", "S",
           "then wait S more before the first message: readers match a new writer a moment "
           "after it matched them and drop what comes before (default delay_s, 0.5)",
           &delay_s);
  p.flag("--ignore-type-hash", "play types whose definition changed (warning only)",
         &po.ignore_type_hash);
  p.flag("--clock",
         "publish the bag's time on dvpf/clock while playing (nodes with use_sim_time run on "
         "it, also at --rate 2)",
         &clock);
  p.option("--clock-hz", "HZ", "rate of --clock (default clock_hz, 100)", &clock_hz);
  add_common(p, c, true);
  // --topics and --remap are lists: re-split so that their values are not positional.
  std::vector<std::string> opts;
  std::vector<std::string> positional;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--topics" || a == "--remap") {
      opts.push_back(a);
      while (i + 1 < args.size() && args[i + 1].rfind("--", 0) != 0) opts.push_back(args[++i]);
    } else if (a.rfind("--", 0) == 0 || a == "-h") {
      opts.push_back(a);
      if (a != "--loop" && a != "--ignore-type-hash" && a != "--clock" && a != "--help" &&
          a != "-h" && a.find('=') == std::string::npos && i + 1 < args.size()) {
        opts.push_back(args[++i]);
      }
    } else {
      positional.push_back(a);
    }
  }
  if (!p.parse(opts)) {
    std::cout << p.help();
    return 0;
  }
  if (positional.size() != 1) throw io::UsageError("play: give one bag folder");
  try {
    po.remap = bag::parse_remaps(remaps);
  } catch (const std::invalid_argument& e) {
    throw io::UsageError(e.what());
  }
  const Params params = load_params(c.params_file);
  po.wait_for_readers_s = wait_s >= 0.0 ? wait_s : params.wait_for_readers_s;
  if (p.given("--delay-s") && !(delay_s >= 0.0 && delay_s <= 60.0)) {
    throw io::UsageError("--delay-s: must be in [0, 60]");
  }
  po.delay_s = delay_s >= 0.0 ? delay_s : params.delay_s;
  if (p.given("--clock-hz") && !(clock_hz > 0.0 && clock_hz <= 10000.0)) {
    throw io::UsageError("--clock-hz: must be in (0, 10000]");
  }
  if (p.given("--clock-hz") && !clock) throw io::UsageError("--clock-hz needs --clock");
  po.clock_hz = clock ? (clock_hz > 0.0 ? clock_hz : params.clock_hz) : 0.0;
  po.should_stop = [] { return io::stop_requested(); };
  po.on_progress = [](double pos, double dur) { io::log_info("playing ", pos, " / ", dur, " s"); };
  bag::BagReader reader(positional[0]);
  auto participant = open_participant(params, args);
  bag::Player player(*participant, reader, po);
  const bag::PlayStats st = player.play();
  for (const auto& problem : reader.problems()) io::log_warn(problem);
  io::log_info("published ", st.published, " messages", st.failed ? ", failed " : "",
               st.failed ? std::to_string(st.failed) : "", ", skipped ", st.corrupt_skipped,
               " corrupt", st.loops ? ", loops " + std::to_string(st.loops) : "",
               st.stopped ? " (stopped)" : "",
               po.clock_hz > 0.0 ? ", clock messages " + std::to_string(st.clock_published) : "");
  if (st.unacknowledged_topics > 0) {
    io::log_warn(st.unacknowledged_topics,
                 " topic(s): not every reliable reader acknowledged the last samples within ",
                 po.wait_for_readers_s, " s");
  }
  return st.failed == 0 ? 0 : 1;
}

// ---------------------------------------------------------------- export

int cmd_export(std::span<const std::string> args) {
  const Split sp = split_args(args, {"--csv"});
  Common c;
  bool csv = false;
  std::string out;
  bag::CsvExportOptions eo;
  io::ArgParser p("dvpf_bag export DIR --csv --output FILE.csv",
                  "Turns a recorded flight into the demonstration CSV dvpf_learn reads: one "
                  "row per pose (t_s, x, y, z, yaw) with the commanded velocity in effect "
                  "(vx, vy, vz, yaw_rate; zero-order hold).");
  p.flag("--csv", "demonstration CSV (the only format)", &csv);
  p.option("--output", "FILE", "CSV file to write (also -o)", &out).required();
  p.option("--pose-topic", "TOPIC", "PoseStamped topic (default dvpf/vehicle/pose)",
           &eo.pose_topic);
  p.option("--command-topic", "TOPIC",
           "VelocityCommand topic (default dvpf/vehicle/cmd_vel; '' : none)", &eo.command_topic);
  add_common(p, c, false);
  if (!p.parse(sp.options)) {
    std::cout << p.help();
    return 0;
  }
  if (!csv) throw io::UsageError("export: give --csv");
  if (sp.positional.size() != 1) throw io::UsageError("export: give one bag folder");
  bag::BagReader r(sp.positional[0]);
  bag::CsvExportStats st;
  const std::string text = bag::export_demonstration_csv(r, eo, &st);
  io::write_file_atomic(out, text);
  io::log_info("wrote ", st.rows, " rows (", st.commands, " commands, ", st.undecodable,
               " undecodable) to ", out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<io::Subcommand> commands = {
      {"record", "record topics into a bag (rosbag2 sqlite3 layout)", cmd_record},
      {"info", "files, duration, messages and topics of a bag", cmd_info},
      {"play", "publish a bag's messages with their timing", cmd_play},
      {"reindex", "rebuild metadata.yaml from the database files", cmd_reindex},
      {"export", "a recorded flight as a demonstration CSV (--csv)", cmd_export},
  };
  return io::run_subcommands("dvpf_bag",
                             "Record and replay of the DVPF DDS domain (either vendor), in "
                             "rosbag2's sqlite3 bag layout.",
                             commands, argc, argv);
}
