#include "dvpf/bag/export_csv.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <sstream>

#include "dvpf/bag/error.hpp"
#include "dvpf/bag/type_registry.hpp"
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
}  // namespace

std::string export_demonstration_csv(BagReader& reader, const CsvExportOptions& o,
                                     CsvExportStats* stats) {
  CsvExportStats st;
  require_type(reader, o.pose_topic, msg::MsgTraits<msg::PoseStamped>::name);
  const bool with_cmd = !o.command_topic.empty();
  std::set<std::string> topics = {o.pose_topic};
  if (with_cmd) {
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
      ++st.undecodable;
    }
  }
  reader.set_topics({});
  const auto by_stamp = [](const auto& a, const auto& b) {
    return a.header.stamp_ns < b.header.stamp_ns;
  };
  std::stable_sort(poses.begin(), poses.end(), by_stamp);
  std::stable_sort(cmds.begin(), cmds.end(), by_stamp);
  if (poses.empty()) throw BagError(reader.dir().string() + ": no poses on '" + o.pose_topic + "'");
  std::ostringstream out;
  out << "t_s,x,y,z,yaw" << (with_cmd ? ",vx,vy,vz,yaw_rate" : "") << "\n";
  const std::int64_t t0 = poses.front().header.stamp_ns;
  std::size_t c = 0;
  char buf[256];
  for (const auto& p : poses) {
    while (c < cmds.size() && cmds[c].header.stamp_ns <= p.header.stamp_ns) ++c;
    std::snprintf(buf, sizeof(buf), "%.6f,%.9g,%.9g,%.9g,%.9g",
                  static_cast<double>(span_ns(p.header.stamp_ns, t0)) * 1e-9, p.x_m, p.y_m, p.z_m,
                  p.yaw_rad);
    out << buf;
    if (with_cmd) {
      msg::VelocityCommand v;
      if (c > 0) v = cmds[c - 1];
      std::snprintf(buf, sizeof(buf), ",%.9g,%.9g,%.9g,%.9g", v.vx_mps, v.vy_mps, v.vz_mps,
                    v.yaw_rate_radps);
      out << buf;
    }
    out << "\n";
    ++st.rows;
  }
  st.commands = cmds.size();
  if (stats) *stats = st;
  return out.str();
}

}  // namespace dvpf::bag
