// Tests of the heartbeat health rule (heartbeat_health.hpp).
#include "dvpf/vehicle_link/heartbeat_health.hpp"

#include <gtest/gtest.h>

namespace dvpf::vehicle_link {
namespace {

using msg::Health;

// Tests that a quiet vehicle is ok at every beat.
TEST(HeartbeatHealthTest, QuietIsOk) {
  HeartbeatHealth h;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(h.beat({}), Health::kOk);
}

// Tests that a new rejection or lagging step warns once (at the beat that sees it), and an
// active failsafe warns for as long as it is active.
TEST(HeartbeatHealthTest, NewRejectionsAndLagWarnOnceFailsafeWarnsWhileActive) {
  HeartbeatHealth h;
  HealthInputs in;
  in.rejected_commands = 3;
  EXPECT_EQ(h.beat(in), Health::kWarn);
  EXPECT_EQ(h.beat(in), Health::kOk);  // no new rejection since
  in.lagging_steps = 1;
  EXPECT_EQ(h.beat(in), Health::kWarn);
  EXPECT_EQ(h.beat(in), Health::kOk);
  in.failsafe_active = true;
  EXPECT_EQ(h.beat(in), Health::kWarn);
  EXPECT_EQ(h.beat(in), Health::kWarn);
  in.failsafe_active = false;
  EXPECT_EQ(h.beat(in), Health::kOk);
}

// Tests that a collision and an emergency stop are errors while they last, a backend error
// only at the beat that sees it, and that an error outranks every warning.
TEST(HeartbeatHealthTest, ErrorsOutrankWarnings) {
  HeartbeatHealth h;
  HealthInputs in;
  in.failsafe_active = true;
  in.rejected_commands = 1;
  in.backend_errors = 1;
  EXPECT_EQ(h.beat(in), Health::kError);
  EXPECT_EQ(h.beat(in), Health::kWarn);  // the failsafe still on, no new backend error
  in.failsafe_active = false;
  in.backend_errors = 1000;
  EXPECT_EQ(h.beat(in), Health::kError);
  EXPECT_EQ(h.beat(in), Health::kOk);
  in.collided = true;
  EXPECT_EQ(h.beat(in), Health::kError);
  EXPECT_EQ(h.beat(in), Health::kError);
  in.collided = false;
  in.emergency_stop = true;
  EXPECT_EQ(h.beat(in), Health::kError);
  EXPECT_EQ(h.beat(in), Health::kError);
  in.emergency_stop = false;
  EXPECT_EQ(h.beat(in), Health::kOk);
}

}  // namespace
}  // namespace dvpf::vehicle_link
