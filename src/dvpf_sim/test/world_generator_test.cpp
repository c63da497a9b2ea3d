// Tests of the random world generator.
#include "dvpf/sim/world_generator.hpp"

#include <gtest/gtest.h>

#include "dvpf/sim/world_io.hpp"

namespace dvpf::sim {
namespace {

// Tests determinism by seed and the clearance and distance guarantees of start and goal.
TEST(WorldGeneratorTest, DeterministicWithClearStartAndGoal) {
  const WorldGeneratorParams p;
  EXPECT_EQ(world_to_yaml(generate_world(p, 5)), world_to_yaml(generate_world(p, 5)));
  EXPECT_NE(world_to_yaml(generate_world(p, 5)), world_to_yaml(generate_world(p, 6)));
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const World w = generate_world(p, seed);
    ASSERT_TRUE(w.start_m && w.goal);
    EXPECT_GE(w.obstacle_distance_m(*w.start_m), p.clearance_m);
    EXPECT_GE(w.obstacle_distance_m(w.goal->center_m), p.clearance_m);
    EXPECT_GE((*w.start_m - w.goal->center_m).head<2>().norm(), p.min_start_goal_distance_m);
    EXPECT_GE(static_cast<int>(w.cylinders.size()), 1);
    EXPECT_EQ(w.goal->color, (Color{255, 0, 0}));
    EXPECT_NO_THROW(w.validate());
  }
}

}  // namespace
}  // namespace dvpf::sim
