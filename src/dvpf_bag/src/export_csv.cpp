#include "dvpf/bag/export_csv.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>
#include <system_error>

#include "dvpf/bag/error.hpp"
#include "dvpf/bag/type_registry.hpp"
#include "dvpf/io/io_error.hpp"
#include "dvpf/msg/cdr.hpp"
#include "time_span.hpp"

namespace dvpf::bag {

namespace {
void require_type(const BagReader& r, const std::string& topic, const char* dds) {
  const auto it = r.topics().find(topic);
  if (it == r.topics().end()) {
    throw BagError(r.dir().string() + ": no topic '" + topic + "' in the bag");
  }
  if (it->second.type != ros_type_name(dds)) {
    throw BagError(r.dir().string() + ": topic '" + topic + "' has type '" + it->second.type +
                   "', expected '" + ros_type_name(dds) + "'");
  }
}

// Shortest decimal that parses back (std::from_chars, as dvpf_io does) to the same double.
void append_double(std::string& out, double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  if (ec != std::errc()) throw BagError("export: cannot format a value");  // unreachable
  out.append(buf, end);
}

// The exact decimal of a non-negative nanosecond span in seconds (9 decimals): parses to the
// correctly rounded double of span / 1e9, the value to_raw_trajectory computes.
void append_seconds(std::string& out, std::int64_t span) {
  char buf[64];
  const auto n =
      std::snprintf(buf, sizeof(buf), "%lld.%09lld", static_cast<long long>(span / 1'000'000'000),
                    static_cast<long long>(span % 1'000'000'000));
  out.append(buf, static_cast<std::size_t>(n));
}

double seconds_of(std::int64_t span) { return static_cast<double>(span) / 1e9; }
}  // namespace

DemonstrationRows read_demonstration_rows(BagReader& reader, const CsvExportOptions& o) {
  DemonstrationRows out;
  out.source = reader.dir().string();
  require_type(reader, o.pose_topic, msg::MsgTraits<msg::PoseStamped>::name);
  out.with_command = !o.command_topic.empty();
  std::set<std::string> topics = {o.pose_topic};
  if (out.with_command) {
    require_type(reader, o.command_topic, msg::MsgTraits<msg::VelocityCommand>::name);
    topics.insert(o.command_topic);
  }
  // Poses and commands by their header stamps (receive order may differ slightly).
  std::vector<msg::PoseStamped> poses;
  std::vector<msg::VelocityCommand> cmds;
  reader.set_topics(topics);
  reader.seek(0);
  BagMessage m;
  while (reader.next(m)) {
    try {
      if (m.topic == o.pose_topic) {
        poses.push_back(msg::cdr::decode<msg::PoseStamped>(m.data));
      } else {
        cmds.push_back(msg::cdr::decode<msg::VelocityCommand>(m.data));
      }
    } catch (const msg::cdr::DecodeError&) {
      ++out.stats.undecodable;
    }
  }
  reader.set_topics({});
  const auto by_stamp = [](const auto& a, const auto& b) {
    return a.header.stamp_ns < b.header.stamp_ns;
  };
  std::stable_sort(poses.begin(), poses.end(), by_stamp);
  std::stable_sort(cmds.begin(), cmds.end(), by_stamp);
  if (poses.empty()) throw BagError(out.source + ": no poses on '" + o.pose_topic + "'");
  if (out.with_command && cmds.empty()) {
    throw BagError(out.source + ": no commands on '" + o.command_topic +
                   "' (the actions would all be zero); record the command topic, name "
                   "another, or give none to use the executed velocities");
  }
  out.rows.reserve(poses.size());
  std::size_t c = 0;
  for (const auto& p : poses) {
    while (c < cmds.size() && cmds[c].header.stamp_ns <= p.header.stamp_ns) ++c;
    DemonstrationRow row;
    row.stamp_ns = p.header.stamp_ns;
    row.x_m = p.x_m;
    row.y_m = p.y_m;
    row.z_m = p.z_m;
    row.yaw_rad = p.yaw_rad;
    if (out.with_command && c > 0) {
      const msg::VelocityCommand& v = cmds[c - 1];
      row.vx_mps = v.vx_mps;
      row.vy_mps = v.vy_mps;
      row.vz_mps = v.vz_mps;
      row.yaw_rate_radps = v.yaw_rate_radps;
    }
    out.rows.push_back(row);
  }
  out.stats.rows = out.rows.size();
  out.stats.commands = cmds.size();
  return out;
}

std::string format_demonstration_csv(const DemonstrationRows& d) {
  std::string out = d.with_command ? "t_s,x,y,z,yaw,vx,vy,vz,yaw_rate\n" : "t_s,x,y,z,yaw\n";
  if (d.rows.empty()) return out;
  const std::int64_t t0 = d.rows.front().stamp_ns;
  for (const DemonstrationRow& r : d.rows) {
    append_seconds(out, span_ns(r.stamp_ns, t0));
    for (const double v : {r.x_m, r.y_m, r.z_m, r.yaw_rad}) {
      out += ',';
      append_double(out, v);
    }
    if (d.with_command) {
      for (const double v : {r.vx_mps, r.vy_mps, r.vz_mps, r.yaw_rate_radps}) {
        out += ',';
        append_double(out, v);
      }
    }
    out += '\n';
  }
  return out;
}

std::string export_demonstration_csv(BagReader& reader, const CsvExportOptions& options,
                                     CsvExportStats* stats) {
  const DemonstrationRows rows = read_demonstration_rows(reader, options);
  if (stats) *stats = rows.stats;
  return format_demonstration_csv(rows);
}

io::RawTrajectory to_raw_trajectory(const DemonstrationRows& d, const CsvExportOptions& o) {
  io::RawTrajectory raw;
  raw.source = d.source;
  if (d.rows.size() < 2) {
    throw BagError(d.source + ": " + std::to_string(d.rows.size()) + " pose(s) on '" +
                   o.pose_topic + "'; a demonstration needs at least two");
  }
  if (d.with_command) raw.commanded = {true, true, true, true};
  const std::int64_t t0 = d.rows.front().stamp_ns;
  std::vector<double> yaw;
  yaw.reserve(d.rows.size());
  for (std::size_t i = 0; i < d.rows.size(); ++i) {
    const DemonstrationRow& r = d.rows[i];
    const auto where = [&](const std::string& topic) {
      return d.source + ": topic '" + topic + "', stamp " + std::to_string(r.stamp_ns) + ": ";
    };
    if (i > 0 && r.stamp_ns <= d.rows[i - 1].stamp_ns) {
      throw BagError(where(o.pose_topic) + "two poses with the same header stamp");
    }
    const auto check = [&](double v, const char* name, const std::string& topic) {
      if (!std::isfinite(v) || std::abs(v) > io::kMaxCsvMagnitude) {
        std::ostringstream s;
        s.precision(17);
        s << where(topic) << (std::isfinite(v) ? "absurd " : "non-finite ") << name << " " << v;
        throw BagError(s.str());
      }
    };
    check(r.x_m, "x_m", o.pose_topic);
    check(r.y_m, "y_m", o.pose_topic);
    check(r.z_m, "z_m", o.pose_topic);
    check(r.yaw_rad, "yaw_rad", o.pose_topic);
    raw.t_s.push_back(seconds_of(span_ns(r.stamp_ns, t0)));
    raw.state.emplace_back(r.x_m, r.y_m, r.z_m, r.yaw_rad);
    yaw.push_back(r.yaw_rad);
    if (d.with_command) {
      check(r.vx_mps, "vx_mps", o.command_topic);
      check(r.vy_mps, "vy_mps", o.command_topic);
      check(r.vz_mps, "vz_mps", o.command_topic);
      check(r.yaw_rate_radps, "yaw_rate_radps", o.command_topic);
      raw.command.emplace_back(r.vx_mps, r.vy_mps, r.vz_mps, r.yaw_rate_radps);
    }
  }
  io::unwrap_angles(yaw);
  for (std::size_t i = 0; i < yaw.size(); ++i) raw.state[i][3] = yaw[i];
  return raw;
}

core::Demonstration load_demonstration(const std::filesystem::path& dir,
                                       const CsvExportOptions& options,
                                       const io::CsvImportOptions& import) {
  BagReader reader(dir);
  core::Demonstration demo =
      io::resample(to_raw_trajectory(read_demonstration_rows(reader, options), options), import);
  std::filesystem::path name = dir.lexically_normal();
  if (name.filename().empty()) name = name.parent_path();
  demo.name = name.filename().string();
  return demo;
}

bool is_bag_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) &&
         std::filesystem::is_regular_file(dir / "metadata.yaml", ec);
}

}  // namespace dvpf::bag
