// Tests of the Simulator: hover, velocity steps, modes, determinism and bad inputs.
#include "dvpf/sim/simulator.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"

namespace dvpf::sim {
namespace {

constexpr std::int64_t k10ms = 10'000'000;

class SimulatorTest : public ::testing::Test {
 protected:
  static SimulatorConfig hovering_at(const Eigen::Vector3d& p) {
    SimulatorConfig c;
    c.initial_p_W_m = p;
    c.start_hovering = true;
    c.seed = 7;
    return c;
  }
};

// Tests that after a takeoff an undisturbed hover stays within 5 cm of its hold point for 10 s.
TEST_F(SimulatorTest, HoverHoldsWithinFiveCentimetresForTenSeconds) {
  SimulatorConfig c;
  c.initial_p_W_m = Eigen::Vector3d(0.3, -0.2, 0.0);
  c.initial_yaw_rad = 0.7;
  Simulator sim(c);
  sim.set_mode(FlightMode::kTakeoff);
  for (int k = 0; k < 1000 && sim.status().mode != FlightMode::kHold; ++k) sim.step(k10ms);
  ASSERT_EQ(sim.status().mode, FlightMode::kHold);
  const Eigen::Vector3d p0(0.3, -0.2, c.controller.takeoff_altitude_m);
  double max_err = 0.0;
  for (int k = 0; k < 1000; ++k) {
    sim.step(k10ms);
    max_err = std::max(max_err, (sim.true_state().p_W_m - p0).norm());
  }
  std::printf("hover after takeoff: max error from hold point over 10 s: %.4f m\n", max_err);
  EXPECT_LT(max_err, 0.05);
  EXPECT_EQ(sim.status().mode, FlightMode::kHold);
  EXPECT_FALSE(sim.status().collided);
}

// Tests that a 1 m/s velocity step in x is tracked: overshoot below 15 % and settling
// (within 5 % of the command) in under 1.5 s. Measured: see the printed line.
TEST_F(SimulatorTest, VelocityStepHasBoundedOvershootAndSettles) {
  Simulator sim(hovering_at(Eigen::Vector3d(-2.0, 0.0, 1.0)));
  sim.set_mode(FlightMode::kVelocity);
  const double v_cmd = 1.0;
  double vmax = 0.0, settle_s = -1.0, max_z_err = 0.0;
  for (int k = 0; k < 300; ++k) {  // 3 s at 100 Hz
    sim.set_velocity_command(VelocityCommand{Eigen::Vector3d(v_cmd, 0.0, 0.0), 0.0});
    sim.step(k10ms);
    const double vx = sim.true_state().v_W_mps.x();
    vmax = std::max(vmax, vx);
    const double t = to_seconds(sim.time_ns());
    if (std::abs(vx - v_cmd) > 0.05 * v_cmd)
      settle_s = -1.0;
    else if (settle_s < 0.0)
      settle_s = t;
    max_z_err = std::max(max_z_err, std::abs(sim.true_state().p_W_m.z() - 1.0));
  }
  const double overshoot = (vmax - v_cmd) / v_cmd;
  std::printf("velocity step 1 m/s: overshoot %.1f %%, settling (5 %%) %.2f s, z dev %.3f m\n",
              100.0 * overshoot, settle_s, max_z_err);
  EXPECT_LT(overshoot, 0.15);
  EXPECT_GT(settle_s, 0.0);
  EXPECT_LT(settle_s, 1.5);
  EXPECT_LT(max_z_err, 0.1);
}

// Tests the takeoff -> hold -> land -> idle sequence and the status flags.
TEST_F(SimulatorTest, TakesOffHoldsAndLands) {
  SimulatorConfig c;
  c.initial_p_W_m = Eigen::Vector3d(1.0, 1.0, 0.0);
  Simulator sim(c);
  EXPECT_TRUE(sim.status().landed);
  EXPECT_FALSE(sim.status().armed);
  sim.step(to_nanos(1.0));
  EXPECT_NEAR(sim.true_state().p_W_m.z(), 0.0, 1e-9) << "rests on the floor while idle";
  sim.set_mode(FlightMode::kTakeoff);
  EXPECT_TRUE(sim.status().armed);
  for (int k = 0; k < 600 && sim.status().mode != FlightMode::kHold; ++k) sim.step(k10ms);
  EXPECT_EQ(sim.status().mode, FlightMode::kHold);
  sim.step(to_nanos(2.0));
  EXPECT_NEAR(sim.true_state().p_W_m.z(), c.controller.takeoff_altitude_m, 0.05);
  EXPECT_FALSE(sim.status().landed);
  sim.set_mode(FlightMode::kLand);
  for (int k = 0; k < 1000 && sim.status().armed; ++k) sim.step(k10ms);
  EXPECT_EQ(sim.status().mode, FlightMode::kIdle);
  EXPECT_TRUE(sim.status().landed);
  EXPECT_NEAR(sim.true_state().p_W_m.x(), 1.0, 0.05);
  EXPECT_FALSE(sim.status().collided);
}

// Tests that velocity mode on the floor stays down until a climb is commanded.
TEST_F(SimulatorTest, VelocityModeOnFloorWaitsForClimbCommand) {
  Simulator sim(SimulatorConfig{});
  sim.set_mode(FlightMode::kVelocity);
  sim.set_velocity_command(VelocityCommand{Eigen::Vector3d(0.5, 0.0, 0.0), 0.0});
  sim.step(to_nanos(0.3));
  EXPECT_TRUE(sim.status().landed);
  for (int k = 0; k < 100; ++k) {
    sim.set_velocity_command(VelocityCommand{Eigen::Vector3d(0.0, 0.0, 0.5), 0.0});
    sim.step(k10ms);
  }
  EXPECT_FALSE(sim.status().landed);
  EXPECT_GT(sim.true_state().p_W_m.z(), 0.2);
}

// Tests that a stale velocity command makes the vehicle hold position.
TEST_F(SimulatorTest, CommandTimeoutSwitchesToHold) {
  Simulator sim(hovering_at(Eigen::Vector3d(0, 0, 1)));
  sim.set_mode(FlightMode::kVelocity);
  sim.set_velocity_command(VelocityCommand{Eigen::Vector3d(0.5, 0.0, 0.0), 0.0});
  sim.step(to_nanos(1.0));
  EXPECT_EQ(sim.status().mode, FlightMode::kHold);
}

// Tests that NaN and Inf commands are rejected with a message naming the component, and that
// the previous command stays in force.
TEST_F(SimulatorTest, RejectsNonFiniteCommands) {
  Simulator sim(hovering_at(Eigen::Vector3d(0, 0, 1)));
  sim.set_mode(FlightMode::kVelocity);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    VelocityCommand cmd;
    const char* field;
  };
  const Case cases[] = {{{Eigen::Vector3d(nan, 0, 0), 0.0}, "vx_W_mps"},
                        {{Eigen::Vector3d(0, inf, 0), 0.0}, "vy_W_mps"},
                        {{Eigen::Vector3d(0, 0, -inf), 0.0}, "vz_W_mps"},
                        {{Eigen::Vector3d(0, 0, 0), nan}, "yaw_rate_radps"}};
  for (const auto& c : cases) {
    try {
      sim.set_velocity_command(c.cmd);
      ADD_FAILURE() << "no throw for " << c.field;
    } catch (const SimError& e) {
      EXPECT_NE(std::string(e.what()).find(c.field), std::string::npos) << e.what();
    }
  }
  PositionReference ref;
  ref.yaw_rad = nan;
  EXPECT_THROW(sim.set_position_reference(ref), SimError);
  EXPECT_THROW(sim.step(0), SimError);
  EXPECT_THROW(sim.step(-5), SimError);
  sim.step(to_nanos(0.2));
  EXPECT_TRUE(sim.true_state().p_W_m.allFinite());
}

// Tests that invalid configurations are rejected.
TEST_F(SimulatorTest, RejectsInvalidConfig) {
  SimulatorConfig c;
  c.physics_step_ns = 5'000'000;  // 200 Hz is below the 500 Hz minimum
  EXPECT_THROW(Simulator{c}, SimError);
  c = SimulatorConfig{};
  c.vehicle.mass_kg = -1.0;
  EXPECT_THROW(Simulator{c}, SimError);
  c = SimulatorConfig{};
  c.initial_p_W_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Simulator{c}, SimError);
}

// Tests that a position reference is tracked.
TEST_F(SimulatorTest, TracksPositionReference) {
  Simulator sim(hovering_at(Eigen::Vector3d(0, 0, 1)));
  PositionReference ref;
  ref.p_W_m = Eigen::Vector3d(1.0, -0.5, 1.5);
  ref.yaw_rad = 1.0;
  sim.set_position_reference(ref);
  sim.set_mode(FlightMode::kPositionReference);
  sim.step(to_nanos(6.0));
  EXPECT_LT((sim.true_state().p_W_m - ref.p_W_m).norm(), 0.03);
  EXPECT_NEAR(sim.true_state().yaw_rad(), 1.0, 0.03);
}

// Tests that the same seed and inputs give bit-identical trajectories and that mocap delivers
// samples at 100 Hz.
TEST_F(SimulatorTest, IsDeterministicAndDeliversMocapAt100Hz) {
  auto run = [](std::uint64_t seed) {
    SimulatorConfig c;
    c.seed = seed;
    c.start_hovering = true;
    c.initial_p_W_m = Eigen::Vector3d(0, 0, 1);
    c.control_noise.std_mps = 0.2;
    Simulator sim(c);
    sim.set_mode(FlightMode::kVelocity);
    std::size_t n = 0;
    for (int k = 0; k < 200; ++k) {
      sim.set_velocity_command(VelocityCommand{Eigen::Vector3d(0.3, 0.1, 0.0), 0.2});
      sim.step(k10ms);
      n += sim.take_mocap_samples().size();
    }
    return std::make_pair(sim.true_state().p_W_m, n);
  };
  const auto a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a.first, b.first);
  EXPECT_NE(a.first, c.first);
  EXPECT_GE(a.second, 190u);
  EXPECT_LE(a.second, 201u);  // t = 0 sample included
}

}  // namespace
}  // namespace dvpf::sim
