// Vendor-neutral DVPF message structs. One struct per IDL type in src/dvpf_idl/idl (same
// names, same field order, same units; see the IDL for the meaning of every field). No DDS
// type appears here: nodes use only these.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dvpf::msg {

// ---- Common.idl

struct Header {
  std::int64_t stamp_ns = 0;  ///< int64 nanoseconds
  std::string frame_id;
  bool operator==(const Header&) const = default;
};

/// Lattice geometry (x, y, z bounded, yaw circular); layout as dvpf::core::Lattice.
struct LatticeSpec {
  double x_min_m = 0.0;
  double x_max_m = 1.0;
  std::int32_t x_bins = 2;
  double y_min_m = 0.0;
  double y_max_m = 1.0;
  std::int32_t y_bins = 2;
  double z_min_m = 0.0;
  double z_max_m = 1.0;
  std::int32_t z_bins = 2;
  std::int32_t yaw_bins = 3;
  bool operator==(const LatticeSpec&) const = default;
};

struct Correlation {
  std::string client_id;
  std::uint64_t request_id = 0;
  bool operator==(const Correlation&) const = default;
};

struct KeyValue {
  std::string key;
  std::string value;
  bool operator==(const KeyValue&) const = default;
};

struct Metric {
  std::string name;
  double value = 0.0;
  bool operator==(const Metric&) const = default;
};

/// The time of a replay or simulation (topics::kClock; see node::NodeClock).
struct Clock {
  std::int64_t clock_ns = 0;  ///< on the clock of the recorded stamps
  bool operator==(const Clock&) const = default;
};

/// One demonstration a model was learned from (digest "fnv1a64:<16 hex>"; Common.idl).
struct DemonstrationRef {
  std::string name;  ///< base name of the file or bag folder
  std::uint64_t steps = 0;
  std::string digest;
  bool operator==(const DemonstrationRef&) const = default;
};

/// Who made a model or field, from what (empty / 0: unknown).
struct Provenance {
  std::string learner_version;  ///< "<package version>+<git commit>", or "unknown"
  std::int64_t created_ns = 0;  ///< system clock
  std::string host;
  std::string job;  ///< "learn transition", "learn reward", "plan"
  Correlation request;
  std::vector<DemonstrationRef> demonstrations;
  bool operator==(const Provenance&) const = default;
};

/// Limits of a vehicle (0: none), as core::VehicleLimits.
struct VehicleLimits {
  double max_speed_xy_mps = 0.0;
  double max_speed_z_mps = 0.0;
  double max_yaw_rate_radps = 0.0;
  double max_accel_mps2 = 0.0;
  bool operator==(const VehicleLimits&) const = default;
};

// ---- Vehicle.idl

struct PoseStamped {
  Header header;
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  bool operator==(const PoseStamped&) const = default;
};

struct Odometry {
  Header header;
  std::string child_frame_id;
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double vz_mps = 0.0;
  double yaw_rate_radps = 0.0;
  std::array<double, 16> covariance{};  ///< 4x4 row-major over (x, y, z, yaw)
  bool operator==(const Odometry&) const = default;
};

struct VelocityCommand {
  Header header;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double vz_mps = 0.0;
  double yaw_rate_radps = 0.0;
  bool operator==(const VelocityCommand&) const = default;
};

/// Values of VehicleStatus::mode.
enum class VehicleMode : std::uint8_t {
  kIdle = 0,
  kArmed = 1,
  kFlying = 2,
  kHold = 3,
  kLanding = 4,
  kLanded = 5,
  kError = 6,
};
inline constexpr std::uint8_t kVehicleModeMax = 6;

struct VehicleStatus {
  Header header;
  std::uint8_t mode = 0;  ///< a VehicleMode
  bool armed = false;
  bool failsafe_active = false;
  double battery_fraction = 1.0;
  double last_command_age_s = 0.0;
  std::uint32_t rejected_commands = 0;
  std::string message;
  /// Limits the vehicle flies (0: no such limit advertised); see Vehicle.idl.
  std::uint32_t saturated_commands = 0;
  double max_speed_xy_mps = 0.0;
  double max_speed_z_mps = 0.0;
  double max_yaw_rate_radps = 0.0;
  double max_accel_mps2 = 0.0;
  double saturation_bound = 0.0;
  bool operator==(const VehicleStatus&) const = default;
};

/// Values of Heartbeat::health.
enum class Health : std::uint8_t { kOk = 0, kWarn = 1, kError = 2 };
inline constexpr std::uint8_t kHealthMax = 2;

struct Heartbeat {
  Header header;
  std::string node_name;
  std::uint64_t counter = 0;
  std::uint8_t health = 0;  ///< a Health
  std::string detail;
  bool operator==(const Heartbeat&) const = default;
};

/// Values of OperatorRequest::command.
enum class OperatorCommand : std::uint8_t {
  kHold = 0,
  kArm = 1,
  kTakeOff = 2,
  kLand = 3,
  kEmergencyStop = 4,
  kResume = 5,
  kDisarm = 6,
};
inline constexpr std::uint8_t kOperatorCommandMax = 6;

struct OperatorRequest {
  Correlation correlation;
  Header header;
  std::uint8_t command = 0;  ///< an OperatorCommand
  double height_m = 0.0;     ///< take off: height above the ground
  std::string operator_name;
  bool operator==(const OperatorRequest&) const = default;
};

struct OperatorReply {
  Correlation correlation;
  Header header;
  bool accepted = false;
  std::string message;
  std::uint8_t mode = 0;  ///< a VehicleMode, after the command
  bool operator==(const OperatorReply&) const = default;
};

// ---- Perception.idl

struct PointCloud {
  Header header;
  std::vector<float> xyz_m;       ///< 3N
  std::vector<std::uint8_t> rgb;  ///< 3N or empty
  bool operator==(const PointCloud&) const = default;
};

struct VoxelGrid {
  Header header;
  LatticeSpec lattice;
  std::vector<std::uint32_t> indices;  ///< flat 3D index (iz * ny + iy) * nx + ix
  std::vector<float> occupancy;        ///< same length as indices, in [0, 1]
  bool operator==(const VoxelGrid&) const = default;
};

// ---- Planning.idl

struct SparseBelief {
  Header header;
  LatticeSpec lattice;
  std::vector<std::uint32_t> indices;  ///< flat 4D cell index
  std::vector<double> probabilities;   ///< same length, >= 0, sum 1
  double mean_x_m = 0.0;
  double mean_y_m = 0.0;
  double mean_z_m = 0.0;
  double mean_yaw_rad = 0.0;
  bool operator==(const SparseBelief&) const = default;
};

inline constexpr int kTransitionKernels = 8;
inline constexpr int kTransitionTaps = 81;

struct TransitionModel {
  Header header;
  LatticeSpec lattice;
  double dt_s = 0.1;
  std::uint64_t version = 0;
  /// kernels[a * 81 + t]: tap t of basis action a (tap order in Planning.idl).
  std::array<double, kTransitionKernels * kTransitionTaps> kernels{};
  Provenance provenance;
  bool operator==(const TransitionModel&) const = default;
};

struct PolicyField {
  Header header;
  LatticeSpec lattice;
  std::uint64_t version = 0;
  std::uint32_t values_per_cell = 1;
  std::vector<float> values;  ///< values[cell * values_per_cell + k]
  /// Run-time parameters the field was learned with; 0 (all four scale entries 0): not given.
  double dt_s = 0.0;
  double temperature = 0.0;
  double speed_prior_weight = 0.0;
  std::array<double, 4> action_scale{};  ///< vx, vy, vz (m/s), yaw rate (rad/s) of one unit
  /// The vehicle limits the field was shaped within (0: none).
  VehicleLimits limits;
  Provenance provenance;
  bool operator==(const PolicyField&) const = default;
};

/// An operator's decision on a planner's pending field (topics::kFieldApprovalService).
struct FieldApproval {
  Correlation correlation;
  Header header;
  std::uint64_t version = 0;
  bool approve = false;
  std::string operator_name;
  bool operator==(const FieldApproval&) const = default;
};

struct FieldApprovalReply {
  Correlation correlation;
  Header header;
  bool accepted = false;
  std::string message;
  std::uint64_t flying_version = 0;   ///< 0: none
  std::uint64_t pending_version = 0;  ///< 0: none
  bool operator==(const FieldApprovalReply&) const = default;
};

// ---- Learner.idl

/// Values of LearnerRequest::kind.
enum class LearnerRequestKind : std::uint8_t { kLearnTransition = 1, kLearnReward = 2, kPlan = 3 };

struct LearnerRequest {
  Correlation correlation;
  Header header;
  std::uint8_t kind = 0;  ///< a LearnerRequestKind; unknown kinds get an error reply
  std::vector<std::string> demonstration_files;
  std::string output_dir;
  std::vector<KeyValue> parameters;
  bool operator==(const LearnerRequest&) const = default;
};

struct LearnerReply {
  Correlation correlation;
  Header header;
  bool success = false;
  std::int32_t error_code = 0;
  std::string error_message;
  std::vector<Metric> metrics;
  std::string result_path;
  bool operator==(const LearnerReply&) const = default;
};

struct LearnerProgress {
  Correlation correlation;
  Header header;
  float fraction = 0.0F;
  std::string stage;
  std::uint32_t iteration = 0;
  double loss = 0.0;
  bool operator==(const LearnerProgress&) const = default;
};

}  // namespace dvpf::msg
