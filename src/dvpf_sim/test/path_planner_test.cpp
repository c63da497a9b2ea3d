// Tests of A*, path smoothing and the polyline trajectory.
#include "dvpf/sim/path_planner.hpp"

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {
namespace {

World wall_with_gap() {
  World w;
  w.cuboids.push_back(
      Cuboid{Eigen::Vector3d(0.0, -1.25, 1.0), Eigen::Vector3d(0.2, 1.25, 1.0), {}});
  w.cuboids.push_back(Cuboid{Eigen::Vector3d(0.0, 2.0, 1.0), Eigen::Vector3d(0.2, 0.5, 1.0), {}});
  return w;  // gap between y = 0 and y = 1.5
}

// Tests that the smoothed path goes through the gap, is collision free with clearance and
// starts and ends exactly at the requested points.
TEST(PathPlannerTest, FindsCollisionFreePathThroughGap) {
  const World w = wall_with_gap();
  const Eigen::Vector3d s(-2.0, -1.5, 1.0), g(2.0, -1.5, 1.0);
  const auto path = plan_path(w, s, g, PlannerParams{});
  ASSERT_TRUE(path.has_value());
  EXPECT_EQ(path->front(), s);
  EXPECT_EQ(path->back(), g);
  for (std::size_t i = 0; i + 1 < path->size(); ++i) {
    EXPECT_TRUE(w.segment_free((*path)[i], (*path)[i + 1], 0.25));
  }
  bool through_gap = false;  // the polyline crosses x = 0 inside the gap
  for (std::size_t i = 0; i + 1 < path->size(); ++i) {
    const Eigen::Vector3d& a = (*path)[i];
    const Eigen::Vector3d& b = (*path)[i + 1];
    if ((a.x() < 0.0) != (b.x() < 0.0)) {
      const double y = a.y() + (b.y() - a.y()) * (0.0 - a.x()) / (b.x() - a.x());
      through_gap |= y > 0.0 && y < 1.5;
    }
  }
  EXPECT_TRUE(through_gap);
}

// Tests that a blocked goal or start gives no path.
TEST(PathPlannerTest, BlockedGivesNullopt) {
  World w;
  w.cuboids.push_back(Cuboid{Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(0.2, 2.5, 1.0), {}});
  EXPECT_FALSE(plan_path(w, {-2.0, 0.0, 1.0}, {2.0, 0.0, 1.0}, PlannerParams{}).has_value());
  EXPECT_FALSE(plan_path(w, {0.0, 0.0, 1.0}, {2.0, 0.0, 1.0}, PlannerParams{}).has_value());
}

// Tests the trapezoidal profile: starts and ends at rest, cruises at the set speed.
TEST(PathPlannerTest, PolylineTrajectoryProfile) {
  const PolylineTrajectory t({{0, 0, 1}, {2, 0, 1}, {2, 2, 1}}, 0.5, 0.5);
  EXPECT_NEAR(t.length_m(), 4.0, 1e-12);
  EXPECT_NEAR(t.duration_s(), 4.0 / 0.5 + 1.0, 1e-12);
  Eigen::Vector3d p, v;
  t.sample(0.0, p, v);
  EXPECT_EQ(v.norm(), 0.0);
  t.sample(4.0, p, v);
  EXPECT_NEAR(v.norm(), 0.5, 1e-12);
  t.sample(100.0, p, v);
  EXPECT_NEAR((p - Eigen::Vector3d(2, 2, 1)).norm(), 0.0, 1e-12);
  EXPECT_THROW(PolylineTrajectory({{0, 0, 0}}, 1.0, 1.0), SimError);
}

}  // namespace
}  // namespace dvpf::sim
