#include "dvpf/estimator/perception_node.hpp"

#include <limits>
#include <optional>

#include <gtest/gtest.h>

#include "dvpf/transport/inprocess.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf::estimator {
namespace {

// Tests that a cloud with NaN points still gives a grid (NaN points counted) and that an
// oversize cloud is rejected and counted.
TEST(PerceptionNodeTest, PublishesGridsAndCountsBadPoints) {
  auto participant = transport::make_inprocess_participant(8);
  auto grid_sub =
      participant->create_subscriber<msg::VoxelGrid>(topics::kVoxelGrid, topics::cloud_qos());
  auto cloud_pub =
      participant->create_publisher<msg::PointCloud>(topics::kCameraCloud, topics::cloud_qos());
  PerceptionParams params;
  params.voxelizer.max_points = 3;
  {
    PerceptionNode node(params, *participant);
    msg::PointCloud c;
    c.header.stamp_ns = 5;
    c.xyz_m = {0.0F, 0.0F, 1.0F, std::numeric_limits<float>::quiet_NaN(), 0.0F, 0.0F};
    cloud_pub->publish(c);
    const std::optional<msg::VoxelGrid> g = grid_sub->take();
    ASSERT_TRUE(g.has_value());
    EXPECT_EQ(g->header.stamp_ns, 5);
    EXPECT_EQ(g->indices.size(), 1U);
    c.xyz_m.assign(12, 0.5F);  // 4 points > max_points
    cloud_pub->publish(c);
    EXPECT_FALSE(grid_sub->take().has_value());
    const PerceptionNodeStats s = node.stats();
    EXPECT_EQ(s.clouds_received, 2U);
    EXPECT_EQ(s.clouds_rejected, 1U);
    EXPECT_EQ(s.points_non_finite, 1U);
    EXPECT_EQ(s.grids_published, 1U);
  }
}

}  // namespace
}  // namespace dvpf::estimator
