// The narrow interface between the vehicle link node and a vehicle: the simulator by default
// (sim_backend.hpp); a real-vehicle bridge (e.g. MAVLink) can implement the same calls later.
// No middleware types here. Every call is made from one thread (the node's vehicle thread).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "dvpf/vehicle_link/command_watchdog.hpp"

namespace dvpf::vehicle_link {

/// Modes a backend is asked for (a subset of what a flight stack offers).
enum class BackendMode {
  kIdle,      ///< disarmed on the ground
  kTakeoff,   ///< climb to the backend's takeoff altitude, then hold
  kHold,      ///< hold the current position and heading
  kLand,      ///< descend where it is, disarm on touchdown
  kVelocity,  ///< track the last velocity command
};
/// "idle", "takeoff", "hold", "land", "velocity".
const char* to_string(BackendMode mode);

/// One pose measurement of the vehicle in the world frame.
struct PoseSample {
  std::int64_t t_sim_ns = 0;   ///< backend (sim) time of the measurement
  std::uint64_t sequence = 0;  ///< counts every sample slot; gaps are dropouts
  double x_m = 0.0, y_m = 0.0, z_m = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
};

struct BackendStatus {
  std::int64_t t_sim_ns = 0;  ///< backend (sim) time of the status
  BackendMode mode = BackendMode::kIdle;
  bool armed = false;
  bool landed = true;     ///< touching the ground
  bool collided = false;  ///< latched after touching an obstacle or leaving the arena
  double battery_fraction = 1.0;
};

/// A point cloud with colours, world or camera frame as `frame_id` says.
struct CloudFrame {
  std::int64_t t_sim_ns = 0;  ///< backend (sim) time of the frame
  std::string frame_id;
  std::vector<float> xyz_m;       ///< 3N, all finite
  std::vector<std::uint8_t> rgb;  ///< 3N
};

class VehicleBackend {
 public:
  virtual ~VehicleBackend() = default;

  /// Switches mode. Entering kVelocity starts from a zero command.
  virtual void set_mode(BackendMode mode) = 0;
  /// Sets the command tracked in kVelocity. Precondition: finite (the watchdog checked it);
  /// throws std::invalid_argument otherwise, leaving the previous command in place.
  virtual void set_velocity_command(const Command& command) = 0;
  /// Advances the backend by dt_ns > 0: the simulator integrates, a real vehicle polls.
  virtual void step(std::int64_t dt_ns) = 0;
  /// Backend time [ns]: the sim time every backend stamp is in (simulation time for the
  /// simulator, the vehicle's clock for a real one).
  virtual std::int64_t sim_time_ns() const = 0;
  /// Pose samples produced since the last call, oldest first.
  virtual std::vector<PoseSample> take_pose_samples() = 0;
  virtual BackendStatus status() const = 0;
  /// Renders (or fetches) a camera cloud into the frame it is given.
  using CameraJob = std::function<void(CloudFrame& out)>;
  /// A camera frame as of now, as a job that may run later on another thread: it captures
  /// what it needs (e.g. the vehicle position) and touches no mutable backend state, so the
  /// caller can render off its control loop. The backend must outlive the job. Empty when the
  /// backend has no camera.
  virtual CameraJob camera_job() = 0;
};

}  // namespace dvpf::vehicle_link
