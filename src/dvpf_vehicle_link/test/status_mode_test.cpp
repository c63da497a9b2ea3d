// Tests of the status mode mapping (status_mode.hpp).
#include "dvpf/vehicle_link/status_mode.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace dvpf::vehicle_link {
namespace {

using msg::VehicleMode;

const std::vector<BackendMode> kBackendModes = {BackendMode::kIdle, BackendMode::kTakeoff,
                                                BackendMode::kHold, BackendMode::kLand,
                                                BackendMode::kVelocity};
const std::vector<FailsafeState> kFailsafeStates = {
    FailsafeState::kWaiting, FailsafeState::kTracking, FailsafeState::kHold,
    FailsafeState::kLanding, FailsafeState::kLanded};

// Tests that without a failsafe or an operator the backend's mode is reported.
TEST(StatusModeTest, BackendModeWhenWaitingOrTracking) {
  const std::vector<VehicleMode> expected = {VehicleMode::kIdle, VehicleMode::kArmed,
                                             VehicleMode::kHold, VehicleMode::kLanding,
                                             VehicleMode::kFlying};
  for (FailsafeState f : {FailsafeState::kWaiting, FailsafeState::kTracking}) {
    for (std::size_t i = 0; i < kBackendModes.size(); ++i) {
      ModeInputs in;
      in.failsafe = f;
      in.backend = kBackendModes[i];
      EXPECT_EQ(reported_mode(in).mode, expected[i]) << to_string(f) << " " << i;
      EXPECT_FALSE(reported_mode(in).failsafe_active);
    }
  }
}

// Tests that a failsafe state wins over the backend's mode; landed only once on the ground.
TEST(StatusModeTest, FailsafeStateWinsOverTheBackend) {
  for (BackendMode b : kBackendModes) {
    ModeInputs in;
    in.backend = b;
    in.failsafe_active = true;
    in.failsafe = FailsafeState::kHold;
    EXPECT_EQ(reported_mode(in).mode, VehicleMode::kHold);
    EXPECT_TRUE(reported_mode(in).failsafe_active);
    in.failsafe = FailsafeState::kLanding;
    EXPECT_EQ(reported_mode(in).mode, VehicleMode::kLanding);
    in.failsafe = FailsafeState::kLanded;
    in.landed = false;
    EXPECT_EQ(reported_mode(in).mode, VehicleMode::kLanding);  // still descending
    in.landed = true;
    EXPECT_EQ(reported_mode(in).mode, VehicleMode::kLanded);
  }
}

// Tests that an overriding operator's mode wins over everything but a collision, and clears
// the failsafe flag; a collision is an error in every combination.
TEST(StatusModeTest, OperatorOverridesAndCollisionIsAlwaysAnError) {
  for (BackendMode b : kBackendModes) {
    for (FailsafeState f : kFailsafeStates) {
      for (bool overriding : {false, true}) {
        ModeInputs in;
        in.backend = b;
        in.failsafe = f;
        in.failsafe_active = true;
        in.operator_overriding = overriding;
        in.operator_mode = VehicleMode::kArmed;
        const ReportedMode r = reported_mode(in);
        EXPECT_EQ(r.failsafe_active, !overriding);
        if (overriding) {
          EXPECT_EQ(r.mode, VehicleMode::kArmed);
        }
        in.collided = true;
        EXPECT_EQ(reported_mode(in).mode, VehicleMode::kError);
        EXPECT_EQ(reported_mode(in).failsafe_active, !overriding);
      }
    }
  }
}

}  // namespace
}  // namespace dvpf::vehicle_link
