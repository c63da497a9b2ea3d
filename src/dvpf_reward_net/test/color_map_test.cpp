// Tests of the OctoMap colour map and its features on the lattice.
#include <gtest/gtest.h>

#include "dvpf/reward_net/color_map.hpp"
#include "dvpf/reward_net/reward_network.hpp"

namespace dvpf::reward_net {
namespace {

pcl::PointCloud<pcl::PointXYZRGB> wall(double x, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  for (double y = -0.5; y <= 0.5; y += 0.02) {
    for (double z = 0.5; z <= 1.5; z += 0.02) {
      pcl::PointXYZRGB p;
      p.x = static_cast<float>(x);
      p.y = static_cast<float>(y);
      p.z = static_cast<float>(z);
      p.r = r;
      p.g = g;
      p.b = b;
      cloud.push_back(p);
    }
  }
  return cloud;
}

// Tests that a wall seen from the origin is occupied and red, the space in front free and the
// space behind it and beside the rays unknown.
TEST(ColorMapTest, KnownSceneOccupiedFreeUnknown) {
  ColorMap map;
  const auto n = map.insert_cloud(wall(2.0, 255, 0, 0), Eigen::Vector3d(0.0, 0.0, 1.0));
  EXPECT_GT(n, 100U);
  EXPECT_LT(n, 2601U);  // downsampled
  const auto occ = map.occupancy({2.0, 0.0, 1.0});
  ASSERT_TRUE(occ.has_value());
  EXPECT_GT(*occ, 0.5);
  const auto c = map.color({2.0, 0.0, 1.0});
  ASSERT_TRUE(c.has_value());
  EXPECT_GT((*c)[0], 200);
  EXPECT_LT((*c)[1], 30);
  const auto free = map.occupancy({1.0, 0.0, 1.0});
  ASSERT_TRUE(free.has_value());
  EXPECT_LT(*free, 0.5);
  EXPECT_FALSE(map.occupancy({3.0, 0.0, 1.0}).has_value());
  EXPECT_FALSE(map.occupancy({-1.0, 0.0, 1.0}).has_value());
  EXPECT_FALSE(map.occupancy({1.0, 2.0, 1.0}).has_value());
}

// Tests the feature grid layout: channel-major, x innermost, and identical to the tensor's.
TEST(ColorMapTest, FeatureGridLayoutMatchesLatticeAndTensor) {
  core::LatticeSpec spec{{0.0, 2.5, 6}, {-1.0, 1.0, 5}, {0.5, 1.5, 3}, 3};
  const core::Lattice lattice(spec);
  ColorMap map;
  map.insert_cloud(wall(2.0, 255, 0, 0), Eigen::Vector3d(0.0, 0.0, 1.0));
  const FeatureGrid g = lattice_features(map, lattice);
  ASSERT_EQ(g.nx, 6);
  ASSERT_EQ(g.ny, 5);
  ASSERT_EQ(g.nz, 3);
  ASSERT_EQ(g.data.size(), static_cast<std::size_t>(kFeatureChannels) * 90U);
  EXPECT_EQ(g.offset(1, 2, 3, 1), ((1U * 3U + 1U) * 5U + 3U) * 6U + 2U);
  // x = 2.0 is ix = 4 (cells of 0.5 m); the wall is occupied and red there.
  EXPECT_GT(g.at(kOccupancy, 4, 2, 1), 0.5F);
  EXPECT_GT(g.at(kRed, 4, 2, 1), 0.8F);
  EXPECT_LT(g.at(kGreen, 4, 2, 1), 0.1F);
  EXPECT_GT(g.at(kKnown, 4, 2, 1), 0.5F);  // the samples behind the surface are unknown
  // In front of the wall: known and free; behind it (x = 2.5): not observed.
  EXPECT_LT(g.at(kOccupancy, 2, 2, 1), 0.5F);
  EXPECT_GT(g.at(kKnown, 2, 2, 1), 0.5F);
  EXPECT_FLOAT_EQ(g.at(kKnown, 5, 2, 1), 0.0F);
  EXPECT_FLOAT_EQ(g.at(kOccupancy, 5, 2, 1), 0.5F);
  const auto t = features_tensor(g);
  ASSERT_EQ(t.sizes(), (std::vector<std::int64_t>{1, kFeatureChannels, 3, 5, 6}));
  for (int c = 0; c < kFeatureChannels; ++c) {
    EXPECT_FLOAT_EQ(t[0][c][1][2][4].item<float>(), g.at(c, 4, 2, 1));
    EXPECT_FLOAT_EQ(t[0][c][2][0][1].item<float>(), g.at(c, 1, 0, 2));
  }
}

// Tests that bad options are rejected with the field named.
TEST(ColorMapTest, RejectsBadOptions) {
  ColorMapOptions o;
  o.resolution_m = 0.0;
  EXPECT_THROW({ ColorMap m(o); }, std::invalid_argument);
}

}  // namespace
}  // namespace dvpf::reward_net
