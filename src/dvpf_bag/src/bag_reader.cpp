#include "dvpf/bag/bag_reader.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "dvpf/bag/error.hpp"
#include "sqlite.hpp"
#include "time_span.hpp"

namespace dvpf::bag {

namespace fs = std::filesystem;

namespace {
constexpr int kMaxSchemaVersion = 4;  // Iron's schema reads the same (extra hash column)

bool has_column(detail::Database& db, const std::string& table, const std::string& column) {
  detail::Statement s(db, "SELECT COUNT(*) FROM pragma_table_info('" + table + "') WHERE name=?");
  s.bind(1, column);
  s.step();
  return s.int64(0) > 0;
}
// A database file shorter than the pages its header counts (and no WAL holding them) was
// truncated (SQLite header: page size at byte 16, page count at byte 28, both big endian).
void check_not_truncated(const fs::path& f) {
  if (fs::exists(f.string() + "-wal")) return;
  std::ifstream in(f, std::ios::binary);
  unsigned char h[100] = {};
  if (!in.read(reinterpret_cast<char*>(h), sizeof(h))) return;  // SQLite reports it
  if (std::memcmp(h, "SQLite format 3", 16) != 0) return;
  std::uint64_t page = (std::uint64_t{h[16]} << 8) | h[17];
  if (page == 1) page = 65536;
  const std::uint64_t pages = (std::uint64_t{h[28]} << 24) | (std::uint64_t{h[29]} << 16) |
                              (std::uint64_t{h[30]} << 8) | h[31];
  std::error_code ec;
  const auto size = fs::file_size(f, ec);
  if (!ec && pages > 0 && size < page * pages) {
    throw BagError(f.string() + ": truncated: " + std::to_string(size) +
                   " bytes, its header says " + std::to_string(page * pages));
  }
}
}  // namespace

BagReader::BagReader(fs::path dir) : dir_(std::move(dir)) {
  metadata_ = read_metadata(dir_);
  if (metadata_.relative_file_paths.empty()) {
    files_ = database_files(dir_);
  } else {
    for (const auto& p : metadata_.relative_file_paths) files_.push_back(dir_ / p);
  }
  if (files_.empty()) throw BagError(dir_.string() + ": the bag has no database files");
  for (const fs::path& f : files_) {
    if (!fs::exists(f)) {
      throw BagError(f.string() + ": listed in metadata.yaml but missing (run 'dvpf_bag reindex " +
                     dir_.string() + "' to rebuild the list)");
    }
    check_not_truncated(f);
    // Read-write when possible: a WAL left by a killed recorder needs it to be recovered.
    const bool writable = ::access(f.c_str(), W_OK) == 0 && ::access(dir_.c_str(), W_OK) == 0;
    auto db = std::make_unique<detail::Database>(
        f, writable ? detail::Database::Mode::kReadWrite : detail::Database::Mode::kReadOnly);
    if (!db->has_table("messages") || !db->has_table("topics")) {
      throw BagError(f.string() + ": not a rosbag2 sqlite3 file (no messages / topics table)");
    }
    if (db->has_table("schema")) {
      const auto v = db->query_int("SELECT MAX(schema_version) FROM schema");
      if (v > kMaxSchemaVersion) {
        throw BagError(f.string() + ": schema version " + std::to_string(v) +
                       " is not supported (this reader: up to " +
                       std::to_string(kMaxSchemaVersion) + ")");
      }
    }
    const bool has_qos = has_column(*db, "topics", "offered_qos_profiles");
    detail::Statement s(*db, has_qos ? "SELECT name, type, serialization_format, "
                                       "offered_qos_profiles FROM topics ORDER BY id"
                                     : "SELECT name, type, serialization_format, '' FROM topics "
                                       "ORDER BY id");
    while (s.step()) {
      TopicInfo t;
      t.name = s.text(0);
      t.type = s.text(1);
      t.serialization_format = s.text(2);
      t.offered_qos = qos_profiles_from_yaml(s.text(3), f.string());
      topics_.emplace(t.name, t);
    }
    if (db->has_table("message_definitions")) {
      detail::Statement d(*db,
                          "SELECT topic_type, encoding, encoded_message_definition, "
                          "type_description_hash FROM message_definitions ORDER BY id");
      while (d.step()) {
        StoredDefinition sd{d.text(0), d.text(1), d.text(2), d.text(3)};
        definitions_.emplace(sd.topic_type, sd);
      }
    }
    dbs_.push_back(std::move(db));
  }
}

BagReader::~BagReader() {
  stmt_.reset();
  dbs_.clear();
}

std::map<std::string, std::uint64_t> BagReader::count_messages() const {
  std::map<std::string, std::uint64_t> out;
  for (const auto& db : dbs_) {
    detail::Statement s(*db,
                        "SELECT t.name, COUNT(*) FROM messages m JOIN topics t ON m.topic_id = "
                        "t.id GROUP BY t.name");
    while (s.step()) out[s.text(0)] += static_cast<std::uint64_t>(s.int64(1));
  }
  return out;
}

void BagReader::set_topics(std::set<std::string> topics) { filter_ = std::move(topics); }

void BagReader::seek(std::int64_t from_ns) {
  stmt_.reset();
  file_ = 0;
  from_ns_ = from_ns;
}

bool BagReader::open_statement() {
  while (file_ < dbs_.size()) {
    try {
      stmt_ = std::make_unique<detail::Statement>(
          *dbs_[file_],
          "SELECT m.timestamp, t.name, m.data FROM messages m JOIN topics t ON m.topic_id = t.id "
          "WHERE m.timestamp >= ? ORDER BY m.timestamp, m.id");
      stmt_->bind(1, from_ns_);
      return true;
    } catch (const BagError& e) {
      ++corrupt_rows_;
      problems_.push_back(e.what());
      ++file_;
    }
  }
  return false;
}

bool BagReader::next(BagMessage& out) {
  for (;;) {
    if (!stmt_ && !open_statement()) return false;
    bool row = false;
    try {
      row = stmt_->step();
    } catch (const BagError& e) {
      // A corrupt page: the rest of this file cannot be read in order; go on with the next.
      ++corrupt_rows_;
      problems_.push_back(std::string(e.what()) + " (rest of the file skipped)");
      row = false;
    }
    if (!row) {
      stmt_.reset();
      ++file_;
      continue;
    }
    std::string topic = stmt_->text(1);
    if (!filter_.empty() && !filter_.count(topic)) continue;
    if (stmt_->is_null(2)) {
      ++corrupt_rows_;
      problems_.push_back(files_[file_].string() + ": a message of '" + topic + "' has no data");
      continue;
    }
    out.topic = std::move(topic);
    out.timestamp_ns = stmt_->int64(0);
    out.data = stmt_->blob(2);
    return true;
  }
}

namespace {
std::string human_size(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 4) {
    bytes /= 1024.0;
    ++u;
  }
  std::ostringstream o;
  o << std::fixed << std::setprecision(u == 0 ? 0 : 1) << bytes << " " << units[u];
  return o.str();
}

std::string stamp_text(std::int64_t ns) {
  const std::time_t s = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  localtime_r(&s, &tm);
  char buf[64];
  std::strftime(buf, sizeof(buf), "%b %e %Y %H:%M:%S", &tm);
  char out[128];
  std::snprintf(out, sizeof(out), "%s.%03lld (%lld.%09lld)", buf,
                static_cast<long long>((ns / 1'000'000) % 1000),
                static_cast<long long>(ns / 1'000'000'000),
                static_cast<long long>(ns % 1'000'000'000));
  return out;
}
}  // namespace

std::string info_text(const BagReader& r) {
  const BagMetadata& m = r.metadata();
  std::ostringstream o;
  const auto row = [&](const char* label) { o << std::left << std::setw(19) << label; };
  row("Files:");
  std::uintmax_t size = 0;
  for (std::size_t i = 0; i < r.files().size(); ++i) {
    std::error_code ec;
    size += fs::file_size(r.files()[i], ec);
    o << (i ? std::string(19, ' ') : "") << r.files()[i].filename().string() << "\n";
  }
  row("Bag size:");
  o << human_size(static_cast<double>(size)) << "\n";
  row("Storage id:");
  o << m.storage_identifier << "\n";
  row("Duration:");
  o << std::fixed << std::setprecision(3) << static_cast<double>(m.duration_ns) * 1e-9 << "s\n";
  row("Start:");
  o << stamp_text(m.starting_time_ns) << "\n";
  row("End:");
  o << stamp_text(add_ns(m.starting_time_ns, m.duration_ns)) << "\n";
  row("Messages:");
  o << m.message_count << "\n";
  row("Topic information:");
  bool first = true;
  for (const auto& t : m.topics_with_message_count) {
    if (!first) o << std::string(19, ' ');
    first = false;
    o << "Topic: " << t.topic.name << " | Type: " << t.topic.type << " | Count: " << t.message_count
      << " | Serialization Format: " << t.topic.serialization_format
      << (t.topic.latched() ? " | latched" : "") << "\n";
  }
  if (first) o << "\n";
  if (!m.custom_data.empty()) {
    row("Custom data:");
    first = true;
    for (const auto& [k, v] : m.custom_data) {
      if (!first) o << std::string(19, ' ');
      first = false;
      o << k << ": " << v << "\n";
    }
  }
  return o.str();
}

}  // namespace dvpf::bag
