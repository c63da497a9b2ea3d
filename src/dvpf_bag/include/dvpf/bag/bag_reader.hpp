// Reads a bag written by BagWriter (or by rosbag2's sqlite3 storage, schema 3 or later): its
// metadata, topics, message definitions and messages in timestamp order over all its files.
// Errors name the file and the problem: a missing metadata.yaml (run `dvpf_bag reindex`), a
// wrong metadata or schema version, a file that is not a database or is corrupt / truncated.
// Rows that cannot be read are counted (corrupt_rows()) and the rest of that file is skipped
// with a warning; the next file is read.
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "dvpf/bag/metadata.hpp"

namespace dvpf::bag {

namespace detail {
class Database;
class Statement;
}  // namespace detail

struct StoredDefinition {
  std::string topic_type;  ///< ROS style
  std::string encoding;
  std::string text;
  std::string hash;
};

struct BagMessage {
  std::string topic;
  std::int64_t timestamp_ns = 0;
  std::vector<std::uint8_t> data;
};

class BagReader {
 public:
  /// Opens DIR (reads metadata.yaml, opens and checks every database file). Throws BagError.
  explicit BagReader(std::filesystem::path dir);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  const BagMetadata& metadata() const { return metadata_; }
  /// Every topic of every file (by name; the QoS list of the first file that has it).
  const std::map<std::string, TopicInfo>& topics() const { return topics_; }
  /// The message definitions stored in the files (by ROS type name).
  const std::map<std::string, StoredDefinition>& definitions() const { return definitions_; }
  /// Messages actually in the files per topic (COUNT(*): correct also after a crash).
  std::map<std::string, std::uint64_t> count_messages() const;

  /// Restricts next() to these topics (empty: all).
  void set_topics(std::set<std::string> topics);
  /// Restarts reading at the first message with timestamp >= from_ns.
  void seek(std::int64_t from_ns);
  /// The next message in (timestamp, row id) order; false at the end.
  bool next(BagMessage& out);
  /// Rows that could not be read (a corrupt page), and what went wrong.
  std::uint64_t corrupt_rows() const { return corrupt_rows_; }
  const std::vector<std::string>& problems() const { return problems_; }

  const std::filesystem::path& dir() const { return dir_; }
  const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  bool open_statement();

  std::filesystem::path dir_;
  BagMetadata metadata_;
  std::vector<std::filesystem::path> files_;
  std::vector<std::unique_ptr<detail::Database>> dbs_;
  std::map<std::string, TopicInfo> topics_;
  std::map<std::string, StoredDefinition> definitions_;
  std::set<std::string> filter_;
  std::int64_t from_ns_ = std::numeric_limits<std::int64_t>::min();  ///< every message
  std::size_t file_ = 0;
  std::unique_ptr<detail::Statement> stmt_;
  std::uint64_t corrupt_rows_ = 0;
  std::vector<std::string> problems_;
};

/// `dvpf_bag info` text: files, size, duration, start / end, messages, one line per topic
/// (type, count, serialization format), like `ros2 bag info`.
std::string info_text(const BagReader& reader);

}  // namespace dvpf::bag
