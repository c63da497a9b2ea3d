// Tests of the goal-directed expert: reaches the goal, never collides, respects step bounds.
#include "dvpf/sim/goal_expert.hpp"

#include <cstdio>

#include <gtest/gtest.h>

#include "dvpf/sim/world_generator.hpp"

namespace dvpf::sim {
namespace {

SimulatorConfig hovering_in(const World& world, std::uint64_t seed, double noise_mps) {
  SimulatorConfig c;
  c.world = world;
  c.seed = seed;
  c.initial_p_W_m = *world.start_m;
  c.start_hovering = true;
  c.control_noise.std_mps = noise_mps;
  return c;
}

// Tests that across random worlds (with and without control noise) every demonstration that
// finds a path reaches the goal without collision, keeping clearance from obstacles.
TEST(GoalExpertTest, ReachesGoalWithoutCollisionInRandomWorlds) {
  int planned = 0;
  double worst_clearance = 1e9;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    const World world = generate_world(WorldGeneratorParams{}, seed);
    Simulator sim(hovering_in(world, seed, seed % 2 ? 0.15 : 0.0));
    GoalExpertParams gp;
    const auto demo = fly_to_goal(sim, gp);
    if (!demo) continue;
    ++planned;
    SCOPED_TRACE("seed " + std::to_string(seed));
    EXPECT_TRUE(demo->completed);
    EXPECT_FALSE(demo->collided);
    EXPECT_GT(demo->min_clearance_m, 0.0);
    worst_clearance = std::min(worst_clearance, demo->min_clearance_m);
    EXPECT_LE(demo->samples.size(), static_cast<std::size_t>(gp.max_steps));
    EXPECT_LT((demo->samples.back().p_W_m - world.goal->center_m).norm(), 0.15);
  }
  std::printf("goal expert: %d/8 worlds planned, worst clearance %.3f m\n", planned,
              worst_clearance);
  EXPECT_GE(planned, 6);
}

// Tests that a goal behind a wall of obstacles is reached around it.
TEST(GoalExpertTest, FliesAroundAnObstacle) {
  World w;
  w.cylinders.push_back(Cylinder{Eigen::Vector2d(0.0, 0.0), 0.5, 0.0, 2.0, Color{}});
  w.start_m = Eigen::Vector3d(-1.8, 0.0, 1.0);
  w.goal = GoalSphere{Eigen::Vector3d(1.8, 0.0, 1.0), 0.1, Color{255, 0, 0}};
  Simulator sim(hovering_in(w, 5, 0.0));
  const auto demo = fly_to_goal(sim, GoalExpertParams{});
  ASSERT_TRUE(demo.has_value());
  EXPECT_TRUE(demo->completed);
  EXPECT_FALSE(demo->collided);
  EXPECT_GT(demo->min_clearance_m, 0.1);
}

// Tests that a goal enclosed by obstacles yields no demonstration.
TEST(GoalExpertTest, UnreachableGoalGivesNullopt) {
  World w;
  w.cuboids.push_back(Cuboid{Eigen::Vector3d(1.5, 0.0, 1.0), Eigen::Vector3d(1.0, 2.5, 1.0), {}});
  w.start_m = Eigen::Vector3d(-1.8, 0.0, 1.0);
  w.goal = GoalSphere{Eigen::Vector3d(2.2, 0.0, 1.0), 0.1, Color{255, 0, 0}};
  Simulator sim(hovering_in(w, 5, 0.0));
  EXPECT_FALSE(fly_to_goal(sim, GoalExpertParams{}).has_value());
}

}  // namespace
}  // namespace dvpf::sim
