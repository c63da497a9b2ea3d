// Tests of the inflated occupancy grid.
#include "dvpf/sim/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {
namespace {

// Tests sizes, inflation around a cylinder and the walls, and index round trips.
TEST(OccupancyGridTest, InflatesObstaclesAndWalls) {
  World w;
  w.cylinders.push_back(Cylinder{Eigen::Vector2d(0.0, 0.0), 0.3, 0.0, 2.0, Color{}});
  const OccupancyGrid g(w, 0.1, 0.2);
  EXPECT_EQ(g.size()[0], 50);
  EXPECT_EQ(g.size()[2], 20);
  EXPECT_TRUE(g.occupied(g.index_of({0.45, 0.0, 1.0})));
  EXPECT_FALSE(g.occupied(g.index_of({0.65, 0.0, 1.0})));
  EXPECT_TRUE(g.occupied(g.index_of({2.45, 1.0, 1.0})));
  EXPECT_TRUE(g.occupied({-1, 0, 0})) << "out of bounds";
  const auto i = g.index_of({1.23, -0.77, 0.51});
  EXPECT_LT((g.center_of(i) - Eigen::Vector3d(1.23, -0.77, 0.51)).norm(), 0.09);
  EXPECT_THROW(OccupancyGrid(w, 0.0, 0.2), SimError);
}

}  // namespace
}  // namespace dvpf::sim
