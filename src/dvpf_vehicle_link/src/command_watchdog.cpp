#include "dvpf/vehicle_link/command_watchdog.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dvpf/core/duration.hpp"

namespace dvpf::vehicle_link {
namespace {

// Within this relative distance of a limit a command counts as at it (rounding in a sender
// that shapes to the limit exactly must not count as a saturation).
constexpr double kLimitTolerance = 1e-9;

void require(bool ok, const char* field, double value, const char* rule) {
  if (ok) return;
  std::ostringstream out;
  out << "WatchdogParams." << field << " = " << value << ": must be " << rule;
  throw std::invalid_argument(out.str());
}

}  // namespace

void WatchdogParams::validate() const {
  require(std::isfinite(hold_after_s) && hold_after_s > 0.0 && hold_after_s < 1e6, "hold_after_s",
          hold_after_s, "finite, > 0 and < 1e6");
  require(std::isfinite(land_after_s) && land_after_s >= hold_after_s && land_after_s < 1e6,
          "land_after_s", land_after_s, "finite, >= hold_after_s and < 1e6");
  require(std::isfinite(max_speed_xy_mps) && max_speed_xy_mps > 0.0, "max_speed_xy_mps",
          max_speed_xy_mps, "finite and > 0");
  require(std::isfinite(max_speed_z_mps) && max_speed_z_mps > 0.0, "max_speed_z_mps",
          max_speed_z_mps, "finite and > 0");
  require(std::isfinite(max_yaw_rate_radps) && max_yaw_rate_radps > 0.0, "max_yaw_rate_radps",
          max_yaw_rate_radps, "finite and > 0");
  require(std::isfinite(saturation_bound) && saturation_bound >= 1.0 && saturation_bound < 1e6,
          "saturation_bound", saturation_bound, "finite, >= 1 and < 1e6");
}

std::string_view to_string(FailsafeState state) {
  switch (state) {
    case FailsafeState::kWaiting:
      return "waiting";
    case FailsafeState::kTracking:
      return "tracking";
    case FailsafeState::kHold:
      return "hold";
    case FailsafeState::kLanding:
      return "landing";
    case FailsafeState::kLanded:
      return "landed";
  }
  return "unknown";
}

std::string_view to_string(Relaunch relaunch) {
  switch (relaunch) {
    case Relaunch::kOperator:
      return "operator";
    case Relaunch::kCommand:
      return "command";
  }
  return "unknown";
}

std::optional<Relaunch> parse_relaunch(std::string_view text) {
  if (text == "operator") return Relaunch::kOperator;
  if (text == "command") return Relaunch::kCommand;
  return std::nullopt;
}

std::string_view to_string(CommandVerdict verdict) {
  switch (verdict) {
    case CommandVerdict::kAccepted:
      return "accepted";
    case CommandVerdict::kNotFinite:
      return "not finite";
    case CommandVerdict::kSpeedXyLimit:
      return "horizontal speed beyond the sanity bound";
    case CommandVerdict::kSpeedZLimit:
      return "vertical speed beyond the sanity bound";
    case CommandVerdict::kYawRateLimit:
      return "yaw rate beyond the sanity bound";
    case CommandVerdict::kSaturated:
      return "saturated";
  }
  return "unknown";
}

CommandWatchdog::CommandWatchdog(WatchdogParams params) : params_(params) {
  params_.validate();
  hold_after_ns_ = core::to_nanos(params_.hold_after_s);
  land_after_ns_ = core::to_nanos(params_.land_after_s);
}

CommandVerdict CommandWatchdog::check(const Command& c, const WatchdogParams& p) {
  if (!std::isfinite(c.vx_mps) || !std::isfinite(c.vy_mps) || !std::isfinite(c.vz_mps) ||
      !std::isfinite(c.yaw_rate_radps)) {
    return CommandVerdict::kNotFinite;
  }
  const double xy = std::hypot(c.vx_mps, c.vy_mps);
  const double z = std::abs(c.vz_mps);
  const double yaw = std::abs(c.yaw_rate_radps);
  const double k = p.saturation_bound * (1.0 + kLimitTolerance);
  if (xy > k * p.max_speed_xy_mps) return CommandVerdict::kSpeedXyLimit;
  if (z > k * p.max_speed_z_mps) return CommandVerdict::kSpeedZLimit;
  if (yaw > k * p.max_yaw_rate_radps) return CommandVerdict::kYawRateLimit;
  Saturation which;
  (void)saturate(c, p, &which);
  return which.any() ? CommandVerdict::kSaturated : CommandVerdict::kAccepted;
}

Command CommandWatchdog::saturate(const Command& c, const WatchdogParams& p, Saturation* which) {
  Command out = c;
  Saturation s;
  const double xy = std::hypot(c.vx_mps, c.vy_mps);
  if (xy > p.max_speed_xy_mps * (1.0 + kLimitTolerance)) {
    const double k = p.max_speed_xy_mps / xy;
    out.vx_mps *= k;
    out.vy_mps *= k;
    s.xy = true;
  }
  if (std::abs(c.vz_mps) > p.max_speed_z_mps * (1.0 + kLimitTolerance)) {
    out.vz_mps = std::copysign(p.max_speed_z_mps, c.vz_mps);
    s.z = true;
  }
  if (std::abs(c.yaw_rate_radps) > p.max_yaw_rate_radps * (1.0 + kLimitTolerance)) {
    out.yaw_rate_radps = std::copysign(p.max_yaw_rate_radps, c.yaw_rate_radps);
    s.yaw_rate = true;
  }
  if (which != nullptr) *which = s;
  return out;
}

CommandVerdict CommandWatchdog::on_command(const Command& command, std::int64_t now_sim_ns) {
  const CommandVerdict verdict = check(command, params_);
  if (!is_accepted(verdict)) {
    ++rejected_;
    ++rejected_by_reason_[static_cast<int>(verdict)];
    return verdict;
  }
  ++accepted_;
  Command applied = command;
  if (verdict == CommandVerdict::kSaturated) {
    Saturation which;
    applied = saturate(command, params_, &which);
    ++saturated_;
    if (which.xy) ++saturated_by_limit_[static_cast<int>(CommandVerdict::kSpeedXyLimit)];
    if (which.z) ++saturated_by_limit_[static_cast<int>(CommandVerdict::kSpeedZLimit)];
    if (which.yaw_rate) ++saturated_by_limit_[static_cast<int>(CommandVerdict::kYawRateLimit)];
  }
  if (state_ == FailsafeState::kLanding || awaiting_operator()) {
    ++ignored_;
    return verdict;
  }
  last_command_ = applied;
  last_command_sim_ns_ = now_sim_ns;
  have_command_ = true;
  enter(FailsafeState::kTracking);
  setpoint_ = {Setpoint::Kind::kVelocity, applied};
  return verdict;
}

Setpoint CommandWatchdog::update(std::int64_t now_sim_ns, bool landed) {
  const std::int64_t age_ns =
      have_command_ && now_sim_ns > last_command_sim_ns_ ? now_sim_ns - last_command_sim_ns_ : 0;
  switch (state_) {
    case FailsafeState::kWaiting:
    case FailsafeState::kLanded:
      setpoint_ = {};
      break;
    case FailsafeState::kTracking:
      if (age_ns >= land_after_ns_) {
        enter(FailsafeState::kLanding);
        setpoint_ = {Setpoint::Kind::kLand, {}};
      } else if (age_ns >= hold_after_ns_) {
        enter(FailsafeState::kHold);
        setpoint_ = {Setpoint::Kind::kHold, {}};
      } else {
        setpoint_ = {Setpoint::Kind::kVelocity, last_command_};
      }
      break;
    case FailsafeState::kHold:
      if (age_ns >= land_after_ns_) {
        enter(FailsafeState::kLanding);
        setpoint_ = {Setpoint::Kind::kLand, {}};
      } else {
        setpoint_ = {Setpoint::Kind::kHold, {}};
      }
      break;
    case FailsafeState::kLanding:
      if (landed) {
        enter(FailsafeState::kLanded);
        setpoint_ = {};
      } else {
        setpoint_ = {Setpoint::Kind::kLand, {}};
      }
      break;
  }
  return setpoint_;
}

bool CommandWatchdog::failsafe_active() const {
  return state_ == FailsafeState::kHold || state_ == FailsafeState::kLanding ||
         state_ == FailsafeState::kLanded;
}

double CommandWatchdog::command_age_s(std::int64_t now_sim_ns) const {
  if (!have_command_ || now_sim_ns <= last_command_sim_ns_) return 0.0;
  return static_cast<double>(now_sim_ns - last_command_sim_ns_) * 1e-9;
}

std::uint64_t CommandWatchdog::saturated(CommandVerdict limit) const {
  return saturated_by_limit_[static_cast<int>(limit)];
}

std::uint64_t CommandWatchdog::rejected(CommandVerdict reason) const {
  return rejected_by_reason_[static_cast<int>(reason)];
}

void CommandWatchdog::restart() {
  enter(FailsafeState::kWaiting);
  have_command_ = false;
  last_command_ = {};
  last_command_sim_ns_ = 0;
  setpoint_ = {};
}

void CommandWatchdog::enter(FailsafeState s) {
  if (s == state_) return;
  const bool was_active = failsafe_active();
  state_ = s;
  ++transitions_;
  if (!was_active && failsafe_active()) ++failsafe_events_;
}

}  // namespace dvpf::vehicle_link
