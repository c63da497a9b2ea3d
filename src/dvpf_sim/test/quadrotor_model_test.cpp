// Tests of the rigid-body quadrotor model.
#include "dvpf/sim/quadrotor_model.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {
namespace {

constexpr double kDt = 0.001;

// Tests that with motors stopped the vehicle falls at g from altitude and then rests on the floor.
TEST(QuadrotorModelTest, FallsAtGravityThenRestsOnFloor) {
  const QuadrotorParams p;
  const QuadrotorModel m(p);
  RigidBodyState s;
  s.p_W_m = Eigen::Vector3d(0, 0, 2.0);
  for (int k = 0; k < 100; ++k) m.step(s, MotorCommand::Zero(), Eigen::Vector3d::Zero(), kDt);
  // 0.1 s of fall with slight drag: z ~ 2 - g t^2 / 2.
  EXPECT_NEAR(s.p_W_m.z(), 2.0 - 0.5 * p.gravity_mps2 * 0.01, 2e-3);
  for (int k = 0; k < 2000; ++k) m.step(s, MotorCommand::Zero(), Eigen::Vector3d::Zero(), kDt);
  EXPECT_EQ(s.p_W_m.z(), 0.0);
  EXPECT_EQ(s.v_W_mps, Eigen::Vector3d::Zero());
  EXPECT_TRUE(QuadrotorModel::on_floor(s));
}

// Tests that hover speed on all rotors balances gravity (no drift) and more lifts off the floor.
TEST(QuadrotorModelTest, HoverSpeedBalancesWeightAndMoreLiftsOff) {
  const QuadrotorParams p;
  const QuadrotorModel m(p);
  RigidBodyState s = m.hovering_state(Eigen::Vector3d(0, 0, 1), 0.3);
  const MotorCommand hover = MotorCommand::Constant(p.hover_motor_speed_radps());
  for (int k = 0; k < 1000; ++k) m.step(s, hover, Eigen::Vector3d::Zero(), kDt);
  EXPECT_NEAR(s.p_W_m.z(), 1.0, 1e-9);
  EXPECT_NEAR(s.yaw_rad(), 0.3, 1e-9);
  RigidBodyState g = QuadrotorModel::resting_state(Eigen::Vector3d(0, 0, 0), 0.0);
  for (int k = 0; k < 500; ++k) m.step(g, 1.1 * hover, Eigen::Vector3d::Zero(), kDt);
  EXPECT_GT(g.p_W_m.z(), 0.01);
}

// Tests the first-order motor lag: after one time constant 63 % of a step is reached.
TEST(QuadrotorModelTest, MotorLagIsFirstOrder) {
  const QuadrotorParams p;
  const QuadrotorModel m(p);
  RigidBodyState s = m.hovering_state(Eigen::Vector3d(0, 0, 1), 0.0);
  const double w0 = p.hover_motor_speed_radps();
  const MotorCommand cmd = MotorCommand::Constant(w0 + 100.0);
  const int n = static_cast<int>(std::lround(p.motor_time_constant_s / kDt));
  for (int k = 0; k < n; ++k) m.step(s, cmd, Eigen::Vector3d::Zero(), kDt);
  EXPECT_NEAR((s.motor_speed_radps(0) - w0) / 100.0, 1.0 - std::exp(-1.0), 1e-3);
}

// Tests that differential rotor speeds create the expected body torques (roll, pitch, yaw).
TEST(QuadrotorModelTest, MixerAllocatesTorquesConsistently) {
  const QuadrotorParams p;
  const Mixer mixer(p);
  const Eigen::Vector3d tau(0.05, -0.03, 0.01);
  const Eigen::Vector4d f = mixer.rotor_thrusts_N(10.0, tau);
  const Eigen::Vector4d w = mixer.wrench(f);
  EXPECT_NEAR(w(0), 10.0, 1e-9);
  EXPECT_NEAR(w(1), tau.x(), 1e-9);
  EXPECT_NEAR(w(2), tau.y(), 1e-9);
  EXPECT_NEAR(w(3), tau.z(), 1e-9);
  // A yaw request beyond the rotors' range is scaled, roll/pitch kept.
  const Eigen::Vector4d fs = mixer.rotor_thrusts_N(10.0, Eigen::Vector3d(0.05, 0.0, 5.0));
  EXPECT_NEAR(mixer.wrench(fs)(1), 0.05, 1e-9);
  EXPECT_LE(fs.maxCoeff(), mixer.max_rotor_thrust_N() + 1e-12);
}

// Tests that wind pushes a hovering vehicle downwind through drag.
TEST(QuadrotorModelTest, WindDragsVehicle) {
  const QuadrotorParams p;
  const QuadrotorModel m(p);
  RigidBodyState s = m.hovering_state(Eigen::Vector3d(0, 0, 1), 0.0);
  const MotorCommand hover = MotorCommand::Constant(p.hover_motor_speed_radps());
  for (int k = 0; k < 200; ++k) m.step(s, hover, Eigen::Vector3d(3.0, 0, 0), kDt);
  EXPECT_GT(s.v_W_mps.x(), 0.1);
}

// Tests that invalid parameters and steps are rejected, naming the field.
TEST(QuadrotorModelTest, RejectsInvalidInputs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  QuadrotorParams p;
  p.mass_kg = nan;
  try {
    QuadrotorModel m(p);
    FAIL();
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("mass_kg"), std::string::npos);
  }
  p = QuadrotorParams{};
  p.motor_speed_max_radps = 100.0;  // cannot lift the weight
  EXPECT_THROW(QuadrotorModel{p}, SimError);
  const QuadrotorModel m{QuadrotorParams{}};
  RigidBodyState s;
  for (const double dt : {0.0, -1e-3, nan}) {
    EXPECT_THROW(m.step(s, MotorCommand::Zero(), Eigen::Vector3d::Zero(), dt), SimError);
  }
}

}  // namespace
}  // namespace dvpf::sim
