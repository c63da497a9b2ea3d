#include "dvpf/bag/metadata.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "dvpf/bag/error.hpp"
#include "sqlite.hpp"
#include "time_span.hpp"

namespace dvpf::bag {

namespace fs = std::filesystem;
using transport::Durability;
using transport::Qos;
using transport::Reliability;

bool TopicInfo::latched() const {
  if (offered_qos.empty()) return false;
  return std::all_of(offered_qos.begin(), offered_qos.end(),
                     [](const Qos& q) { return q.durability == Durability::kTransientLocal; });
}

bool TopicInfo::reliable() const {
  if (offered_qos.empty()) return false;
  return std::all_of(offered_qos.begin(), offered_qos.end(),
                     [](const Qos& q) { return q.reliability == Reliability::kReliable; });
}

// ---------------------------------------------------------------- QoS strings

namespace {
// rmw enum values as Humble's rosbag2 writes them.
constexpr int kHistoryKeepLast = 1, kHistoryUnknown = 3;
constexpr int kReliable = 1, kBestEffort = 2;
constexpr int kTransientLocal = 1, kVolatile = 2;
constexpr int kLivelinessAutomatic = 1;
constexpr std::int64_t kInfiniteSec = 2147483647;
constexpr std::int64_t kInfiniteNsec = 4294967295;

// Durations as rmw_time_t {sec, nsec}; none (0) is written as rosbag2's "infinite".
void emit_duration(std::ostringstream& o, const char* key, transport::Duration d) {
  std::int64_t sec = kInfiniteSec, nsec = kInfiniteNsec;
  if (d > transport::Duration::zero()) {
    sec = d.count() / 1'000'000'000;
    nsec = d.count() % 1'000'000'000;
  }
  o << "  " << key << ":\n    sec: " << sec << "\n    nsec: " << nsec << "\n";
}

// A YAML double-quoted scalar.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\x%02x", static_cast<unsigned char>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}
}  // namespace

std::string qos_profiles_to_yaml(const std::vector<Qos>& profiles) {
  std::ostringstream o;
  for (const Qos& q : profiles) {
    o << "- history: " << (q.depth > 0 ? kHistoryKeepLast : kHistoryUnknown) << "\n";
    o << "  depth: " << std::max(0, q.depth) << "\n";
    o << "  reliability: " << (q.reliability == Reliability::kReliable ? kReliable : kBestEffort)
      << "\n";
    o << "  durability: "
      << (q.durability == Durability::kTransientLocal ? kTransientLocal : kVolatile) << "\n";
    emit_duration(o, "deadline", q.deadline);
    emit_duration(o, "lifespan", transport::Duration::zero());
    o << "  liveliness: " << kLivelinessAutomatic << "\n";
    emit_duration(o, "liveliness_lease_duration", transport::Duration::zero());
    o << "  avoid_ros_namespace_conventions: false\n";
  }
  std::string text = o.str();
  if (!text.empty()) text.pop_back();  // no trailing newline, as rosbag2 writes it
  return text;
}

std::vector<Qos> qos_profiles_from_yaml(const std::string& text, const std::string& source) {
  std::vector<Qos> out;
  if (text.empty()) return out;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsSequence()) throw BagError(source + ": offered_qos_profiles: not a list");
    for (const YAML::Node& n : root) {
      Qos q;
      q.depth = -1;
      q.reliability = n["reliability"].as<int>(kReliable) == kBestEffort ? Reliability::kBestEffort
                                                                         : Reliability::kReliable;
      q.durability = n["durability"].as<int>(kVolatile) == kTransientLocal
                         ? Durability::kTransientLocal
                         : Durability::kVolatile;
      if (n["history"].as<int>(kHistoryUnknown) == kHistoryKeepLast)
        q.depth = n["depth"].as<int>(1);
      if (const YAML::Node d = n["deadline"]) {
        const auto sec = d["sec"].as<std::int64_t>(0);
        const auto nsec = d["nsec"].as<std::int64_t>(0);
        if (sec < kInfiniteSec && (sec > 0 || nsec > 0)) {
          q.deadline = transport::Duration(sec * 1'000'000'000 + nsec);
        }
      }
      out.push_back(q);
    }
  } catch (const YAML::Exception& e) {
    throw BagError(source + ": offered_qos_profiles: " + e.what());
  }
  return out;
}

// ---------------------------------------------------------------- metadata.yaml

std::string metadata_to_yaml(const BagMetadata& m) {
  std::ostringstream o;
  o << "rosbag2_bagfile_information:\n";
  o << "  version: " << m.version << "\n";
  o << "  storage_identifier: " << m.storage_identifier << "\n";
  o << "  duration:\n    nanoseconds: " << m.duration_ns << "\n";
  o << "  starting_time:\n    nanoseconds_since_epoch: " << m.starting_time_ns << "\n";
  o << "  message_count: " << m.message_count << "\n";
  o << "  topics_with_message_count:" << (m.topics_with_message_count.empty() ? " []" : "") << "\n";
  for (const auto& t : m.topics_with_message_count) {
    o << "    - topic_metadata:\n";
    o << "        name: " << quoted(t.topic.name) << "\n";
    o << "        type: " << quoted(t.topic.type) << "\n";
    o << "        serialization_format: " << quoted(t.topic.serialization_format) << "\n";
    o << "        offered_qos_profiles: " << quoted(qos_profiles_to_yaml(t.topic.offered_qos))
      << "\n";
    o << "      message_count: " << t.message_count << "\n";
  }
  o << "  compression_format: " << quoted(m.compression_format) << "\n";
  o << "  compression_mode: " << quoted(m.compression_mode) << "\n";
  o << "  relative_file_paths:" << (m.relative_file_paths.empty() ? " []" : "") << "\n";
  for (const auto& p : m.relative_file_paths) o << "    - " << quoted(p) << "\n";
  o << "  files:" << (m.files.empty() ? " []" : "") << "\n";
  for (const auto& f : m.files) {
    o << "    - path: " << quoted(f.path) << "\n";
    o << "      starting_time:\n        nanoseconds_since_epoch: " << f.starting_time_ns << "\n";
    o << "      duration:\n        nanoseconds: " << f.duration_ns << "\n";
    o << "      message_count: " << f.message_count << "\n";
  }
  if (!m.custom_data.empty()) {
    o << "  custom_data:\n";
    for (const auto& [k, v] : m.custom_data) o << "    " << quoted(k) << ": " << quoted(v) << "\n";
  }
  return o.str();
}

BagMetadata metadata_from_yaml(const std::string& text, const std::string& source) {
  BagMetadata m;
  try {
    const YAML::Node root = YAML::Load(text);
    const YAML::Node n = root["rosbag2_bagfile_information"];
    if (!n || !n.IsMap()) {
      throw BagError(source + ": not a rosbag2 metadata file (no rosbag2_bagfile_information)");
    }
    m.version = n["version"].as<int>();
    if (m.version < 4 || m.version > 9) {
      throw BagError(source + ": metadata version " + std::to_string(m.version) +
                     " is not supported (this reader: 4 to 9; it writes " +
                     std::to_string(kMetadataVersion) + ")");
    }
    m.storage_identifier = n["storage_identifier"].as<std::string>();
    if (m.storage_identifier != "sqlite3") {
      throw BagError(source + ": storage '" + m.storage_identifier +
                     "' is not supported (only sqlite3)");
    }
    m.duration_ns = n["duration"]["nanoseconds"].as<std::int64_t>();
    m.starting_time_ns = n["starting_time"]["nanoseconds_since_epoch"].as<std::int64_t>();
    m.message_count = n["message_count"].as<std::uint64_t>();
    for (const YAML::Node& t : n["topics_with_message_count"]) {
      TopicCount tc;
      const YAML::Node tm = t["topic_metadata"];
      tc.topic.name = tm["name"].as<std::string>();
      tc.topic.type = tm["type"].as<std::string>();
      tc.topic.serialization_format = tm["serialization_format"].as<std::string>();
      if (const YAML::Node q = tm["offered_qos_profiles"]; q && q.IsScalar()) {
        tc.topic.offered_qos = qos_profiles_from_yaml(q.as<std::string>(), source);
      }
      tc.message_count = t["message_count"].as<std::uint64_t>();
      m.topics_with_message_count.push_back(std::move(tc));
    }
    if (const YAML::Node c = n["compression_format"]) m.compression_format = c.as<std::string>();
    if (const YAML::Node c = n["compression_mode"]) m.compression_mode = c.as<std::string>();
    if (!m.compression_format.empty()) {
      throw BagError(source + ": compressed bags (" + m.compression_format + ") are not supported");
    }
    for (const YAML::Node& p : n["relative_file_paths"]) {
      m.relative_file_paths.push_back(p.as<std::string>());
    }
    if (const YAML::Node files = n["files"]) {
      for (const YAML::Node& f : files) {
        FileInfo fi;
        fi.path = f["path"].as<std::string>();
        fi.starting_time_ns = f["starting_time"]["nanoseconds_since_epoch"].as<std::int64_t>();
        fi.duration_ns = f["duration"]["nanoseconds"].as<std::int64_t>();
        fi.message_count = f["message_count"].as<std::uint64_t>();
        m.files.push_back(fi);
      }
    }
    if (const YAML::Node c = n["custom_data"]; c && c.IsMap()) {
      for (const auto& kv : c) {
        m.custom_data.emplace_back(kv.first.as<std::string>(), kv.second.as<std::string>());
      }
    }
  } catch (const YAML::Exception& e) {
    throw BagError(source + ": malformed metadata: " + e.what());
  }
  return m;
}

void write_metadata(const fs::path& dir, const BagMetadata& m) {
  const fs::path path = dir / kMetadataFile;
  const fs::path tmp = dir / (std::string(kMetadataFile) + ".tmp");
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw BagError(tmp.string() + ": cannot write (is the folder writable?)");
    out << metadata_to_yaml(m);
    out.flush();
    if (!out) throw BagError(tmp.string() + ": write failed (disk full?)");
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) throw BagError(path.string() + ": cannot replace: " + ec.message());
}

BagMetadata read_metadata(const fs::path& dir) {
  const fs::path path = dir / kMetadataFile;
  if (!fs::is_directory(dir)) throw BagError(dir.string() + ": no such bag folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw BagError(path.string() + ": missing (a crashed recording? run 'dvpf_bag reindex " +
                   dir.string() + "')");
  }
  std::stringstream s;
  s << in.rdbuf();
  return metadata_from_yaml(s.str(), path.string());
}

std::vector<fs::path> database_files(const fs::path& dir) {
  static const std::regex re(R"(^(.*)_([0-9]+)\.db3$)");
  std::vector<std::pair<long, fs::path>> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && std::regex_match(name, m, re)) {
      found.emplace_back(std::stol(m[2]), e.path());
    }
  }
  if (ec) throw BagError(dir.string() + ": cannot list: " + ec.message());
  std::sort(found.begin(), found.end());
  std::vector<fs::path> out;
  for (auto& [n, p] : found) out.push_back(p);
  return out;
}

BagMetadata reindex(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw BagError(dir.string() + ": no such bag folder");
  const auto files = database_files(dir);
  if (files.empty()) throw BagError(dir.string() + ": no database files (*_N.db3)");
  BagMetadata m;
  std::map<std::string, std::size_t> topic_index;
  std::int64_t t_min = 0, t_max = 0;
  bool any = false;
  for (const fs::path& f : files) {
    // Read-write: a WAL left by a killed recorder is recovered (checkpointed) on open.
    detail::Database db(f, detail::Database::Mode::kReadWrite);
    if (!db.has_table("messages") || !db.has_table("topics")) {
      throw BagError(f.string() + ": not a rosbag2 sqlite3 file (no messages / topics table)");
    }
    db.exec("PRAGMA wal_checkpoint(TRUNCATE)");
    FileInfo fi;
    fi.path = f.filename().string();
    std::map<std::int64_t, std::string> names;
    {
      const bool has_qos = [&] {
        detail::Statement s(db,
                            "SELECT COUNT(*) FROM pragma_table_info('topics') WHERE "
                            "name='offered_qos_profiles'");
        s.step();
        return s.int64(0) > 0;
      }();
      detail::Statement s(db, has_qos ? "SELECT id, name, type, serialization_format, "
                                        "offered_qos_profiles FROM topics ORDER BY id"
                                      : "SELECT id, name, type, serialization_format, '' FROM "
                                        "topics ORDER BY id");
      while (s.step()) {
        TopicInfo t;
        t.name = s.text(1);
        t.type = s.text(2);
        t.serialization_format = s.text(3);
        t.offered_qos = qos_profiles_from_yaml(s.text(4), f.string());
        names[s.int64(0)] = t.name;
        if (!topic_index.count(t.name)) {
          topic_index[t.name] = m.topics_with_message_count.size();
          m.topics_with_message_count.push_back({t, 0});
        }
      }
    }
    detail::Statement s(db,
                        "SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages "
                        "GROUP BY topic_id");
    std::int64_t f_min = 0, f_max = 0;
    bool f_any = false;
    while (s.step()) {
      const auto it = names.find(s.int64(0));
      const auto n = static_cast<std::uint64_t>(s.int64(1));
      if (it != names.end())
        m.topics_with_message_count[topic_index[it->second]].message_count += n;
      fi.message_count += n;
      f_min = f_any ? std::min(f_min, s.int64(2)) : s.int64(2);
      f_max = f_any ? std::max(f_max, s.int64(3)) : s.int64(3);
      f_any = true;
    }
    if (f_any) {
      fi.starting_time_ns = f_min;
      fi.duration_ns = span_ns(f_max, f_min);
      t_min = any ? std::min(t_min, f_min) : f_min;
      t_max = any ? std::max(t_max, f_max) : f_max;
      any = true;
    }
    m.message_count += fi.message_count;
    m.relative_file_paths.push_back(fi.path);
    m.files.push_back(fi);
  }
  m.starting_time_ns = any ? t_min : 0;
  m.duration_ns = any ? span_ns(t_max, t_min) : 0;
  write_metadata(dir, m);
  return m;
}

}  // namespace dvpf::bag
