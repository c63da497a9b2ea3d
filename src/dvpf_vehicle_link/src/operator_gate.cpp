#include "dvpf/vehicle_link/operator_gate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dvpf::vehicle_link {
namespace {

void require(bool ok, const char* field, double value, const char* rule) {
  if (ok) return;
  std::ostringstream out;
  out << "OperatorParams." << field << " = " << value << ": must be " << rule;
  throw std::invalid_argument(out.str());
}

bool positive(double v) { return std::isfinite(v) && v > 0.0 && v < 1e6; }

std::string metres(double v) {
  std::ostringstream o;
  o.precision(3);
  o << v << " m";
  return o.str();
}

}  // namespace

void OperatorParams::validate() const {
  require(positive(max_height_m), "max_height_m", max_height_m, "finite and > 0");
  require(positive(takeoff_speed_mps), "takeoff_speed_mps", takeoff_speed_mps, "finite and > 0");
  require(positive(takeoff_gain_1ps), "takeoff_gain_1ps", takeoff_gain_1ps, "finite and > 0");
  require(positive(takeoff_tolerance_m), "takeoff_tolerance_m", takeoff_tolerance_m,
          "finite and > 0");
  require(positive(max_request_age_s), "max_request_age_s", max_request_age_s, "finite and > 0");
}

std::string_view to_string(OperatorMode mode) {
  switch (mode) {
    case OperatorMode::kAuto:
      return "auto";
    case OperatorMode::kHold:
      return "hold";
    case OperatorMode::kTakeOff:
      return "take off";
    case OperatorMode::kLand:
      return "land";
    case OperatorMode::kArmed:
      return "armed";
    case OperatorMode::kDisarmed:
      return "disarmed";
    case OperatorMode::kEmergencyStop:
      return "emergency stop";
  }
  return "unknown";
}

std::string_view to_string(msg::OperatorCommand command) {
  switch (command) {
    case msg::OperatorCommand::kHold:
      return "hold";
    case msg::OperatorCommand::kArm:
      return "arm";
    case msg::OperatorCommand::kTakeOff:
      return "take off";
    case msg::OperatorCommand::kLand:
      return "land";
    case msg::OperatorCommand::kEmergencyStop:
      return "emergency stop";
    case msg::OperatorCommand::kResume:
      return "resume";
    case msg::OperatorCommand::kDisarm:
      return "disarm";
  }
  return "unknown";
}

OperatorGate::OperatorGate(OperatorParams params) : params_(params) { params_.validate(); }

OperatorDecision OperatorGate::accept(OperatorMode next, std::string message) {
  mode_ = next;
  ++accepted_;
  return {true, std::move(message)};
}

OperatorDecision OperatorGate::refuse(std::string message) {
  ++refused_;
  return {false, std::move(message)};
}

OperatorDecision OperatorGate::request(std::uint8_t command, double height_m,
                                       const OperatorView& v) {
  if (command > msg::kOperatorCommandMax) {
    return refuse("unknown command " + std::to_string(int{command}));
  }
  const bool stopped = mode_ == OperatorMode::kEmergencyStop;
  const std::string now = "in mode " + std::string(to_string(mode_));
  switch (static_cast<msg::OperatorCommand>(command)) {
    case msg::OperatorCommand::kEmergencyStop:
      ++emergency_stops_;
      return accept(OperatorMode::kEmergencyStop,
                    "EMERGENCY STOP: motors off (latched until a disarm on the ground)");
    case msg::OperatorCommand::kDisarm:
      if (!v.landed) return refuse("airborne: land first (or emergency stop)");
      return accept(OperatorMode::kDisarmed, "disarmed");
    case msg::OperatorCommand::kArm:
      if (!v.landed) return refuse("airborne: already armed");
      if (stopped) return refuse("emergency stop is latched: disarm first");
      if (mode_ != OperatorMode::kDisarmed) return accept(mode_, "already armed (" + now + ")");
      return accept(OperatorMode::kArmed, "armed: motors at idle, waiting for a take-off");
    case msg::OperatorCommand::kTakeOff:
      if (!v.landed) return refuse("airborne: a take-off starts on the ground");
      if (mode_ != OperatorMode::kArmed && mode_ != OperatorMode::kAuto) {
        return refuse("not armed (" + now + "): arm first");
      }
      if (!v.have_position) return refuse("no position yet");
      if (!(std::isfinite(height_m) && height_m > 0.0 && height_m <= params_.max_height_m)) {
        std::ostringstream o;
        o << "height " << height_m << " m: must be in (0, " << params_.max_height_m << "] m";
        return refuse(o.str());
      }
      target_z_m_ = height_m;
      return accept(OperatorMode::kTakeOff, "taking off to " + metres(height_m));
    case msg::OperatorCommand::kLand:
      if (stopped) return refuse("emergency stop is latched");
      if (v.landed) return refuse("on the ground already");
      return accept(OperatorMode::kLand, "landing where it is (latched until touchdown)");
    case msg::OperatorCommand::kHold:
      if (stopped) return refuse("emergency stop is latched");
      if (v.landed) return refuse("on the ground: take off first");
      if (mode_ == OperatorMode::kLand) return refuse("landing is latched until touchdown");
      return accept(OperatorMode::kHold, "holding the position");
    case msg::OperatorCommand::kResume:
      if (mode_ == OperatorMode::kAuto && v.failsafe_landed) {
        return refuse("landed by the failsafe: take off first, then resume");
      }
      if (mode_ == OperatorMode::kAuto) return accept(mode_, "the planner is in control already");
      if (mode_ != OperatorMode::kHold || v.landed) {
        return refuse("resume only from a hold in the air (" + now + ")");
      }
      resumed_ = true;
      return accept(OperatorMode::kAuto,
                    "the planner's commands fly again (only those that arrive from now on)");
  }
  return refuse("unknown command " + std::to_string(int{command}));
}

std::optional<Setpoint> OperatorGate::setpoint(const OperatorView& v) {
  switch (mode_) {
    case OperatorMode::kAuto:
      return std::nullopt;
    case OperatorMode::kHold:
      return Setpoint{Setpoint::Kind::kHold, {}};
    case OperatorMode::kTakeOff: {
      if (v.have_position && std::abs(target_z_m_ - v.z_m) <= params_.takeoff_tolerance_m) {
        mode_ = OperatorMode::kHold;
        return Setpoint{Setpoint::Kind::kHold, {}};
      }
      Command c;
      if (v.have_position) {
        c.vz_mps = std::clamp(params_.takeoff_gain_1ps * (target_z_m_ - v.z_m),
                              -params_.takeoff_speed_mps, params_.takeoff_speed_mps);
      }
      return Setpoint{Setpoint::Kind::kVelocity, c};
    }
    case OperatorMode::kLand:
      if (v.landed) {
        mode_ = OperatorMode::kDisarmed;
        return Setpoint{Setpoint::Kind::kMotorsOff, {}};
      }
      return Setpoint{Setpoint::Kind::kLand, {}};
    case OperatorMode::kArmed:
      return Setpoint{Setpoint::Kind::kVelocity, {}};  // on the floor: idle spin
    case OperatorMode::kDisarmed:
    case OperatorMode::kEmergencyStop:
      return Setpoint{Setpoint::Kind::kMotorsOff, {}};
  }
  return std::nullopt;
}

bool OperatorGate::take_resumed() {
  const bool r = resumed_;
  resumed_ = false;
  return r;
}

msg::VehicleMode OperatorGate::vehicle_mode() const {
  switch (mode_) {
    case OperatorMode::kAuto:
    case OperatorMode::kTakeOff:
      return msg::VehicleMode::kFlying;
    case OperatorMode::kHold:
      return msg::VehicleMode::kHold;
    case OperatorMode::kLand:
      return msg::VehicleMode::kLanding;
    case OperatorMode::kArmed:
      return msg::VehicleMode::kArmed;
    case OperatorMode::kDisarmed:
      return msg::VehicleMode::kIdle;
    case OperatorMode::kEmergencyStop:
      return msg::VehicleMode::kError;
  }
  return msg::VehicleMode::kError;
}

}  // namespace dvpf::vehicle_link
