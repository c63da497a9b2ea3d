// Cascaded flight controller: position -> velocity -> attitude -> body rate -> motor mixing.
#pragma once

#include <string_view>

#include <Eigen/Core>

#include "dvpf/sim/quadrotor_model.hpp"

namespace dvpf::sim {

/// Flight modes. kIdle: disarmed, motors stopped. kTakeoff: climb vertically to
/// ControllerParams::takeoff_altitude_m above the floor, then switch to kHold by itself.
/// kHold: hold the position and heading captured when the mode was entered. kLand: descend at
/// land_speed_mps holding x, y; on touchdown switch to kIdle by itself. kVelocity: track the
/// last VelocityCommand. kPositionReference: track the last PositionReference.
enum class FlightMode { kIdle, kTakeoff, kHold, kLand, kVelocity, kPositionReference };

/// "idle", "takeoff", "hold", "land", "velocity", "position_reference".
std::string_view to_string(FlightMode mode);

/// A velocity command, DVPF's action: world-frame linear velocity and yaw rate.
struct VelocityCommand {
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();
  double yaw_rate_radps = 0.0;

  /// Throws SimError naming the component when any value is NaN or infinite.
  void validate(std::string_view who) const;
};

/// A trajectory sample for the position loop; v_W_mps, a_W_mps2 and yaw_rate_radps are
/// feed-forward terms (zero for a plain set point).
struct PositionReference {
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_W_mps2 = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double yaw_rate_radps = 0.0;

  /// Throws SimError naming the component when any value is NaN or infinite.
  void validate(std::string_view who) const;
};

/// Gains and limits. Gains are bandwidths [1/s]; each loop's output is limited.
struct ControllerParams {
  double position_gain_xy_1ps = 1.2;
  double position_gain_z_1ps = 1.5;
  double velocity_gain_xy_1ps = 3.0;
  double velocity_gain_z_1ps = 4.0;
  double velocity_integral_gain_1ps2 = 1.0;
  double velocity_integral_limit_mps2 = 3.0;
  double attitude_gain_1ps = 10.0;
  double yaw_gain_1ps = 4.0;
  double rate_gain_1ps = 25.0;
  double yaw_rate_gain_1ps = 10.0;
  double max_tilt_rad = 0.6;
  double max_rate_radps = 6.0;
  double max_yaw_rate_radps = 3.0;
  double max_speed_xy_mps = 2.5;
  double max_speed_z_mps = 1.5;
  /// Total thrust limit as a fraction of the rotors' maximum.
  double max_thrust_fraction = 0.9;
  /// Rotor speed while armed on the floor, as a fraction of hover speed.
  double idle_speed_fraction = 0.3;
  double takeoff_altitude_m = 1.0;
  double takeoff_speed_mps = 0.6;
  double land_speed_mps = 0.4;
  /// In kVelocity, no command for this long switches to kHold (0 disables).
  double command_timeout_s = 0.5;

  /// Throws SimError naming the field when a value is non-finite or out of range.
  void validate() const;
};

/// The cascade. Reads the true state (the simulator's stand-in for an estimator); holds its
/// own mode, set points and integrators; reads no clock. Not thread-safe.
class FlightController {
 public:
  FlightController(const QuadrotorParams& vehicle, const ControllerParams& params);

  /// Switches mode, capturing the hold position / takeoff spot from `state`. Entering any mode
  /// but kIdle arms the vehicle.
  void set_mode(FlightMode mode, const RigidBodyState& state);
  /// Stores a command used in kVelocity. Throws SimError on NaN/Inf (state unchanged).
  void set_velocity_command(const VelocityCommand& command);
  /// Stores a reference used in kPositionReference. Throws SimError on NaN/Inf.
  void set_position_reference(const PositionReference& reference);

  /// One control update of `dt_s` seconds: returns rotor speed commands. `velocity_noise_W_mps`
  /// is added to the velocity set point in kVelocity and kPositionReference (control noise).
  /// `since_command_s` is the age of the last velocity command (for the timeout).
  MotorCommand update(const RigidBodyState& state, double dt_s,
                      const Eigen::Vector3d& velocity_noise_W_mps, double since_command_s);

  FlightMode mode() const { return mode_; }
  /// The last velocity command (tracked in kVelocity).
  const VelocityCommand& velocity_command() const { return command_; }
  bool armed() const { return mode_ != FlightMode::kIdle; }
  /// The velocity set point of the last update (output of the position loop, or the command).
  const Eigen::Vector3d& velocity_setpoint_W_mps() const { return v_sp_; }
  const ControllerParams& params() const { return params_; }

 private:
  MotorCommand track(const RigidBodyState& state, const Eigen::Vector3d& v_sp,
                     const Eigen::Vector3d& a_ff, double yaw_sp, double yaw_rate_ff, double dt_s);
  Eigen::Vector3d position_loop(const Eigen::Vector3d& p_ref, const Eigen::Vector3d& v_ff,
                                const Eigen::Vector3d& p) const;

  QuadrotorParams vehicle_;
  ControllerParams params_;
  Mixer mixer_;
  FlightMode mode_ = FlightMode::kIdle;
  VelocityCommand command_;
  PositionReference reference_;
  Eigen::Vector3d hold_p_W_m_ = Eigen::Vector3d::Zero();
  double hold_yaw_rad_ = 0.0;
  double yaw_sp_rad_ = 0.0;
  double touchdown_s_ = 0.0;
  Eigen::Vector3d v_integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_sp_ = Eigen::Vector3d::Zero();
};

}  // namespace dvpf::sim
