// Writes a bag: DIR/metadata.yaml and DIR/DIR_N.db3 (rosbag2's sqlite3 layout, schema version 3
// + message_definitions). Crash safety: WAL journal (synchronous NORMAL: a committed
// transaction survives a killed process), writes batched in transactions that commit at the
// latest `max_transaction_ns` after they began (the caller's next write or commit() does it;
// the recorder calls commit() at least every 50 ms). Split into the next file when the file
// reaches max_bag_size_bytes or its messages span max_bag_duration_ns. metadata.yaml is written
// at open, at every split and at close, so a bag opens even after `kill -9` (its counts are
// then stale until `dvpf_bag reindex`). Not thread-safe: one thread writes.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "dvpf/bag/metadata.hpp"

namespace dvpf::bag {

namespace detail {
class Database;
class Statement;
}  // namespace detail

struct WriterOptions {
  std::uint64_t max_bag_size_bytes = 0;  ///< 0: no split by size (minimum 86016, as rosbag2)
  std::int64_t max_bag_duration_ns = 0;  ///< 0: no split by duration
  std::int64_t max_transaction_ns = 100'000'000;
  /// BagMetadata::custom_data of the bag (who recorded it).
  std::vector<std::pair<std::string, std::string>> custom_data;
};

class BagWriter {
 public:
  /// Creates DIR (it must not exist, or be an empty folder) and DIR_0.db3. Throws BagError
  /// naming the folder (exists and not empty, read-only, no space).
  BagWriter(std::filesystem::path dir, WriterOptions options = {});
  ~BagWriter();  ///< close(), logging (never throwing) an error
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// Declares a topic (idempotent by name; a new QoS list replaces the old one). Its type's
  /// definition (type_registry.hpp) goes to message_definitions when this build knows it.
  void add_topic(const TopicInfo& topic);
  /// Appends one message of a declared topic (timestamp: ns since the epoch, the receive
  /// time). Throws BagError (unknown topic, disk full, ...).
  void write(const std::string& topic, std::int64_t timestamp_ns,
             std::span<const std::uint8_t> data);
  /// Commits the open transaction (if any), then splits when a limit is reached.
  void commit();
  /// Commits, writes the final metadata.yaml, leaves the last file in rollback-journal mode
  /// (one self-contained file). Idempotent.
  void close();

  const std::filesystem::path& dir() const { return dir_; }
  /// The metadata as of the last commit.
  const BagMetadata& metadata() const { return metadata_; }
  std::uint64_t messages_written() const { return metadata_.message_count; }

 private:
  void open_file();
  void close_file();
  void register_topic_in_file(const TopicInfo& topic);
  void update_metadata_times(std::int64_t timestamp_ns);

  std::filesystem::path dir_;
  WriterOptions options_;
  std::unique_ptr<detail::Database> db_;
  std::unique_ptr<detail::Statement> insert_;  // prepared INSERT INTO messages
  BagMetadata metadata_;
  std::map<std::string, TopicInfo> topics_;         // by name
  std::map<std::string, std::int64_t> topic_ids_;   // in the current file
  std::map<std::string, std::size_t> topic_index_;  // into metadata_.topics_with_message_count
  bool in_transaction_ = false;
  std::int64_t transaction_start_ns_ = 0;  // steady clock
  bool closed_ = false;
};

}  // namespace dvpf::bag
