// Tests of world geometry: distances, collisions, ray casts.
#include "dvpf/sim/world.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {
namespace {

World two_obstacles() {
  World w;
  w.cylinders.push_back(Cylinder{Eigen::Vector2d(0.0, 0.0), 0.5, 0.0, 1.0, Color{}});
  w.cuboids.push_back(
      Cuboid{Eigen::Vector3d(1.5, 1.5, 0.5), Eigen::Vector3d(0.2, 0.3, 0.5), Color{}});
  return w;
}

// Tests signed distances to a cylinder and a cuboid (outside, above, inside).
TEST(WorldTest, SignedDistances) {
  const World w = two_obstacles();
  EXPECT_NEAR(w.obstacle_distance_m({1.0, 0.0, 0.5}), 0.5, 1e-12);
  EXPECT_NEAR(w.obstacle_distance_m({0.0, 0.0, 1.5}), 0.5, 1e-12);
  EXPECT_NEAR(w.obstacle_distance_m({0.0, 0.0, 0.5}), -0.5, 1e-12);
  EXPECT_NEAR(w.obstacle_distance_m({1.5, 2.0, 0.5}), 0.2, 1e-12);
  EXPECT_TRUE(std::isinf(World{}.obstacle_distance_m({0, 0, 1})));
}

// Tests collision checks with obstacles, walls and ceiling, but not the floor.
TEST(WorldTest, CollisionChecks) {
  const World w = two_obstacles();
  EXPECT_TRUE(w.in_collision({0.6, 0.0, 0.5}, 0.15));
  EXPECT_FALSE(w.in_collision({0.7, 0.0, 0.5}, 0.15));
  EXPECT_TRUE(w.in_collision({2.4, -1.0, 1.0}, 0.15)) << "wall";
  EXPECT_TRUE(w.in_collision({-1.0, -1.0, 1.9}, 0.15)) << "ceiling";
  EXPECT_FALSE(w.in_collision({-1.0, -1.0, 0.0}, 0.15)) << "on the floor";
  EXPECT_FALSE(w.segment_free({-1.0, 0.0, 0.5}, {1.0, 0.0, 0.5}, 0.15));
  EXPECT_TRUE(w.segment_free({-1.0, 0.0, 1.5}, {1.0, 0.0, 1.5}, 0.15));
}

// Tests ray casts against the floor, a cylinder side and cap, and the goal.
TEST(WorldTest, RaycastHitsNearestSurface) {
  World w = two_obstacles();
  w.goal = GoalSphere{Eigen::Vector3d(-1.0, 0.0, 1.0), 0.1, Color{255, 0, 0}};
  auto side = w.raycast({-2.0, 0.0, 0.5}, {1.0, 0.0, 0.0}, 10.0);
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->t_m, 1.5, 1e-9);
  auto cap = w.raycast({0.0, 0.0, 3.0}, {0.0, 0.0, -1.0}, 10.0);
  ASSERT_TRUE(cap);
  EXPECT_NEAR(cap->t_m, 2.0, 1e-9);
  EXPECT_NEAR(cap->normal_W.z(), 1.0, 1e-12);
  auto floor = w.raycast({-2.0, -2.0, 1.0}, {0.0, 0.0, -1.0}, 10.0);
  ASSERT_TRUE(floor);
  EXPECT_NEAR(floor->t_m, 1.0, 1e-9);
  auto goal = w.raycast({-2.0, 0.0, 1.0}, {1.0, 0.0, 0.0}, 10.0);
  ASSERT_TRUE(goal);
  EXPECT_EQ(goal->color, (Color{255, 0, 0}));
  EXPECT_NEAR(goal->t_m, 0.9, 1e-9);
  EXPECT_FALSE(w.raycast({-2.0, 0.0, 1.5}, {0.0, 0.0, 1.0}, 10.0));
}

// Tests that validation names the bad element.
TEST(WorldTest, ValidateNamesElement) {
  World w = two_obstacles();
  w.cylinders.push_back(Cylinder{Eigen::Vector2d(0.0, 0.0), -0.5, 0.0, 1.0, Color{}});
  try {
    w.validate();
    FAIL();
  } catch (const SimError& e) {
    EXPECT_NE(std::string(e.what()).find("cylinders[1].radius_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dvpf::sim
