// A recorded flight as a demonstration: `dvpf_bag export --csv` and the learner's
// `--demos BAG_DIR` (dvpf_learn, the learner service) both read it through
// read_demonstration_rows(), the one implementation. One row per pose message (PoseStamped,
// header stamp), with the commanded velocity (VelocityCommand) in effect at that stamp
// (zero-order hold; 0 before the first command). Times start at 0 at the first pose.
//
// The CSV is dvpf_io's demonstration CSV (t_s, x, y, z, yaw, vx, vy, vz, yaw_rate) written
// without loss: t_s as the exact decimal of the nanosecond span (9 decimals), the values in
// their shortest round-trip form, so that parsing the CSV (dvpf_io) gives bit for bit the
// RawTrajectory that to_raw_trajectory() builds from the same rows.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "dvpf/bag/bag_reader.hpp"
#include "dvpf/core/demonstration.hpp"
#include "dvpf/io/demonstration_csv.hpp"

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

/// One pose with the command in effect at its stamp (as recorded: yaw not unwrapped).
struct DemonstrationRow {
  std::int64_t stamp_ns = 0;  ///< the pose's header stamp
  double x_m = 0.0, y_m = 0.0, z_m = 0.0, yaw_rad = 0.0;
  double vx_mps = 0.0, vy_mps = 0.0, vz_mps = 0.0, yaw_rate_radps = 0.0;
};

struct DemonstrationRows {
  std::string source;                  ///< the bag folder, for messages
  bool with_command = false;           ///< a command topic was read (the v columns are meaningful)
  std::vector<DemonstrationRow> rows;  ///< by header stamp
  CsvExportStats stats;
};

/// The poses of options.pose_topic with the command of options.command_topic in effect, by
/// header stamp. Throws BagError naming the bag and the topic when the pose topic is missing,
/// has another type or holds no decodable pose, and when the command topic (unless "") is
/// missing, has another type or holds no decodable command (the actions would all be zero:
/// give command_topic "" to use the executed velocities instead).
DemonstrationRows read_demonstration_rows(BagReader& reader, const CsvExportOptions& options);

/// The demonstration CSV text of the rows (see the file comment).
std::string format_demonstration_csv(const DemonstrationRows& rows);

/// read_demonstration_rows + format_demonstration_csv.
std::string export_demonstration_csv(BagReader& reader, const CsvExportOptions& options,
                                     CsvExportStats* stats = nullptr);

/// The rows as dvpf_io's RawTrajectory (what parse_demonstration_csv gives for the CSV):
/// t_s = (stamp - first stamp) / 1e9, yaw unwrapped, commanded components all four when the
/// rows have commands. Checked as the CSV parser checks: at least two rows, stamps strictly
/// increasing, finite values within io::kMaxCsvMagnitude; a failure throws BagError naming
/// the bag, the topic and the stamp.
io::RawTrajectory to_raw_trajectory(const DemonstrationRows& rows, const CsvExportOptions& options);

/// Opens the bag at `dir`, reads its rows and resamples them (io::resample) to a
/// demonstration named after the folder. Throws BagError (the bag) or io::IoError
/// (resampling: a flight shorter than one step, ...), both naming the bag.
core::Demonstration load_demonstration(const std::filesystem::path& dir,
                                       const CsvExportOptions& options,
                                       const io::CsvImportOptions& import);

/// True when `dir` is a folder holding a metadata.yaml (a bag).
bool is_bag_dir(const std::filesystem::path& dir);

}  // namespace dvpf::bag
