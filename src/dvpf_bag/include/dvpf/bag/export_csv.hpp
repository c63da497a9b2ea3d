// `dvpf_bag export --csv`: a recorded flight as the demonstration CSV the learner reads
// (dvpf_io's demonstration_csv: t_s, x, y, z, yaw, vx, vy, vz, yaw_rate): one row per pose
// message (PoseStamped, header stamp), with the commanded velocity (VelocityCommand) in effect
// at that stamp (zero-order hold; 0 before the first command). Times start at 0 at the first
// pose.
#pragma once

#include <cstdint>
#include <string>

#include "dvpf/bag/bag_reader.hpp"

namespace dvpf::bag {

struct CsvExportOptions {
  std::string pose_topic = "dvpf/vehicle/pose";
  std::string command_topic = "dvpf/vehicle/cmd_vel";  ///< "" : no command columns
};

struct CsvExportStats {
  std::uint64_t rows = 0;
  std::uint64_t commands = 0;
  std::uint64_t undecodable = 0;
};

/// The CSV text. Throws BagError when the pose topic is missing or has another type.
std::string export_demonstration_csv(BagReader& reader, const CsvExportOptions& options,
                                     CsvExportStats* stats = nullptr);

}  // namespace dvpf::bag
