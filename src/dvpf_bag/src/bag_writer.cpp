#include "dvpf/bag/bag_writer.hpp"

#include <chrono>
#include <iostream>

#include "dvpf/bag/error.hpp"
#include "dvpf/bag/type_registry.hpp"
#include "sqlite.hpp"

namespace dvpf::bag {

namespace fs = std::filesystem;

namespace {
constexpr std::uint64_t kMinSplitBytes = 86016;  // rosbag2's minimum split size (84 KiB)

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// rosbag2 sqlite3 storage, schema version 3 (Humble), plus the message_definitions table of
// schema 4 (Iron) so that the definitions travel with the bag.
constexpr const char* kSchema =
    "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);"
    "CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL, "
    "metadata TEXT NOT NULL);"
    "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL, "
    "serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);"
    "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL, "
    "encoding TEXT NOT NULL, encoded_message_definition TEXT NOT NULL, "
    "type_description_hash TEXT NOT NULL);"
    "CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL, "
    "timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
    "CREATE INDEX timestamp_idx ON messages (timestamp ASC);";
}  // namespace

BagWriter::BagWriter(fs::path dir, WriterOptions options)
    : dir_(std::move(dir)), options_(options) {
  if (options_.max_bag_size_bytes > 0 && options_.max_bag_size_bytes < kMinSplitBytes) {
    throw BagError("max bag size " + std::to_string(options_.max_bag_size_bytes) +
                   " B is below the minimum of " + std::to_string(kMinSplitBytes) +
                   " B (an empty database file)");
  }
  std::error_code ec;
  if (fs::exists(dir_, ec)) {
    if (!fs::is_directory(dir_) || !fs::is_empty(dir_, ec)) {
      throw BagError(dir_.string() + ": already exists and is not an empty folder");
    }
  } else if (!fs::create_directories(dir_, ec) || ec) {
    throw BagError(dir_.string() + ": cannot create the bag folder: " + ec.message());
  }
  if (dir_.filename().empty()) dir_ = dir_.parent_path();  // "bag/" -> "bag"
  metadata_.custom_data = options_.custom_data;
  open_file();
  write_metadata(dir_, metadata_);
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    std::cerr << "[error] dvpf_bag: closing " << dir_.string() << ": " << e.what() << "\n";
  }
}

void BagWriter::open_file() {
  const std::string name =
      dir_.filename().string() + "_" + std::to_string(metadata_.files.size()) + ".db3";
  const fs::path path = dir_ / name;
  if (fs::exists(path)) throw BagError(path.string() + ": already exists");
  db_ = std::make_unique<detail::Database>(path, detail::Database::Mode::kCreate);
  db_->exec("PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;");
  db_->exec(kSchema);
  detail::Statement s(*db_, "INSERT INTO schema (schema_version, ros_distro) VALUES (?, ?)");
  s.bind(1, std::int64_t{kSchemaVersion}).bind(2, std::string("dvpf")).run();
  insert_ = std::make_unique<detail::Statement>(
      *db_, "INSERT INTO messages (topic_id, timestamp, data) VALUES (?, ?, ?)");
  topic_ids_.clear();
  FileInfo fi;
  fi.path = name;
  metadata_.files.push_back(fi);
  metadata_.relative_file_paths.push_back(name);
  for (const auto& [n, t] : topics_) register_topic_in_file(t);
}

void BagWriter::close_file() {
  if (!db_) return;
  insert_.reset();
  detail::Statement s(*db_, "INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?)");
  s.bind(1, std::int64_t{metadata_.version}).bind(2, metadata_to_yaml(metadata_)).run();
  db_->exec("PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode=DELETE;");
  db_.reset();
}

void BagWriter::register_topic_in_file(const TopicInfo& t) {
  detail::Statement s(*db_,
                      "INSERT INTO topics (name, type, serialization_format, "
                      "offered_qos_profiles) VALUES (?, ?, ?, ?)");
  s.bind(1, t.name)
      .bind(2, t.type)
      .bind(3, t.serialization_format)
      .bind(4, qos_profiles_to_yaml(t.offered_qos))
      .run();
  topic_ids_[t.name] = db_->last_insert_id();
  if (const auto def = definition_of(t.type)) {
    detail::Statement q(*db_, "SELECT COUNT(*) FROM message_definitions WHERE topic_type = ?");
    q.bind(1, def->ros_name);
    q.step();
    if (q.int64(0) == 0) {
      detail::Statement d(*db_,
                          "INSERT INTO message_definitions (topic_type, encoding, "
                          "encoded_message_definition, type_description_hash) VALUES (?, ?, ?, ?)");
      d.bind(1, def->ros_name).bind(2, def->encoding).bind(3, def->text).bind(4, def->hash).run();
    }
  }
}

void BagWriter::add_topic(const TopicInfo& topic) {
  if (closed_) throw BagError(dir_.string() + ": the bag is closed");
  const bool known = topics_.count(topic.name) > 0;
  topics_[topic.name] = topic;
  if (!known) {
    topic_index_[topic.name] = metadata_.topics_with_message_count.size();
    metadata_.topics_with_message_count.push_back({topic, 0});
    register_topic_in_file(topic);
  } else {
    metadata_.topics_with_message_count[topic_index_[topic.name]].topic = topic;
    detail::Statement s(*db_, "UPDATE topics SET offered_qos_profiles = ? WHERE id = ?");
    s.bind(1, qos_profiles_to_yaml(topic.offered_qos)).bind(2, topic_ids_.at(topic.name)).run();
  }
}

void BagWriter::update_metadata_times(std::int64_t ts) {
  FileInfo& f = metadata_.files.back();
  if (f.message_count == 0) {
    f.starting_time_ns = ts;
  } else if (ts < f.starting_time_ns) {
    f.duration_ns += f.starting_time_ns - ts;
    f.starting_time_ns = ts;
  }
  f.duration_ns = std::max(f.duration_ns, ts - f.starting_time_ns);
  ++f.message_count;
  if (metadata_.message_count == 0) {
    metadata_.starting_time_ns = ts;
  } else if (ts < metadata_.starting_time_ns) {
    metadata_.duration_ns += metadata_.starting_time_ns - ts;
    metadata_.starting_time_ns = ts;
  }
  metadata_.duration_ns = std::max(metadata_.duration_ns, ts - metadata_.starting_time_ns);
  ++metadata_.message_count;
}

void BagWriter::write(const std::string& topic, std::int64_t timestamp_ns,
                      std::span<const std::uint8_t> data) {
  if (closed_) throw BagError(dir_.string() + ": the bag is closed");
  const auto id = topic_ids_.find(topic);
  if (id == topic_ids_.end()) {
    throw BagError(dir_.string() + ": topic '" + topic + "' was not added");
  }
  const FileInfo& f = metadata_.files.back();
  if (options_.max_bag_duration_ns > 0 && f.message_count > 0 &&
      timestamp_ns - f.starting_time_ns >= options_.max_bag_duration_ns) {
    commit();
    close_file();
    open_file();
    write_metadata(dir_, metadata_);
  }
  if (!in_transaction_) {
    db_->exec("BEGIN");
    in_transaction_ = true;
    transaction_start_ns_ = steady_ns();
  }
  insert_->bind(1, topic_ids_.at(topic)).bind(2, timestamp_ns).bind_blob(3, data).run();
  update_metadata_times(timestamp_ns);
  ++metadata_.topics_with_message_count[topic_index_.at(topic)].message_count;
  if (steady_ns() - transaction_start_ns_ >= options_.max_transaction_ns) commit();
}

void BagWriter::commit() {
  if (!db_) return;
  if (in_transaction_) {
    db_->exec("COMMIT");
    in_transaction_ = false;
  }
  if (options_.max_bag_size_bytes > 0 && metadata_.files.back().message_count > 0 &&
      db_->size_bytes() >= options_.max_bag_size_bytes) {
    close_file();
    open_file();
    write_metadata(dir_, metadata_);
  }
}

void BagWriter::close() {
  if (closed_) return;
  closed_ = true;
  if (db_ && in_transaction_) {
    db_->exec("COMMIT");
    in_transaction_ = false;
  }
  close_file();
  write_metadata(dir_, metadata_);
}

}  // namespace dvpf::bag
