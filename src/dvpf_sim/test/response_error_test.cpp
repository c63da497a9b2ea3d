// Tests of the command-path error model and the frozen disturbance conditions.
#include "dvpf/sim/response_error.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"
#include "dvpf/sim/simulator.hpp"

namespace dvpf::sim {
namespace {

// Tests that gains act per sign and axis, the push adds, and the identity changes nothing.
TEST(ResponseErrorTest, GainsPerSignAndPush) {
  ResponseError id(ResponseErrorParams{});
  EXPECT_TRUE(ResponseErrorParams{}.is_identity());
  EXPECT_EQ(id.apply(Eigen::Vector3d(0.3, -0.7, 1.1), 0.001), Eigen::Vector3d(0.3, -0.7, 1.1));
  ResponseErrorParams p;
  p.gain_positive = {0.5, 1.0, 1.2};
  p.gain_negative = {1.0, 0.6, 1.0};
  p.push_W_mps = {0.1, 0.0, -0.05};
  ResponseError e(p);
  EXPECT_FALSE(p.is_identity());
  const Eigen::Vector3d v = e.apply(Eigen::Vector3d(1.0, -1.0, 0.5), 0.001);
  EXPECT_NEAR(v.x(), 0.6, 1e-12);
  EXPECT_NEAR(v.y(), -0.6, 1e-12);
  EXPECT_NEAR(v.z(), 0.55, 1e-12);
  const Eigen::Vector3d w = e.apply(Eigen::Vector3d(-1.0, 1.0, 0.0), 0.001);
  EXPECT_NEAR(w.x(), -0.9, 1e-12);
  EXPECT_NEAR(w.y(), 1.0, 1e-12);
}

// Tests that the lag is a first-order low pass: 63 % of a step after one time constant.
TEST(ResponseErrorTest, LagIsFirstOrder) {
  ResponseErrorParams p;
  p.lag_time_constant_s = 0.4;
  ResponseError e(p);
  EXPECT_EQ(e.apply(Eigen::Vector3d::Zero(), 0.001), Eigen::Vector3d::Zero());
  Eigen::Vector3d v;
  for (int k = 0; k < 400; ++k) v = e.apply(Eigen::Vector3d(1.0, 0.0, 0.0), 0.001);
  EXPECT_NEAR(v.x(), 1.0 - std::exp(-1.0), 1e-3);
  e.reset();
  EXPECT_EQ(e.apply(Eigen::Vector3d(1.0, 0.0, 0.0), 0.001), Eigen::Vector3d(1.0, 0.0, 0.0));
}

// Tests that invalid parameters are rejected with the field named.
TEST(ResponseErrorTest, RejectsBadParameters) {
  const auto message = [](const ResponseErrorParams& p) {
    try {
      p.validate();
    } catch (const SimError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  ResponseErrorParams p;
  p.gain_negative.y() = 0.0;
  EXPECT_NE(message(p).find("gain_negative[y]"), std::string::npos) << message(p);
  p = {};
  p.push_W_mps.x() = std::nan("");
  EXPECT_NE(message(p).find("push_W_mps[x]"), std::string::npos) << message(p);
  p = {};
  p.lag_time_constant_s = -1.0;
  EXPECT_NE(message(p).find("lag_time_constant_s"), std::string::npos) << message(p);
}

// Tests that every named condition exists, validates, and that unknown names are refused.
TEST(ResponseErrorTest, ConditionsAreFrozenAndNamed) {
  for (const std::string& name : disturbance_condition_names()) {
    const auto c = disturbance_condition(name);
    ASSERT_TRUE(c) << name;
    EXPECT_EQ(c->name, name);
    EXPECT_FALSE(c->description.empty());
    EXPECT_NO_THROW(c->response.validate());
    EXPECT_NO_THROW(c->noise.validate());
    // Learnable conditions change the mean response; the others do not.
    const bool changes_mean = !c->response.is_identity() && c->response.lag_time_constant_s == 0.0;
    EXPECT_EQ(c->learnable, changes_mean) << name;
  }
  EXPECT_FALSE(disturbance_condition("bogus"));
  EXPECT_TRUE(disturbance_condition("clean")->response.is_identity());
  EXPECT_GT(disturbance_condition("noise")->noise.std_mps, 0.0);
}

// The steady executed x velocity under a held command of 1 m/s along +x.
double steady_vx(const ResponseErrorParams& response) {
  SimulatorConfig sc;
  sc.response_error = response;
  sc.initial_p_W_m = Eigen::Vector3d(-1.5, 0.0, 1.0);
  sc.start_hovering = true;
  Simulator sim(sc);
  sim.set_mode(FlightMode::kVelocity);
  VelocityCommand cmd;
  cmd.v_W_mps = Eigen::Vector3d(1.0, 0.0, 0.0);
  double sum = 0.0;
  int n = 0;
  for (int k = 0; k < 300; ++k) {  // 3 s at 100 Hz; average the last second
    sim.set_velocity_command(cmd);
    sim.step(to_nanos(0.01));
    if (k >= 200) {
      sum += sim.true_state().v_W_mps.x();
      ++n;
    }
  }
  return sum / n;
}

// Tests the closed loop: the simulated vehicle executes the erroneous response, not the
// command, and without error it executes the command.
TEST(ResponseErrorTest, SimulatorExecutesTheResponse) {
  EXPECT_NEAR(steady_vx(ResponseErrorParams{}), 1.0, 0.05);
  EXPECT_NEAR(steady_vx(disturbance_condition("gain")->response), 0.7, 0.05);
  EXPECT_NEAR(steady_vx(disturbance_condition("push")->response), 1.25, 0.05);
}

}  // namespace
}  // namespace dvpf::sim
