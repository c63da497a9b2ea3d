// Tests of the cascaded flight controller in closed loop with the model.
#include "dvpf/sim/flight_controller.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"

namespace dvpf::sim {
namespace {

struct Loop {
  QuadrotorParams vehicle;
  ControllerParams params;
  QuadrotorModel model{vehicle};
  FlightController ctl{vehicle, params};
  RigidBodyState state = model.hovering_state(Eigen::Vector3d(0, 0, 1), 0.0);
  double max_tilt_rad = 0.0;
  void run(double seconds) {
    for (int k = 0; k < static_cast<int>(seconds * 1000.0); ++k) {
      const MotorCommand cmd = ctl.update(state, 0.001, Eigen::Vector3d::Zero(), 0.0);
      model.step(state, cmd, Eigen::Vector3d::Zero(), 0.001);
      const Eigen::Vector3d up = state.q_WB * Eigen::Vector3d::UnitZ();
      max_tilt_rad = std::max(max_tilt_rad, std::acos(std::clamp(up.z(), -1.0, 1.0)));
    }
  }
};

// Tests that an aggressive command respects the speed limit and the tilt limit (the set point is
// limited; the attitude loop may overshoot it transiently by less than 0.15 rad).
TEST(FlightControllerTest, RespectsTiltAndSpeedLimits) {
  Loop loop;
  loop.ctl.set_mode(FlightMode::kVelocity, loop.state);
  loop.ctl.set_velocity_command(VelocityCommand{Eigen::Vector3d(10.0, 0.0, 0.0), 0.0});
  loop.run(3.0);
  EXPECT_LE(loop.max_tilt_rad, loop.params.max_tilt_rad + 0.15);
  EXPECT_LE(loop.state.v_W_mps.head<2>().norm(), loop.params.max_speed_xy_mps + 0.1);
  EXPECT_GT(loop.state.v_W_mps.x(), 0.9 * loop.params.max_speed_xy_mps);
}

// Tests that a yaw-rate command turns the vehicle at that rate.
TEST(FlightControllerTest, TracksYawRate) {
  Loop loop;
  loop.ctl.set_mode(FlightMode::kVelocity, loop.state);
  loop.ctl.set_velocity_command(VelocityCommand{Eigen::Vector3d::Zero(), 0.5});
  loop.run(1.0);
  const double y0 = loop.state.yaw_rad();
  loop.run(1.0);
  EXPECT_NEAR(wrap_angle(loop.state.yaw_rad() - y0), 0.5, 0.03);
  EXPECT_NEAR(loop.state.p_W_m.z(), 1.0, 0.05);
}

// Tests that a vertical velocity step is tracked (climb at 0.5 m/s within 5 %).
TEST(FlightControllerTest, TracksClimbRate) {
  Loop loop;
  loop.ctl.set_mode(FlightMode::kVelocity, loop.state);
  loop.ctl.set_velocity_command(VelocityCommand{Eigen::Vector3d(0.0, 0.0, 0.5), 0.0});
  loop.run(1.5);
  EXPECT_NEAR(loop.state.v_W_mps.z(), 0.5, 0.025);
}

// Tests the mode names and that the idle mode stops the motors.
TEST(FlightControllerTest, IdleStopsMotorsAndModesHaveNames) {
  Loop loop;
  loop.ctl.set_mode(FlightMode::kIdle, loop.state);
  EXPECT_FALSE(loop.ctl.armed());
  EXPECT_EQ(loop.ctl.update(loop.state, 0.001, Eigen::Vector3d::Zero(), 0.0), MotorCommand::Zero());
  EXPECT_EQ(to_string(FlightMode::kPositionReference), "position_reference");
  EXPECT_EQ(to_string(FlightMode::kTakeoff), "takeoff");
}

// Tests that invalid parameters are rejected with the field named.
TEST(FlightControllerTest, RejectsInvalidParams) {
  ControllerParams p;
  p.max_tilt_rad = -0.1;
  try {
    FlightController c(QuadrotorParams{}, p);
    FAIL();
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("max_tilt_rad"), std::string::npos);
  }
  Loop loop;
  EXPECT_THROW(loop.ctl.update(loop.state, 0.0, Eigen::Vector3d::Zero(), 0.0), SimError);
}

}  // namespace
}  // namespace dvpf::sim
