// Tests of CommandWatchdog: the failsafe state machine with time moved by hand.
#include "dvpf/vehicle_link/command_watchdog.hpp"

#include <cmath>
#include <limits>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace dvpf::vehicle_link {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using Kind = Setpoint::Kind;
using S = FailsafeState;

const Command kForward{0.5, 0.0, 0.0, 0.0};

// One scripted event: at t_ms, optionally a command, then update(); expect state and set point.
struct Event {
  std::int64_t t_ms;
  bool send;
  Command command;
  bool landed;
  S state;
  Kind kind;
};

struct Script {
  const char* name;
  std::vector<Event> events;
};

// Tests that scripted command streams drive the documented state machine (default params:
// hold after 0.5 s, land after 3 s).
TEST(CommandWatchdogTest, FollowsTheDocumentedStateMachine) {
  const std::vector<Script> scripts = {
      {"no command ever: waits, asks nothing",
       {{0, false, {}, false, S::kWaiting, Kind::kNone},
        {10'000, false, {}, false, S::kWaiting, Kind::kNone}}},
      {"steady commands keep tracking",
       {{0, true, kForward, false, S::kTracking, Kind::kVelocity},
        {400, true, kForward, false, S::kTracking, Kind::kVelocity},
        {800, true, kForward, false, S::kTracking, Kind::kVelocity},
        {1200, false, {}, false, S::kTracking, Kind::kVelocity}}},
      {"stop: hold at exactly 0.5 s, land at exactly 3 s, landed on touchdown",
       {{0, true, kForward, false, S::kTracking, Kind::kVelocity},
        {499, false, {}, false, S::kTracking, Kind::kVelocity},
        {500, false, {}, false, S::kHold, Kind::kHold},
        {2999, false, {}, false, S::kHold, Kind::kHold},
        {3000, false, {}, false, S::kLanding, Kind::kLand},
        {5000, false, {}, false, S::kLanding, Kind::kLand},
        {6000, false, {}, true, S::kLanded, Kind::kNone}}},
      {"a command during hold resumes tracking",
       {{0, true, kForward, false, S::kTracking, Kind::kVelocity},
        {1000, false, {}, false, S::kHold, Kind::kHold},
        {1100, true, kForward, false, S::kTracking, Kind::kVelocity},
        {1500, false, {}, false, S::kTracking, Kind::kVelocity},
        {1600, false, {}, false, S::kHold, Kind::kHold}}},
      {"a command during landing is ignored, and after touchdown (the operator re-launches)",
       {{0, true, kForward, false, S::kTracking, Kind::kVelocity},
        {3000, false, {}, false, S::kLanding, Kind::kLand},
        {3100, true, kForward, false, S::kLanding, Kind::kLand},
        {3200, false, {}, true, S::kLanded, Kind::kNone},
        {3300, true, kForward, false, S::kLanded, Kind::kNone},
        {60'000, true, kForward, true, S::kLanded, Kind::kNone}}},
      {"a long gap jumps straight from tracking to landing",
       {{0, true, kForward, false, S::kTracking, Kind::kVelocity},
        {10'000, false, {}, false, S::kLanding, Kind::kLand}}},
      {"rejected commands do not refresh the timer",
       {{0, true, kForward, false, S::kTracking, Kind::kVelocity},
        {300, true, {kNaN, 0, 0, 0}, false, S::kTracking, Kind::kVelocity},
        {500, true, {9.0, 0, 0, 0}, false, S::kHold, Kind::kHold},
        {3000, true, {0, 0, 0, kInf}, false, S::kLanding, Kind::kLand}}},
      {"bad commands alone never leave waiting",
       {{0, true, {kNaN, kNaN, kNaN, kNaN}, false, S::kWaiting, Kind::kNone},
        {100, true, {0, 0, 5.0, 0}, false, S::kWaiting, Kind::kNone}}},
      {"time going backwards is age 0, not a failsafe",
       {{1000, true, kForward, false, S::kTracking, Kind::kVelocity},
        {200, false, {}, false, S::kTracking, Kind::kVelocity},
        {1400, false, {}, false, S::kTracking, Kind::kVelocity}}},
      {"landed flag while tracking or holding changes nothing",
       {{0, true, kForward, true, S::kTracking, Kind::kVelocity},
        {600, false, {}, true, S::kHold, Kind::kHold}}},
  };
  for (const Script& script : scripts) {
    SCOPED_TRACE(script.name);
    CommandWatchdog w(WatchdogParams{});
    for (const Event& e : script.events) {
      SCOPED_TRACE("t = " + std::to_string(e.t_ms) + " ms");
      if (e.send) w.on_command(e.command, e.t_ms * kMs);
      const Setpoint sp = w.update(e.t_ms * kMs, e.landed);
      EXPECT_EQ(w.state(), e.state) << to_string(w.state()) << " vs " << to_string(e.state);
      EXPECT_EQ(sp.kind, e.kind);
      EXPECT_EQ(w.failsafe_active(),
                e.state == S::kHold || e.state == S::kLanding || e.state == S::kLanded);
      if (e.kind == Kind::kVelocity) {
        EXPECT_EQ(sp.velocity, kForward);
      }
    }
  }
}

// Tests the re-launch rule after a failsafe landing: by default (Relaunch::kOperator) no
// command flies the vehicle again, however fresh, until restart() (the operator's resume);
// then the next command tracks. With Relaunch::kCommand the next valid command re-launches.
TEST(CommandWatchdogTest, AfterAFailsafeLandingOnlyTheOperatorRelaunchesByDefault) {
  const auto land = [](CommandWatchdog& w) {
    w.on_command(kForward, 0);
    w.update(0, false);
    w.update(3000 * kMs, false);
    ASSERT_EQ(w.state(), S::kLanding);
    w.update(4000 * kMs, true);
    ASSERT_EQ(w.state(), S::kLanded);
  };
  {
    CommandWatchdog w(WatchdogParams{});
    EXPECT_EQ(w.params().relaunch, Relaunch::kOperator);
    land(w);
    EXPECT_TRUE(w.awaiting_operator());
    for (int i = 0; i < 50; ++i) {
      const std::int64_t t = (4100 + 20 * i) * kMs;
      EXPECT_TRUE(is_accepted(w.on_command(kForward, t)));  // valid, but not flown
      EXPECT_EQ(w.update(t, true).kind, Kind::kNone);
      EXPECT_EQ(w.state(), S::kLanded);
    }
    EXPECT_EQ(w.ignored_commands(), 50U);
    EXPECT_EQ(w.failsafe_events(), 1U);
    w.restart();  // the operator took off and resumed
    EXPECT_EQ(w.state(), S::kWaiting);
    EXPECT_FALSE(w.failsafe_active());
    EXPECT_FALSE(w.awaiting_operator());
    w.on_command(kForward, 6000 * kMs);
    const Setpoint sp = w.update(6000 * kMs, false);
    EXPECT_EQ(w.state(), S::kTracking);
    EXPECT_EQ(sp.kind, Kind::kVelocity);
    EXPECT_EQ(sp.velocity, kForward);
    // And the failsafe works again after the re-launch.
    w.update(6500 * kMs, false);
    EXPECT_EQ(w.state(), S::kHold);
    EXPECT_EQ(w.failsafe_events(), 2U);
  }
  {
    WatchdogParams p;
    p.relaunch = Relaunch::kCommand;
    CommandWatchdog w(p);
    land(w);
    EXPECT_FALSE(w.awaiting_operator());
    w.on_command(kForward, 4100 * kMs);
    EXPECT_EQ(w.update(4100 * kMs, true).kind, Kind::kVelocity);
    EXPECT_EQ(w.state(), S::kTracking);
    EXPECT_EQ(w.ignored_commands(), 0U);
  }
  EXPECT_EQ(parse_relaunch("operator"), Relaunch::kOperator);
  EXPECT_EQ(parse_relaunch("command"), Relaunch::kCommand);
  EXPECT_EQ(parse_relaunch("Operator"), std::nullopt);
  EXPECT_EQ(to_string(Relaunch::kCommand), "command");
}

struct VerdictCase {
  Command command;
  CommandVerdict verdict;
};

// Tests that each command is judged against the limits: NaN/Inf and beyond twice a limit are
// rejected; over a limit but within the sanity bound is saturated (accepted); at a limit is
// accepted as it is.
TEST(CommandWatchdogTest, ChecksEveryComponentAgainstItsLimit) {
  WatchdogParams p;
  p.max_speed_xy_mps = 2.0;
  p.max_speed_z_mps = 1.0;
  p.max_yaw_rate_radps = 1.5;
  p.saturation_bound = 2.0;
  const std::vector<VerdictCase> cases = {
      {{0, 0, 0, 0}, CommandVerdict::kAccepted},
      {{2.0, 0, 0, 0}, CommandVerdict::kAccepted},                  // at the limit
      {{2.0 * (1.0 + 1e-12), 0, 0, 0}, CommandVerdict::kAccepted},  // rounding, not over
      {{1.4, 1.4, 0, 0}, CommandVerdict::kAccepted},                // norm 1.98
      {{1.5, 1.5, 0, 0}, CommandVerdict::kSaturated},               // norm 2.12: each axis fine
      {{-2.01, 0, 0, 0}, CommandVerdict::kSaturated},
      {{0, 0, -1.0, 0}, CommandVerdict::kAccepted},
      {{0, 0, 1.01, 0}, CommandVerdict::kSaturated},
      {{0, 0, 0, -1.6}, CommandVerdict::kSaturated},
      {{0, 0, 0, 3.0}, CommandVerdict::kSaturated},       // exactly at the bound
      {{-4.0, 0, 0, 0}, CommandVerdict::kSaturated},      // exactly at the bound
      {{3.0, 3.0, 0, 0}, CommandVerdict::kSpeedXyLimit},  // norm 4.24 > 2 x 2.0
      {{-4.01, 0, 0, 0}, CommandVerdict::kSpeedXyLimit},
      {{0, 0, 2.01, 0}, CommandVerdict::kSpeedZLimit},
      {{0, 0, 0, -3.01}, CommandVerdict::kYawRateLimit},
      {{kNaN, 0, 0, 0}, CommandVerdict::kNotFinite},
      {{0, kNaN, 0, 0}, CommandVerdict::kNotFinite},
      {{0, 0, kNaN, 0}, CommandVerdict::kNotFinite},
      {{0, 0, 0, kNaN}, CommandVerdict::kNotFinite},
      {{kInf, 0, 0, 0}, CommandVerdict::kNotFinite},
      {{0, 0, -kInf, 0}, CommandVerdict::kNotFinite},
      {{1e308, 1e308, 0, 0}, CommandVerdict::kSpeedXyLimit},  // hypot does not overflow to NaN
  };
  CommandWatchdog w(p);
  std::uint64_t expected_rejected = 0;
  std::uint64_t expected_saturated = 0;
  for (const VerdictCase& c : cases) {
    SCOPED_TRACE(std::string(to_string(c.verdict)));
    EXPECT_EQ(CommandWatchdog::check(c.command, p), c.verdict);
    EXPECT_EQ(w.on_command(c.command, 0), c.verdict);
    if (!is_accepted(c.verdict)) ++expected_rejected;
    if (c.verdict == CommandVerdict::kSaturated) ++expected_saturated;
  }
  EXPECT_EQ(w.rejected_commands(), expected_rejected);
  EXPECT_EQ(w.rejected(CommandVerdict::kNotFinite), 6U);
  EXPECT_EQ(w.rejected(CommandVerdict::kSpeedXyLimit), 3U);
  EXPECT_EQ(w.rejected(CommandVerdict::kSpeedZLimit), 1U);
  EXPECT_EQ(w.rejected(CommandVerdict::kYawRateLimit), 1U);
  EXPECT_EQ(w.accepted_commands(), cases.size() - expected_rejected);
  EXPECT_EQ(w.saturated_commands(), expected_saturated);
  EXPECT_EQ(w.saturated(CommandVerdict::kSpeedXyLimit), 3U);
  EXPECT_EQ(w.saturated(CommandVerdict::kSpeedZLimit), 1U);
  EXPECT_EQ(w.saturated(CommandVerdict::kYawRateLimit), 2U);
}

// Tests that saturation keeps the horizontal direction, clamps vz and the yaw rate on their
// own, keeps signs, and that the tracked set point is the saturated command.
TEST(CommandWatchdogTest, SaturatesToTheLimitsKeepingTheHorizontalDirection) {
  WatchdogParams p;  // 2.0 m/s xy, 1.0 m/s z, 2.0 rad/s yaw, bound 2
  Saturation which;
  const Command out = CommandWatchdog::saturate({3.0, -1.5, -1.5, -2.9}, p, &which);
  EXPECT_TRUE(which.xy && which.z && which.yaw_rate);
  EXPECT_NEAR(std::hypot(out.vx_mps, out.vy_mps), 2.0, 1e-12);
  EXPECT_NEAR(std::atan2(out.vy_mps, out.vx_mps), std::atan2(-1.5, 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(out.vz_mps, -1.0);
  EXPECT_DOUBLE_EQ(out.yaw_rate_radps, -2.0);
  const Command inside{1.0, 0.5, 0.2, 1.9};
  EXPECT_EQ(CommandWatchdog::saturate(inside, p, &which), inside);
  EXPECT_FALSE(which.any());

  CommandWatchdog w(p);
  EXPECT_EQ(w.on_command({0.0, 0.0, 0.0, 2.9}, 0), CommandVerdict::kSaturated);
  const Setpoint sp = w.update(kMs, false);
  ASSERT_EQ(sp.kind, Kind::kVelocity);
  EXPECT_DOUBLE_EQ(sp.velocity.yaw_rate_radps, 2.0);
}

// Tests that a valid but saturated command stream never triggers the failsafe, while a stream
// beyond the sanity bound does (hold after 0.5 s), and that failsafe events are counted.
TEST(CommandWatchdogTest, SaturatedStreamNeverTriggersTheFailsafe) {
  WatchdogParams p;
  CommandWatchdog w(p);
  const Command eager{0.0, 2.5, 0.0, 2.9};  // over the xy and yaw limits, within 2x
  for (std::int64_t t = 0; t <= 5000; t += 20) {
    ASSERT_EQ(w.on_command(eager, t * kMs), CommandVerdict::kSaturated);
    w.update(t * kMs + kMs, false);
    ASSERT_EQ(w.state(), S::kTracking) << "at " << t << " ms";
  }
  EXPECT_EQ(w.failsafe_events(), 0U);
  EXPECT_EQ(w.saturated_commands(), 251U);
  EXPECT_EQ(w.rejected_commands(), 0U);
  const Command broken{0.0, 0.0, 0.0, 4.5};  // beyond 2 x 2.0 rad/s
  for (std::int64_t t = 5020; t <= 6000; t += 20) {
    ASSERT_EQ(w.on_command(broken, t * kMs), CommandVerdict::kYawRateLimit);
    w.update(t * kMs + kMs, false);
  }
  EXPECT_EQ(w.state(), S::kHold);
  EXPECT_EQ(w.failsafe_events(), 1U);
  w.on_command(eager, 6100 * kMs);
  w.update(6101 * kMs, false);
  EXPECT_EQ(w.state(), S::kTracking);
  w.update(9000 * kMs, false);  // hold, then land
  w.update(9500 * kMs, false);
  EXPECT_EQ(w.state(), S::kLanding);
  EXPECT_EQ(w.failsafe_events(), 2U);  // hold -> landing is the same event
}

// Tests that custom timings are honoured and that ignored commands are counted.
TEST(CommandWatchdogTest, HonoursCustomTimingsAndCountsIgnoredCommands) {
  WatchdogParams p;
  p.hold_after_s = 0.2;
  p.land_after_s = 0.2;  // equal: straight to landing
  CommandWatchdog w(p);
  w.on_command(kForward, 0);
  EXPECT_EQ(w.update(199 * kMs, false).kind, Kind::kVelocity);
  EXPECT_EQ(w.update(200 * kMs, false).kind, Kind::kLand);
  EXPECT_DOUBLE_EQ(w.command_age_s(200 * kMs), 0.2);
  w.on_command(kForward, 250 * kMs);
  w.on_command(kForward, 260 * kMs);
  EXPECT_EQ(w.ignored_commands(), 2U);
  EXPECT_EQ(w.accepted_commands(), 3U);
  EXPECT_EQ(w.state(), S::kLanding);
}

struct BadParams {
  const char* field;
  WatchdogParams params;
};

// Tests that invalid parameters throw, naming the field.
TEST(CommandWatchdogTest, RejectsInvalidParametersNamingTheField) {
  auto with = [](auto set) {
    WatchdogParams p;
    set(p);
    return p;
  };
  const std::vector<BadParams> cases = {
      {"hold_after_s", with([](WatchdogParams& p) { p.hold_after_s = 0.0; })},
      {"hold_after_s", with([](WatchdogParams& p) { p.hold_after_s = -1.0; })},
      {"hold_after_s", with([](WatchdogParams& p) { p.hold_after_s = kNaN; })},
      {"land_after_s", with([](WatchdogParams& p) { p.land_after_s = 0.4; })},
      {"land_after_s", with([](WatchdogParams& p) { p.land_after_s = kInf; })},
      {"max_speed_xy_mps", with([](WatchdogParams& p) { p.max_speed_xy_mps = 0.0; })},
      {"max_speed_z_mps", with([](WatchdogParams& p) { p.max_speed_z_mps = kNaN; })},
      {"max_yaw_rate_radps", with([](WatchdogParams& p) { p.max_yaw_rate_radps = -2.0; })},
      {"saturation_bound", with([](WatchdogParams& p) { p.saturation_bound = 0.9; })},
      {"saturation_bound", with([](WatchdogParams& p) { p.saturation_bound = kNaN; })},
  };
  for (const BadParams& c : cases) {
    SCOPED_TRACE(c.field);
    try {
      CommandWatchdog w(c.params);
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(std::regex_search(e.what(),
                                    std::regex(std::string("WatchdogParams\\.") + c.field + " = ")))
          << e.what();
    }
  }
}

}  // namespace
}  // namespace dvpf::vehicle_link
