#include "dvpf/core/rollout.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "test_util.hpp"

namespace dvpf::core {
namespace {

constexpr double kTol = 1e-12;

// A policy that always commands the same velocity.
class ConstantPolicy : public VelocityPolicy {
 public:
  explicit ConstantPolicy(const Velocity4& v) : v_(v) {}
  Velocity4 command(const State4& /*observed*/) override { return v_; }

 private:
  Velocity4 v_;
};

class RolloutTest : public ::testing::Test {
 protected:
  // 0..1 m on x, y, z: diagonal sqrt(3) m.
  Lattice lattice_{[] {
    LatticeSpec s;
    s.x = {0.0, 1.0, 11};
    s.y = {0.0, 1.0, 11};
    s.z = {0.0, 1.0, 11};
    s.yaw_bins = 8;
    return s;
  }()};
};

// Tests that the kinematic plant integrates x += v dt and wraps yaw.
TEST_F(RolloutTest, KinematicPlantIntegratesAndWrapsYaw) {
  KinematicPlant plant;
  ConstantPolicy policy(Velocity4(0.1, 0.0, -0.2, 1.0));
  const auto states = rollout(policy, plant, State4(0.0, 0.5, 0.5, kPi - 0.05), 10, 0.1);
  ASSERT_EQ(states.size(), 11u);
  EXPECT_NEAR(states.back()[0], 0.1, kTol);
  EXPECT_NEAR(states.back()[2], 0.3, kTol);
  EXPECT_NEAR(states.back()[3], wrap_angle(kPi - 0.05 + 1.0), 1e-9);
}

// Tests the first-order lag and the bounds (ground) of the kinematic plant.
TEST_F(RolloutTest, KinematicPlantLagAndBounds) {
  KinematicPlant lagged(0.5);
  lagged.reset(State4::Zero());
  lagged.step(State4::Zero(), Velocity4(1.0, 0, 0, 0), 0.1);
  EXPECT_NEAR(lagged.velocity()[0], 1.0 - std::exp(-0.2), kTol);
  KinematicPlant bounded;
  bounded.set_bounds(lattice_);
  ConstantPolicy down(Velocity4(0.0, 0.0, -1.0, 0.0));
  const auto states = rollout(down, bounded, State4(0.5, 0.5, 0.2, 0.0), 5, 0.1);
  EXPECT_NEAR(states.back()[2], 0.0, kTol);
  EXPECT_THROW(KinematicPlant(-1.0), std::invalid_argument);
  EXPECT_THROW(bounded.set_bounds(Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(rollout(down, bounded, State4::Zero(), 3, 0.0), std::invalid_argument);
}

// Tests the deviation to a polyline: points on the path score 0, an offset line scores its
// offset over the diagonal.
TEST_F(RolloutTest, DeviationIsDistanceToPolyline) {
  const std::vector<State4> path{State4(0, 0, 0, 0), State4(1, 0, 0, 0), State4(1, 1, 0, 0)};
  const std::vector<State4> on{State4(0.5, 0, 0, 1), State4(1, 0.3, 0, 2)};
  EXPECT_NEAR(trajectory_deviation(lattice_, on, path), 0.0, kTol);
  const std::vector<State4> off{State4(0.5, 0.1, 0, 0), State4(0.5, 0, 0.3, 0)};
  EXPECT_NEAR(trajectory_deviation(lattice_, off, path), 0.2 / std::sqrt(3.0), kTol);
  EXPECT_NEAR(time_aligned_deviation(lattice_, path, path), 0.0, kTol);
  EXPECT_THROW(trajectory_deviation(lattice_, {}, path), std::invalid_argument);
}

// Tests the max acceleration: zero for constant velocity, |dv| dt / diagonal for a turn.
TEST_F(RolloutTest, MaxAccelerationPerStepSquared) {
  std::vector<State4> straight;
  for (int t = 0; t < 5; ++t) straight.emplace_back(0.1 * t, 0, 0, 0);
  EXPECT_NEAR(max_acceleration(lattice_, straight), 0.0, kTol);
  const std::vector<State4> turn{State4(0, 0, 0, 0), State4(0.1, 0, 0, 0), State4(0.1, 0.1, 0, 0)};
  EXPECT_NEAR(max_acceleration(lattice_, turn), std::sqrt(0.02) / std::sqrt(3.0), kTol);
}

// Tests that evaluate_policy runs seeds per demonstration with paired start states.
TEST_F(RolloutTest, EvaluatePolicyAveragesOverSeeds) {
  Demonstration d;
  d.dt_s = 0.1;
  for (int t = 0; t <= 10; ++t) d.state.emplace_back(0.1 + 0.05 * t, 0.5, 0.5, 0.0);
  for (int t = 0; t < 10; ++t) d.action.push_back(d.executed_velocity(static_cast<std::size_t>(t)));
  const std::vector<Demonstration> demos{d, d};
  ConstantPolicy follow(Velocity4(0.5, 0, 0, 0));
  KinematicPlant plant;
  RolloutOptions o;
  o.seeds = 4;
  o.start_noise_m = 0.0;
  o.start_noise_yaw_rad = 0.0;
  for (auto metric :
       {DeviationMetric::kToPath, DeviationMetric::kSymmetric, DeviationMetric::kTimeAligned}) {
    o.deviation = metric;
    const PolicyMetrics m = evaluate_policy(lattice_, follow, plant, demos, o);
    EXPECT_EQ(m.rollouts, 8u);
    EXPECT_NEAR(m.deviation, 0.0, 1e-9);
    EXPECT_NEAR(m.max_accel, 0.0, 1e-9);
  }
  Table2 t;
  t.dvpf.deviation = 0.044;
  EXPECT_NE(format_table2(t, "real").find("0.0440"), std::string::npos);
  o.seeds = 0;
  EXPECT_THROW(evaluate_policy(lattice_, follow, plant, demos, o), std::invalid_argument);
}

// Tests that a rollout that stalls at the start scores well on the to-path deviation but not on
// coverage (path -> rollout), that the symmetric metric is their mean, and that the observer
// sees every rollout with its demonstration and seed.
TEST_F(RolloutTest, CoverageExposesAStalledRollout) {
  Demonstration d;
  d.dt_s = 0.1;
  for (int t = 0; t <= 10; ++t) d.state.emplace_back(0.1 + 0.08 * t, 0.5, 0.5, 0.0);
  for (int t = 0; t < 10; ++t) d.action.push_back(d.executed_velocity(static_cast<std::size_t>(t)));
  const std::vector<Demonstration> demos{d};
  ConstantPolicy stall(Velocity4::Zero());
  KinematicPlant plant;
  RolloutOptions o;
  o.seeds = 2;
  o.start_noise_m = 0.0;
  o.start_noise_yaw_rad = 0.0;
  std::vector<std::pair<std::size_t, int>> seen;
  const PolicyMetrics m =
      evaluate_policy(lattice_, stall, plant, demos, o,
                      [&](std::size_t demo, int seed, std::span<const State4> states) {
                        EXPECT_EQ(states.size(), d.state.size());
                        seen.emplace_back(demo, seed);
                      });
  EXPECT_NEAR(m.deviation, 0.0, kTol);  // it never left the path's first point
  // The path's points are 0, 0.08, ..., 0.8 m from the start: mean 0.4 m.
  EXPECT_NEAR(m.coverage, 0.4 / std::sqrt(3.0), 1e-9);
  EXPECT_EQ(seen, (std::vector<std::pair<std::size_t, int>>{{0, 0}, {0, 1}}));
  o.deviation = DeviationMetric::kSymmetric;
  const PolicyMetrics sym = evaluate_policy(lattice_, stall, plant, demos, o);
  EXPECT_NEAR(sym.deviation, 0.5 * (m.deviation + m.coverage), 1e-12);
  EXPECT_NEAR(sym.coverage, m.coverage, 1e-12);
}

}  // namespace
}  // namespace dvpf::core
