// The operator gate: every command in every mode where it is accepted or refused, the set
// points it asks for, the take-off closed loop on a first-order vehicle, the latched landing
// and emergency stop, and bad parameters named.
#include "dvpf/vehicle_link/operator_gate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace dvpf::vehicle_link {
namespace {

using Cmd = msg::OperatorCommand;

std::uint8_t c(Cmd x) { return static_cast<std::uint8_t>(x); }

OperatorView air(double z = 1.0) { return {false, true, z}; }
OperatorView ground() { return {true, true, 0.0}; }

// Tests that in kAuto the watchdog decides (no operator set point), and that hold, resume
// and land work in the air as the header says.
TEST(OperatorGateTest, HoldResumeAndLandInTheAir) {
  OperatorGate g({});
  EXPECT_EQ(g.mode(), OperatorMode::kAuto);
  EXPECT_FALSE(g.setpoint(air()).has_value());
  EXPECT_TRUE(g.request(c(Cmd::kResume), 0, air()).accepted);  // no-op, accepted
  EXPECT_FALSE(g.take_resumed());

  auto d = g.request(c(Cmd::kHold), 0, air());
  EXPECT_TRUE(d.accepted) << d.message;
  EXPECT_EQ(g.mode(), OperatorMode::kHold);
  EXPECT_TRUE(g.overriding());
  EXPECT_EQ(g.setpoint(air())->kind, Setpoint::Kind::kHold);
  EXPECT_EQ(g.vehicle_mode(), msg::VehicleMode::kHold);

  d = g.request(c(Cmd::kResume), 0, air());
  EXPECT_TRUE(d.accepted) << d.message;
  EXPECT_EQ(g.mode(), OperatorMode::kAuto);
  EXPECT_TRUE(g.take_resumed());
  EXPECT_FALSE(g.take_resumed());  // once
  EXPECT_FALSE(g.setpoint(air()).has_value());

  d = g.request(c(Cmd::kLand), 0, air());
  EXPECT_TRUE(d.accepted) << d.message;
  EXPECT_EQ(g.setpoint(air(0.5))->kind, Setpoint::Kind::kLand);
  // Latched: neither hold nor resume leaves a landing.
  d = g.request(c(Cmd::kHold), 0, air(0.4));
  EXPECT_FALSE(d.accepted);
  EXPECT_NE(d.message.find("latched"), std::string::npos) << d.message;
  EXPECT_FALSE(g.request(c(Cmd::kResume), 0, air(0.4)).accepted);
  EXPECT_EQ(g.mode(), OperatorMode::kLand);
  // Touchdown: motors off, disarmed.
  EXPECT_EQ(g.setpoint(ground())->kind, Setpoint::Kind::kMotorsOff);
  EXPECT_EQ(g.mode(), OperatorMode::kDisarmed);
  EXPECT_EQ(g.vehicle_mode(), msg::VehicleMode::kIdle);
}

// Tests the operator's side of the re-launch rule: after a failsafe landing (the watchdog
// waits for the operator) a resume from the ground is refused with the way out; a take-off
// from there is accepted, and the resume after it hands control back to the planner.
TEST(OperatorGateTest, AfterAFailsafeLandingResumeNeedsATakeOffFirst) {
  OperatorGate g({});
  OperatorView landed = ground();
  landed.failsafe_landed = true;
  const auto d = g.request(c(Cmd::kResume), 0, landed);
  EXPECT_FALSE(d.accepted);
  EXPECT_NE(d.message.find("take off first, then resume"), std::string::npos) << d.message;
  EXPECT_EQ(g.mode(), OperatorMode::kAuto);
  EXPECT_FALSE(g.take_resumed());
  ASSERT_TRUE(g.request(c(Cmd::kTakeOff), 1.0, landed).accepted);
  for (int i = 0; i < 10000 && g.mode() == OperatorMode::kTakeOff; ++i) g.setpoint(air(1.0));
  ASSERT_EQ(g.mode(), OperatorMode::kHold);
  OperatorView held = air(1.0);
  held.failsafe_landed = true;  // the watchdog still waits until the resume restarts it
  ASSERT_TRUE(g.request(c(Cmd::kResume), 0, held).accepted);
  EXPECT_TRUE(g.take_resumed());
  EXPECT_EQ(g.mode(), OperatorMode::kAuto);
}

// Tests the ground sequence disarmed -> arm -> take off -> hold -> resume, with the refusals a
// confused operator meets on the way (every refusal changes nothing and says why).
TEST(OperatorGateTest, ArmTakeOffAndTheRefusalsOnTheGround) {
  OperatorGate g({});
  ASSERT_TRUE(g.request(c(Cmd::kDisarm), 0, ground()).accepted);
  EXPECT_EQ(g.setpoint(ground())->kind, Setpoint::Kind::kMotorsOff);
  const auto refused = [&](Cmd cmd, double h, const OperatorView& v, const char* why) {
    const OperatorMode before = g.mode();
    const auto d = g.request(c(cmd), h, v);
    EXPECT_FALSE(d.accepted) << to_string(cmd);
    EXPECT_NE(d.message.find(why), std::string::npos) << to_string(cmd) << ": " << d.message;
    EXPECT_EQ(g.mode(), before);
  };
  refused(Cmd::kTakeOff, 1.0, ground(), "arm first");
  refused(Cmd::kHold, 0, ground(), "on the ground");
  refused(Cmd::kLand, 0, ground(), "on the ground");
  refused(Cmd::kResume, 0, ground(), "resume only");
  ASSERT_TRUE(g.request(c(Cmd::kArm), 0, ground()).accepted);
  EXPECT_EQ(g.mode(), OperatorMode::kArmed);
  const auto idle = g.setpoint(ground());
  EXPECT_EQ(idle->kind, Setpoint::Kind::kVelocity);
  EXPECT_EQ(idle->velocity, Command{});
  EXPECT_TRUE(g.request(c(Cmd::kArm), 0, ground()).accepted);  // already armed: no-op
  EXPECT_EQ(g.mode(), OperatorMode::kArmed);
  refused(Cmd::kTakeOff, 0.0, ground(), "must be in (0, 2]");
  refused(Cmd::kTakeOff, 2.5, ground(), "must be in (0, 2]");
  refused(Cmd::kTakeOff, std::nan(""), ground(), "must be in (0, 2]");
  refused(Cmd::kTakeOff, 1.0, OperatorView{true, false, 0.0}, "no position");
  refused(Cmd::kDisarm, 0, air(), "airborne");
  const auto d = g.request(c(Cmd::kTakeOff), 1.2, ground());
  ASSERT_TRUE(d.accepted) << d.message;
  EXPECT_EQ(g.mode(), OperatorMode::kTakeOff);
  EXPECT_DOUBLE_EQ(g.takeoff_height_m(), 1.2);
  refused(Cmd::kTakeOff, 1.0, air(0.3), "airborne");
  refused(Cmd::kResume, 0, air(0.3), "resume only");
  // A first-order vehicle following the gate's velocity reaches the height and holds there.
  double z = 0.0;
  int steps = 0;
  double max_vz = 0.0;
  for (; steps < 2000 && g.mode() == OperatorMode::kTakeOff; ++steps) {
    const auto sp = g.setpoint({z < 0.02, true, z});
    ASSERT_TRUE(sp.has_value());
    if (sp->kind != Setpoint::Kind::kVelocity) break;
    EXPECT_EQ(sp->velocity.vx_mps, 0.0);
    EXPECT_EQ(sp->velocity.vy_mps, 0.0);
    max_vz = std::max(max_vz, sp->velocity.vz_mps);
    z += sp->velocity.vz_mps * 0.01;
  }
  EXPECT_EQ(g.mode(), OperatorMode::kHold) << "after " << steps << " steps at z " << z;
  EXPECT_NEAR(z, 1.2, 0.05);
  EXPECT_LE(max_vz, 0.5 + 1e-12);  // the take-off speed
  EXPECT_GT(steps, 200);           // 1.2 m at <= 0.5 m/s takes >= 2.4 s
  EXPECT_EQ(g.setpoint(air(z))->kind, Setpoint::Kind::kHold);
  ASSERT_TRUE(g.request(c(Cmd::kResume), 0, air(z)).accepted);
  EXPECT_TRUE(g.take_resumed());
  EXPECT_EQ(g.mode(), OperatorMode::kAuto);
}

// Tests that an emergency stop is accepted in every mode, turns the motors off wherever the
// vehicle is, and is latched: nothing but a disarm on the ground clears it.
TEST(OperatorGateTest, EmergencyStopIsAlwaysAcceptedAndLatched) {
  for (const Cmd before : {Cmd::kHold, Cmd::kLand, Cmd::kResume}) {
    OperatorGate g({});
    (void)g.request(c(before), 0, air());
    const auto d = g.request(c(Cmd::kEmergencyStop), 0, air(1.5));
    ASSERT_TRUE(d.accepted);
    EXPECT_NE(d.message.find("EMERGENCY STOP"), std::string::npos);
    EXPECT_EQ(g.mode(), OperatorMode::kEmergencyStop);
    EXPECT_EQ(g.setpoint(air(1.5))->kind, Setpoint::Kind::kMotorsOff);
    EXPECT_EQ(g.vehicle_mode(), msg::VehicleMode::kError);
    for (const Cmd cmd : {Cmd::kHold, Cmd::kLand, Cmd::kResume, Cmd::kDisarm, Cmd::kArm}) {
      EXPECT_FALSE(g.request(c(cmd), 0, air(0.8)).accepted) << to_string(cmd);
    }
    EXPECT_FALSE(g.request(c(Cmd::kArm), 0, ground()).accepted);  // disarm first
    EXPECT_FALSE(g.request(c(Cmd::kTakeOff), 1.0, ground()).accepted);
    EXPECT_EQ(g.mode(), OperatorMode::kEmergencyStop);
    EXPECT_TRUE(g.request(c(Cmd::kDisarm), 0, ground()).accepted);
    EXPECT_EQ(g.mode(), OperatorMode::kDisarmed);
    EXPECT_EQ(g.emergency_stops(), 1U);
  }
}

// Tests that an unknown command is refused and counted, and that every bad parameter is named.
TEST(OperatorGateTest, UnknownCommandsAndBadParameters) {
  OperatorGate g({});
  const auto d = g.request(7, 0, air());
  EXPECT_FALSE(d.accepted);
  EXPECT_NE(d.message.find("unknown command 7"), std::string::npos);
  EXPECT_EQ(g.refused(), 1U);
  EXPECT_EQ(g.mode(), OperatorMode::kAuto);
  const auto bad = [](auto mutate, const char* field) {
    OperatorParams p;
    mutate(p);
    try {
      OperatorGate gate(p);
      ADD_FAILURE() << field << ": no error";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  bad([](OperatorParams& p) { p.max_height_m = 0.0; }, "max_height_m");
  bad([](OperatorParams& p) { p.takeoff_speed_mps = std::nan(""); }, "takeoff_speed_mps");
  bad([](OperatorParams& p) { p.takeoff_gain_1ps = -1.0; }, "takeoff_gain_1ps");
  bad([](OperatorParams& p) { p.takeoff_tolerance_m = 0.0; }, "takeoff_tolerance_m");
  bad([](OperatorParams& p) { p.max_request_age_s = 0.0; }, "max_request_age_s");
}

}  // namespace
}  // namespace dvpf::vehicle_link
