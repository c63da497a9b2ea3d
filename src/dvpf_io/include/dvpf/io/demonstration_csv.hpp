// Demonstration CSV import: parsing, yaw unwrapping and resampling to the filter step.
//
// ## File format
// Comma-separated text, one header line, then one row per sample. Columns are found by header
// name (case-insensitive, surrounding spaces ignored), in any order:
//
//   | column      | aliases          | unit  | required | meaning                                |
//   |-------------|------------------|-------|----------|----------------------------------------|
//   | `t`         | `t_s`, `t_est_s` | s     | yes      | sample time, strictly increasing       |
//   | `x` `y` `z` |                  | m     | yes      | position in the world frame, z up      |
//   | `yaw`       |                  | rad   | yes      | heading, wrapped or not (unwrapped here)|
//   | `vx` `vy` `vz` |               | m/s   | no       | commanded velocity, world frame        |
//   | `yaw_rate`  |                  | rad/s | no       | commanded yaw rate                     |
//
// Commanded columns are optional one by one: a component whose column is absent takes the
// executed velocity of that component (so `vx, vy, vz` without `yaw_rate`, as in the mocap
// odometry files, gives commanded translation and executed yaw rate). Any other column (for
// example a sample counter `k`) is ignored and never parsed. Empty lines and lines whose first
// character is `#` are skipped; CRLF line ends are accepted. Every row needs as many fields as the
// header. Values are decimal numbers (`1.5`, `-2e-3`); NaN, Inf and anything else that is not
// a finite number is an error. The file needs at least two rows.
//
// Errors throw dvpf::io::IoError whose message names the file, the line, the 1-based column
// and the column name, e.g. `flight.csv:17:3 (x): malformed number '0.1.2'`.
//
// ## Resampling
// Samples are resampled to a fixed step dt_s on the grid t_k = t_0 + k dt_s, k = 0..K with
// t_K <= t_last. States are linearly interpolated in time: x, y, z and the *unwrapped* yaw
// (consecutive yaw samples are joined by adding multiples of 2 pi so that every step lies in
// (-pi, pi]). The action of step k (between t_k and t_{k+1}):
//   - commanded columns present: either zero-order hold (the command of the last row with
//     t_i <= t_k; CommandSampling::kZeroOrderHold, the default) or the time average of the
//     piecewise-constant command over [t_k, t_{k+1}) (CommandSampling::kStepAverage);
//   - commanded column absent: the executed velocity (state[k+1] - state[k]) / dt_s, with the
//     unwrapped yaw (so the yaw rate is right across +-pi).
// The result has K + 1 states and K actions, yaw left unwrapped (the core wraps as needed).
//
// ## Writing
// Every DVPF writer of the format (dvpf_sim's experts and `dvpf_sim dataset`, the planner's
// DemoRecorder) writes kDemoCsvHeader and write_demo_row's rows: t "%.9f" (nanoseconds),
// every other value "%.17g" (round-trips a double exactly), negative zero as 0, '\n' line ends.
#pragma once

#include <array>
#include <filesystem>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/lattice.hpp"

namespace dvpf::io {

/// How a commanded velocity is turned into the action of one resampled step.
enum class CommandSampling {
  kZeroOrderHold,  ///< the command in effect at the start of the step
  kStepAverage,    ///< the time average of the command over the step
};

struct CsvImportOptions {
  /// Resampling step in seconds (the paper subsampled to about 16 Hz). Must be finite, > 0.
  double dt_s = 0.0625;
  CommandSampling command_sampling = CommandSampling::kZeroOrderHold;
};

/// The rows of a demonstration CSV as read, before resampling. Yaw is already unwrapped.
struct RawTrajectory {
  std::string source;  ///< file path or stream name, used in messages
  std::vector<double> t_s;
  std::vector<core::State4> state;
  /// Which of the commanded components (vx, vy, vz, yaw_rate) the file has.
  std::array<bool, 4> commanded{};
  /// Commanded (vx, vy, vz, yaw_rate) per row when any component is commanded (absent
  /// components hold 0), else empty.
  std::vector<core::Velocity4> command;

  bool has_command() const { return commanded[0] || commanded[1] || commanded[2] || commanded[3]; }
};

/// The header line (no newline) every DVPF writer writes.
inline constexpr const char* kDemoCsvHeader = "t,x,y,z,yaw,vx,vy,vz,yaw_rate";

/// Writes one row (with its '\n') in the columns of kDemoCsvHeader: t_s "%.9f", the state
/// (x, y, z, yaw as given) and the command (vx, vy, vz, yaw_rate) "%.17g". No allocation.
void write_demo_row(std::ostream& out, double t_s, const core::State4& state,
                    const core::Velocity4& command);

/// Parses CSV text. `source` names the input in error messages. Throws IoError.
RawTrajectory parse_demonstration_csv(std::string_view text, const std::string& source);

/// Reads and parses a CSV file. Throws IoError naming the file (also for a file above
/// kMaxDemonstrationFileBytes, 256 MiB: about 2.5 million rows of 100 bytes).
RawTrajectory read_demonstration_csv(const std::filesystem::path& path);

/// Unwraps an angle sequence in place: adds multiples of 2 pi so that every consecutive
/// difference lies in (-pi, pi]. The first element is kept.
void unwrap_angles(std::span<double> angles_rad);

/// Largest magnitude of a position, angle or velocity value in a demonstration CSV (m, rad,
/// m/s, rad/s; as msg::validate). Beyond: an error naming file, line and column. (Times are
/// bounded by kMaxResampledSteps.)
inline constexpr double kMaxCsvMagnitude = 1e6;

/// Largest resampled demonstration: 2,000,000 steps (about 35 h at the default 16 Hz; 128 MB
/// of states and actions). Longer spans are an error (usually a time column in ms or ns).
inline constexpr std::size_t kMaxResampledSteps = 2'000'000;

/// Resamples a raw trajectory to options.dt_s (see the file comment). Throws IoError naming
/// raw.source when dt_s is invalid, the trajectory spans less than one step, or more than
/// kMaxResampledSteps steps.
core::Demonstration resample(const RawTrajectory& raw, const CsvImportOptions& options);

/// read_demonstration_csv + resample; the demonstration is named after the file stem.
core::Demonstration load_demonstration_csv(const std::filesystem::path& path,
                                           const CsvImportOptions& options = {});

}  // namespace dvpf::io
