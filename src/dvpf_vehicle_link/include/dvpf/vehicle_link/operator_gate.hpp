// Operator commands to the vehicle link (arm, take off to a height, land, hold, resume,
// emergency stop, disarm): who is in control of the vehicle, the operator or the planner.
// Pure logic beside the CommandWatchdog (no clock, no middleware): the node asks request()
// with each operator request and setpoint() at every control step.
//
// Modes (the planner's commands fly only in kAuto; in every other mode they are counted as
// ignored and the watchdog's decision is not used):
//
//   kAuto        the planner in control through the watchdog (the start mode: a vehicle that
//                starts hovering or on the ground flies the planner's commands, as before)
//   kHold        hold the position (operator "hold"; after a take-off)
//   kTakeOff     climb straight up to the requested height, then kHold
//   kLand        descend where it is (latched until touchdown), then kDisarmed
//   kArmed       on the ground, motors at idle, waiting for "take off"
//   kDisarmed    on the ground, motors off
//   kEmergencyStop  motors off at once wherever the vehicle is (it falls); latched until a
//                "disarm" on the ground
//
// Requests and when they are accepted (refusals name the reason; nothing changes then):
//   hold        airborne, not landing / stopped           -> kHold
//   resume      in kHold (airborne)                      -> kAuto; the node restarts the
//               (refused in kAuto after a failsafe landing: take off first)
//               watchdog, so only commands that arrive after the resume fly (take_resumed())
//   take off H  on the ground, armed (kArmed, or kAuto), 0 < H <= max_height_m -> kTakeOff
//   land        airborne, not stopped                    -> kLand
//   arm         on the ground, kDisarmed                 -> kArmed (no-op when armed)
//   disarm      on the ground                            -> kDisarmed (clears an emergency stop)
//   emergency stop  always                               -> kEmergencyStop
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "dvpf/msg/messages.hpp"
#include "dvpf/vehicle_link/command_watchdog.hpp"

namespace dvpf::vehicle_link {

struct OperatorParams {
  /// Highest take-off height (world z, metres above the floor). > 0.
  double max_height_m = 2.0;
  /// Climb speed of a take-off (m/s), and the proportional gain towards the height (1/s).
  double takeoff_speed_mps = 0.5;
  double takeoff_gain_1ps = 1.5;
  /// A take-off ends (kHold) within this distance of its height. > 0.
  double takeoff_tolerance_m = 0.05;
  /// Requests stamped longer ago than this when they arrive, or before the vehicle link
  /// started, are refused as stale (a restarted server receives recent requests of a live
  /// client again: it must not re-run a take-off). > 0.
  double max_request_age_s = 2.0;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

enum class OperatorMode { kAuto, kHold, kTakeOff, kLand, kArmed, kDisarmed, kEmergencyStop };
/// "auto", "hold", "take off", "land", "armed", "disarmed", "emergency stop".
std::string_view to_string(OperatorMode mode);
/// "hold", "arm", "take off", "land", "emergency stop", "resume", "disarm"; "unknown" else.
std::string_view to_string(msg::OperatorCommand command);

/// What the gate sees of the vehicle at a step.
struct OperatorView {
  bool landed = true;
  bool have_position = false;
  double z_m = 0.0;
  /// The watchdog landed the vehicle and waits for the operator (failsafe.relaunch:
  /// operator): a resume is refused until a take-off.
  bool failsafe_landed = false;
};

/// The answer to a request.
struct OperatorDecision {
  bool accepted = false;
  std::string message;  ///< what happened, or why it was refused
};

class OperatorGate {
 public:
  /// Validates `params` (throws std::invalid_argument).
  explicit OperatorGate(OperatorParams params);

  /// Decides a request (command as its wire value, height for a take-off).
  OperatorDecision request(std::uint8_t command, double height_m, const OperatorView& v);
  /// The set point the operator asks for at this step, or nullopt in kAuto (fly the watchdog's).
  /// Advances kTakeOff -> kHold at the height and kLand -> kDisarmed at touchdown.
  std::optional<Setpoint> setpoint(const OperatorView& v);

  OperatorMode mode() const { return mode_; }
  /// True when the operator, not the planner, is in control.
  bool overriding() const { return mode_ != OperatorMode::kAuto; }
  /// True once after each accepted "resume" (the node then restarts the watchdog).
  bool take_resumed();
  /// The vehicle mode to report in msg::VehicleStatus while overriding.
  msg::VehicleMode vehicle_mode() const;

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t refused() const { return refused_; }
  std::uint64_t emergency_stops() const { return emergency_stops_; }
  double takeoff_height_m() const { return target_z_m_; }
  const OperatorParams& params() const { return params_; }

 private:
  OperatorDecision accept(OperatorMode next, std::string message);
  OperatorDecision refuse(std::string message);

  OperatorParams params_;
  OperatorMode mode_ = OperatorMode::kAuto;
  double target_z_m_ = 0.0;
  bool resumed_ = false;
  std::uint64_t accepted_ = 0;
  std::uint64_t refused_ = 0;
  std::uint64_t emergency_stops_ = 0;
};

}  // namespace dvpf::vehicle_link
