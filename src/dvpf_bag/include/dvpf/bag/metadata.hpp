// The bag's metadata: rosbag2's metadata.yaml (`rosbag2_bagfile_information`, version 5 as
// ROS 2 Humble writes it) and its offered-QoS strings, and `reindex` (rebuild metadata.yaml from
// the database files, after a crash).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "dvpf/transport/qos.hpp"

namespace dvpf::bag {

inline constexpr int kMetadataVersion = 5;  ///< rosbag2_bagfile_information version (Humble)
inline constexpr int kSchemaVersion = 3;    ///< sqlite3 storage schema version (Humble)
inline constexpr const char* kMetadataFile = "metadata.yaml";

/// One topic of a bag.
struct TopicInfo {
  std::string name;  ///< DDS topic name, e.g. "dvpf/vehicle/pose"
  std::string type;  ///< ROS style, e.g. "dvpf_msgs/msg/PoseStamped"
  std::string serialization_format = "cdr";
  /// The QoS each writer offered when it was discovered (history depth is not carried by
  /// discovery: -1, written as rosbag2's "unknown" history with depth 0).
  std::vector<transport::Qos> offered_qos;
  bool operator==(const TopicInfo&) const = default;

  /// Transient local when every writer offered it (rosbag2 plays such topics latched).
  bool latched() const;
  /// Reliable when every writer offered it.
  bool reliable() const;
};

struct TopicCount {
  TopicInfo topic;
  std::uint64_t message_count = 0;
};

struct FileInfo {
  std::string path;  ///< relative to the bag folder, e.g. "flight_0.db3"
  std::int64_t starting_time_ns = 0;
  std::int64_t duration_ns = 0;
  std::uint64_t message_count = 0;
};

struct BagMetadata {
  int version = kMetadataVersion;
  std::string storage_identifier = "sqlite3";
  std::int64_t starting_time_ns = 0;  ///< earliest message timestamp (ns since the epoch)
  std::int64_t duration_ns = 0;       ///< latest - earliest
  std::uint64_t message_count = 0;
  std::vector<TopicCount> topics_with_message_count;
  std::string compression_format;
  std::string compression_mode;
  std::vector<std::string> relative_file_paths;
  std::vector<FileInfo> files;
  /// Free key / value strings (rosbag2's `custom_data`, a map; written only when not empty,
  /// ignored by readers that do not know it). `dvpf_bag record` puts who recorded the bag
  /// there: dvpf.recorded_by (tool and version), dvpf.host, dvpf.record_started_ns (system
  /// clock) and dvpf.command_line.
  std::vector<std::pair<std::string, std::string>> custom_data;
};

/// rosbag2's offered_qos_profiles string (a YAML list, Humble's field names and enum values).
std::string qos_profiles_to_yaml(const std::vector<transport::Qos>& profiles);
/// Parses it back (reliability, durability, deadline; depth -1). Throws BagError.
std::vector<transport::Qos> qos_profiles_from_yaml(const std::string& text,
                                                   const std::string& source);

std::string metadata_to_yaml(const BagMetadata& m);
/// Parses metadata.yaml text. Throws BagError naming `source` for a bad file or an
/// unsupported version.
BagMetadata metadata_from_yaml(const std::string& text, const std::string& source);

/// Writes DIR/metadata.yaml (atomically: a temporary file renamed). Throws BagError.
void write_metadata(const std::filesystem::path& dir, const BagMetadata& m);
/// Reads DIR/metadata.yaml. Throws BagError (a missing file names `dvpf_bag reindex`).
BagMetadata read_metadata(const std::filesystem::path& dir);

/// Rebuilds metadata.yaml of DIR from its DIR_N.db3 files (topics, counts, times; N in order),
/// writes it and returns it. Throws BagError naming the file that cannot be read.
BagMetadata reindex(const std::filesystem::path& dir);

/// The database files of DIR in split order (DIR_0.db3, DIR_1.db3, ...; any *_N.db3).
std::vector<std::filesystem::path> database_files(const std::filesystem::path& dir);

}  // namespace dvpf::bag
