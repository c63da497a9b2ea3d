// The mode the vehicle link reports in its status (msg::VehicleMode), from the backend's mode,
// the command watchdog's failsafe state and the operator gate. Pure logic, no clock.
#pragma once

#include "dvpf/msg/messages.hpp"
#include "dvpf/vehicle_link/command_watchdog.hpp"
#include "dvpf/vehicle_link/vehicle_backend.hpp"

namespace dvpf::vehicle_link {

struct ModeInputs {
  bool collided = false;  ///< the backend reports a collision
  bool landed = false;    ///< the backend reports the vehicle on the ground
  BackendMode backend = BackendMode::kIdle;
  FailsafeState failsafe = FailsafeState::kWaiting;
  bool failsafe_active = false;      ///< the watchdog's failsafe (hold or land) is on
  bool operator_overriding = false;  ///< the operator, not the planner, is in control
  msg::VehicleMode operator_mode = msg::VehicleMode::kIdle;  ///< the gate's mode then
};

/// The status's mode and failsafe flag.
struct ReportedMode {
  msg::VehicleMode mode = msg::VehicleMode::kIdle;
  bool failsafe_active = false;
};

/// A collision is kError whatever else holds. Otherwise an overriding operator's mode wins
/// (and the failsafe flag is off: the operator, not the failsafe, rules); then a failsafe
/// hold / landing / landed (landing until the backend reports landed); else (waiting,
/// tracking) the backend's mode: idle -> kIdle, takeoff -> kArmed, hold -> kHold,
/// land -> kLanding, velocity -> kFlying.
ReportedMode reported_mode(const ModeInputs& in);

}  // namespace dvpf::vehicle_link
