#include "dvpf/vehicle_link/status_mode.hpp"

namespace dvpf::vehicle_link {
namespace {

msg::VehicleMode backend_mode(BackendMode m) {
  switch (m) {
    case BackendMode::kIdle:
      return msg::VehicleMode::kIdle;
    case BackendMode::kTakeoff:
      return msg::VehicleMode::kArmed;
    case BackendMode::kHold:
      return msg::VehicleMode::kHold;
    case BackendMode::kLand:
      return msg::VehicleMode::kLanding;
    case BackendMode::kVelocity:
      return msg::VehicleMode::kFlying;
  }
  return msg::VehicleMode::kIdle;
}

msg::VehicleMode failsafe_mode(const ModeInputs& in) {
  switch (in.failsafe) {
    case FailsafeState::kHold:
      return msg::VehicleMode::kHold;
    case FailsafeState::kLanding:
      return msg::VehicleMode::kLanding;
    case FailsafeState::kLanded:
      return in.landed ? msg::VehicleMode::kLanded : msg::VehicleMode::kLanding;
    case FailsafeState::kWaiting:
    case FailsafeState::kTracking:
      break;
  }
  return backend_mode(in.backend);
}

}  // namespace

ReportedMode reported_mode(const ModeInputs& in) {
  ReportedMode r;
  r.failsafe_active = in.failsafe_active && !in.operator_overriding;
  if (in.collided) {
    r.mode = msg::VehicleMode::kError;
  } else if (in.operator_overriding) {
    r.mode = in.operator_mode;
  } else {
    r.mode = failsafe_mode(in);
  }
  return r;
}

}  // namespace dvpf::vehicle_link
