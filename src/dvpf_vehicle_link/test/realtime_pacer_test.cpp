// Tests of the real-time pacing (realtime_pacer.hpp): steady time given, no clock read.
#include "dvpf/vehicle_link/realtime_pacer.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

namespace dvpf::vehicle_link {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kT0 = 123'456'789'000;  // any steady-clock origin

// Tests that waking on time steps one period of sim time (scaled) and plans the next period.
TEST(RealTimePacerTest, OnTimeWakeUpsStepOnePeriodScaled) {
  RealTimePacer p(2 * kMs, 1.5, 50 * kMs, kT0);
  EXPECT_EQ(p.next_wake_steady_ns(), kT0 + 2 * kMs);
  for (int i = 1; i <= 10; ++i) {
    const PacerStep s = p.wake(kT0 + i * 2 * kMs);
    EXPECT_EQ(s.dt_sim_ns, 3 * kMs);
    EXPECT_EQ(s.dropped_wall_ns, 0);
    EXPECT_EQ(s.wall_elapsed_ns, i * 2 * kMs);
    EXPECT_EQ(p.next_wake_steady_ns(), kT0 + (i + 1) * 2 * kMs);
  }
}

// Tests that an early wake-up (a command) steps the time since the previous one and keeps
// the plan.
TEST(RealTimePacerTest, EarlyWakeUpStepsTheElapsedTimeAndKeepsThePlan) {
  RealTimePacer p(2 * kMs, 1.0, 50 * kMs, kT0);
  const PacerStep early = p.wake(kT0 + kMs / 2);
  EXPECT_EQ(early.dt_sim_ns, kMs / 2);
  EXPECT_EQ(p.next_wake_steady_ns(), kT0 + 2 * kMs);
  const PacerStep rest = p.wake(kT0 + 2 * kMs);
  EXPECT_EQ(rest.dt_sim_ns, 3 * kMs / 2);  // early + rest = one period: no time lost or doubled
  EXPECT_EQ(p.next_wake_steady_ns(), kT0 + 4 * kMs);
}

// Tests that a stall beyond the cap drops the excess, and that the plan catches up by at most
// 4 periods (a short lateness is caught up, a long one is not burst through).
TEST(RealTimePacerTest, StallIsCappedAndNotBurstThrough) {
  RealTimePacer p(2 * kMs, 2.0, 50 * kMs, kT0);
  const PacerStep stall = p.wake(kT0 + 200 * kMs);
  EXPECT_EQ(stall.dropped_wall_ns, 150 * kMs);
  EXPECT_EQ(stall.dt_sim_ns, 100 * kMs);                // 50 ms of wall time, scale 2
  EXPECT_EQ(p.next_wake_steady_ns(), kT0 + 202 * kMs);  // a period from now, no burst

  RealTimePacer q(2 * kMs, 1.0, 50 * kMs, kT0);
  q.wake(kT0 + 7 * kMs);  // 3.5 periods late: the missed slots are caught up
  EXPECT_EQ(q.next_wake_steady_ns(), kT0 + 4 * kMs);
  EXPECT_LT(q.next_wake_steady_ns(), kT0 + 7 * kMs);
}

// Tests the invariant over a random schedule of wake-ups (early, on time, late, stalls): the
// sim time is the scaled wall time minus the dropped time (within the rounding of each step),
// no step exceeds the cap, and the next wake-up is never more than 4 periods behind.
TEST(RealTimePacerTest, SimTimeIsScaledWallTimeMinusDroppedTime) {
  constexpr double kScale = 0.7;
  const std::int64_t period = 2 * kMs;
  const std::int64_t cap = 50 * kMs;
  RealTimePacer p(period, kScale, cap, kT0);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::int64_t> gap(0, 8 * kMs);
  std::int64_t now = kT0;
  std::int64_t sim = 0;
  std::int64_t dropped = 0;
  int steps = 0;
  for (int i = 0; i < 5000; ++i) {
    now += (i % 500 == 499) ? 300 * kMs : gap(rng);
    const PacerStep s = p.wake(now);
    ++steps;
    EXPECT_GE(s.dt_sim_ns, 0);
    EXPECT_LE(s.dt_sim_ns, static_cast<std::int64_t>(kScale * static_cast<double>(cap)) + 1);
    EXPECT_GE(s.dropped_wall_ns, 0);
    EXPECT_EQ(s.wall_elapsed_ns, now - kT0);
    EXPECT_GE(p.next_wake_steady_ns(), now - 4 * period);
    sim += s.dt_sim_ns;
    dropped += s.dropped_wall_ns;
  }
  const double expected = kScale * static_cast<double>(now - kT0 - dropped);
  EXPECT_NEAR(static_cast<double>(sim), expected, 0.5 * steps + 1.0);
  EXPECT_GE(dropped, 9 * 250 * kMs);  // every 300 ms stall lost at least 250 ms
}

// Tests that nonsense settings are refused naming the argument.
TEST(RealTimePacerTest, RefusesNonPositiveSettings) {
  EXPECT_THROW(RealTimePacer(0, 1.0, kMs, 0), std::invalid_argument);
  EXPECT_THROW(RealTimePacer(kMs, 0.0, kMs, 0), std::invalid_argument);
  EXPECT_THROW(RealTimePacer(kMs, -1.0, kMs, 0), std::invalid_argument);
  EXPECT_THROW(RealTimePacer(kMs, 1.0, 0, 0), std::invalid_argument);
  try {
    RealTimePacer(kMs, std::numeric_limits<double>::quiet_NaN(), kMs, 0);
    ADD_FAILURE() << "NaN scale accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("time_scale"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvpf::vehicle_link
