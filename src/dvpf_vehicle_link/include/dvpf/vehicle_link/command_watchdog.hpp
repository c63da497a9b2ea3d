// The command watchdog / failsafe of the vehicle link: checks every velocity command against
// limits and decides, from the time since the last valid command, whether the vehicle tracks
// commands, holds its position or lands. Pure logic: no clock, no middleware; the caller
// passes `now_sim_ns` (the vehicle's time, int64 nanoseconds: the backend's sim time in the
// vehicle link; monotonic) to every call.
//
// State machine (times are measured from the last *accepted* command, t_cmd):
//
//   kWaiting --valid command--> kTracking
//   kTracking --now - t_cmd >= hold_after_s--> kHold            (failsafe_active)
//   kHold --valid command--> kTracking
//   kHold --now - t_cmd >= land_after_s--> kLanding              (failsafe_active)
//   kLanding --vehicle reports landed--> kLanded                 (failsafe_active)
//   kLanded --restart() (the operator's resume)--> kWaiting      (Relaunch::kOperator, default)
//   kLanded --valid command--> kTracking                         (Relaunch::kCommand)
//
// - kWaiting (no command yet) asks for nothing: the vehicle stays in its start mode.
// - In kLanding, commands are checked and counted but ignored (`ignored_commands()`): a
//   failsafe landing is latched until touchdown, so a stuttering command source cannot
//   bounce the vehicle between landing and flight.
// - After a failsafe landing (kLanded) the vehicle stays on the ground until the operator
//   flies it again (Relaunch::kOperator, the default: commands are ignored and counted as in
//   kLanding; the vehicle link restarts the watchdog on the operator's resume): a link that
//   comes back after a failsafe must not launch the vehicle on its own. Relaunch::kCommand is
//   the old rule (the next valid command re-launches), for simulations that fly unattended.
// - Limits (what a flight stack does: PX4 constrains velocity set points to its maxima): a
//   finite command over a limit but within `saturation_bound` times it is SATURATED (the
//   horizontal velocity scaled back to max_speed_xy_mps along its direction, vz and the yaw
//   rate clamped, each on its own) and accepted: it refreshes t_cmd, so a valid but saturated
//   stream never triggers the failsafe. Saturations are counted per limit.
// - Rejected commands (NaN/Inf, or beyond saturation_bound times a limit) never refresh t_cmd:
//   a stream of bad commands triggers the failsafe like no commands at all.
// - Time going backwards (now_sim_ns < t_cmd) is treated as age 0 (never a spurious failsafe).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dvpf::vehicle_link {

/// A velocity command in the world frame (the DVPF action).
struct Command {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double vz_mps = 0.0;
  double yaw_rate_radps = 0.0;
  bool operator==(const Command&) const = default;
};

/// Who may fly the vehicle again after a failsafe landing.
enum class Relaunch {
  kOperator,  ///< only the operator (take off, then resume: CommandWatchdog::restart())
  kCommand,   ///< the next valid command
};
/// "operator", "command".
std::string_view to_string(Relaunch relaunch);
/// Parses "operator" / "command"; std::nullopt for anything else.
std::optional<Relaunch> parse_relaunch(std::string_view text);

struct WatchdogParams {
  /// No accepted command for this long: hold position. > 0.
  double hold_after_s = 0.5;
  /// No accepted command for this long (from the last command, not from the hold): land.
  /// >= hold_after_s.
  double land_after_s = 3.0;
  /// Limits; a command beyond one is saturated to it (up to saturation_bound). > 0.
  double max_speed_xy_mps = 2.0;  ///< on the horizontal norm sqrt(vx^2 + vy^2)
  double max_speed_z_mps = 1.0;   ///< on |vz|
  double max_yaw_rate_radps = 2.0;
  /// Sanity bound, a factor of each limit: beyond saturation_bound * limit a command is
  /// rejected (a sender that far off is broken, not eager). >= 1 (1: reject every excess).
  double saturation_bound = 2.0;
  /// After a failsafe landing: wait for the operator (default) or re-launch on a command.
  Relaunch relaunch = Relaunch::kOperator;

  /// Throws std::invalid_argument naming the field and the value when a value is non-finite
  /// or out of range.
  void validate() const;
};

enum class FailsafeState { kWaiting, kTracking, kHold, kLanding, kLanded };

/// "waiting", "tracking", "hold", "landing", "landed".
std::string_view to_string(FailsafeState state);

/// Why a command was rejected (kAccepted when it was not; kSaturated: accepted after
/// saturation). The limit verdicts mean "beyond saturation_bound times that limit".
enum class CommandVerdict {
  kAccepted,
  kNotFinite,
  kSpeedXyLimit,
  kSpeedZLimit,
  kYawRateLimit,
  kSaturated,
};
/// "accepted", "not finite", ...
std::string_view to_string(CommandVerdict verdict);
/// True for kAccepted and kSaturated.
inline bool is_accepted(CommandVerdict v) {
  return v == CommandVerdict::kAccepted || v == CommandVerdict::kSaturated;
}

/// Which limits a command was saturated on (from saturate()).
struct Saturation {
  bool xy = false;
  bool z = false;
  bool yaw_rate = false;
  bool any() const { return xy || z || yaw_rate; }
};

/// What the vehicle should do now.
struct Setpoint {
  enum class Kind {
    kNone,       ///< nothing asked (kWaiting, kLanded): leave the vehicle's mode alone
    kVelocity,   ///< track `velocity`
    kHold,       ///< hold the current position
    kLand,       ///< land where it is
    kMotorsOff,  ///< motors off at once (an operator's disarm or emergency stop; never the
                 ///< watchdog's)
  };
  Kind kind = Kind::kNone;
  Command velocity;
  bool operator==(const Setpoint&) const = default;
};

class CommandWatchdog {
 public:
  /// Validates `params` (throws std::invalid_argument).
  explicit CommandWatchdog(WatchdogParams params);

  /// Checks `command` (received at `now_sim_ns`). When accepted (saturated if over a limit), it
  /// becomes the tracked command and refreshes the timer (unless in kLanding, where it is
  /// ignored and counted). Rejected commands are counted per reason and change nothing else.
  CommandVerdict on_command(const Command& command, std::int64_t now_sim_ns);

  /// Advances the state machine to `now_sim_ns`; `landed` is the vehicle's touchdown flag (used
  /// to leave kLanding). Returns the set point for the vehicle. Call it at the control rate.
  Setpoint update(std::int64_t now_sim_ns, bool landed);

  /// Back to kWaiting with no command (the counters are kept): after an operator hold, so that
  /// only commands that arrive after the resume fly and their age starts from them.
  void restart();

  FailsafeState state() const { return state_; }
  /// True in kHold, kLanding and kLanded.
  bool failsafe_active() const;
  /// True in kLanded under Relaunch::kOperator: commands are ignored until restart().
  bool awaiting_operator() const {
    return state_ == FailsafeState::kLanded && params_.relaunch == Relaunch::kOperator;
  }
  /// Seconds since the last accepted command at `now_sim_ns` (0 before the first one).
  double command_age_s(std::int64_t now_sim_ns) const;
  /// The current set point (as returned by the last update()).
  const Setpoint& setpoint() const { return setpoint_; }

  /// Accepted commands, saturated ones included.
  std::uint64_t accepted_commands() const { return accepted_; }
  /// Accepted commands that were saturated on at least one limit.
  std::uint64_t saturated_commands() const { return saturated_; }
  /// Saturations per limit: kSpeedXyLimit, kSpeedZLimit or kYawRateLimit (0 for the others).
  std::uint64_t saturated(CommandVerdict limit) const;
  std::uint64_t rejected_commands() const { return rejected_; }
  std::uint64_t rejected(CommandVerdict reason) const;
  /// Valid commands that arrived during a failsafe landing, or after it while waiting for the
  /// operator (Relaunch::kOperator).
  std::uint64_t ignored_commands() const { return ignored_; }
  /// Times the failsafe became active (entered kHold or kLanding from a tracking or waiting
  /// state).
  std::uint64_t failsafe_events() const { return failsafe_events_; }
  /// Number of state changes so far (to detect them cheaply).
  std::uint64_t transitions() const { return transitions_; }

  const WatchdogParams& params() const { return params_; }

  /// The verdict for `command` under `params`, without any state (kSaturated when a finite
  /// command is over a limit but within the sanity bound).
  static CommandVerdict check(const Command& command, const WatchdogParams& params);
  /// `command` saturated to the limits of `params` (horizontal norm scaled along its
  /// direction, vz and yaw rate clamped); `which` tells which limits applied. Within a relative
  /// 1e-9 of a limit counts as at it (no saturation for rounding).
  static Command saturate(const Command& command, const WatchdogParams& params,
                          Saturation* which = nullptr);

 private:
  void enter(FailsafeState s);

  WatchdogParams params_;
  std::int64_t hold_after_ns_;
  std::int64_t land_after_ns_;
  FailsafeState state_ = FailsafeState::kWaiting;
  Setpoint setpoint_;
  Command last_command_;
  bool have_command_ = false;
  std::int64_t last_command_sim_ns_ = 0;
  std::uint64_t accepted_ = 0;
  std::uint64_t rejected_ = 0;
  std::uint64_t rejected_by_reason_[6] = {0, 0, 0, 0, 0, 0};
  std::uint64_t saturated_ = 0;
  std::uint64_t saturated_by_limit_[6] = {0, 0, 0, 0, 0, 0};
  std::uint64_t ignored_ = 0;
  std::uint64_t transitions_ = 0;
  std::uint64_t failsafe_events_ = 0;
};

}  // namespace dvpf::vehicle_link
