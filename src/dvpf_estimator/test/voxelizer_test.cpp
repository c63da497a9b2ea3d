#include "dvpf/estimator/voxelizer.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace dvpf::estimator {
namespace {

core::LatticeSpec small_spec() {
  core::LatticeSpec s;
  s.x = {0.0, 1.0, 11};  // 0.1 m cells
  s.y = {0.0, 1.0, 11};
  s.z = {0.0, 0.5, 6};
  s.yaw_bins = 4;
  return s;
}

msg::PointCloud cloud_of(const std::vector<std::array<float, 3>>& pts, bool colour = true) {
  msg::PointCloud m;
  for (const auto& p : pts) {
    m.xyz_m.insert(m.xyz_m.end(), p.begin(), p.end());
    if (colour) m.rgb.insert(m.rgb.end(), {10, 20, 30});
  }
  return m;
}

class VoxelizerTest : public ::testing::Test {
 protected:
  core::Lattice lattice_{small_spec()};
  VoxelizerOptions options_;
};

// Tests that a point lands in the voxel centred on its nearest lattice point (flat 3D index).
TEST_F(VoxelizerTest, BinsPointsOnNearestLatticePoint) {
  Voxelizer v(lattice_, options_);
  const VoxelizeResult r = v.run(cloud_of({{0.21F, 0.04F, 0.26F}}));
  ASSERT_TRUE(r.stats.accepted);
  ASSERT_EQ(r.voxels.size(), 1U);
  // ix = 2, iy = 0, iz = 3 (0.26 / 0.1 rounds to 3).
  EXPECT_EQ(r.voxels[0].index, (3U * 11U + 0U) * 11U + 2U);
  EXPECT_EQ(r.voxels[0].points, 1U);
  EXPECT_FLOAT_EQ(r.voxels[0].occupancy, 0.25F);
}

// Tests that occupancy saturates at points_for_full and the mean colour is per channel.
TEST_F(VoxelizerTest, OccupancySaturatesAndColourIsTheMean) {
  options_.points_for_full = 2;
  Voxelizer v(lattice_, options_);
  msg::PointCloud m = cloud_of({{0.5F, 0.5F, 0.2F}, {0.51F, 0.49F, 0.21F}, {0.5F, 0.5F, 0.2F}});
  m.rgb = {0, 0, 0, 30, 60, 90, 60, 120, 180};
  const VoxelizeResult r = v.run(m);
  ASSERT_EQ(r.voxels.size(), 1U);
  EXPECT_FLOAT_EQ(r.voxels[0].occupancy, 1.0F);
  EXPECT_EQ(r.voxels[0].mean_rgb, (std::array<std::uint8_t, 3>{30, 60, 90}));
}

// Tests that NaN / Inf points and points outside the lattice are dropped and counted.
TEST_F(VoxelizerTest, DropsAndCountsNonFiniteAndOutsidePoints) {
  Voxelizer v(lattice_, options_);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const VoxelizeResult r = v.run(cloud_of({{nan, 0.1F, 0.1F},
                                           {0.1F, inf, 0.1F},
                                           {0.1F, 0.1F, -0.2F},
                                           {1.2F, 0.5F, 0.1F},
                                           {1.04F, 0.5F, 0.1F},
                                           {0.3F, 0.3F, 0.3F}}));
  ASSERT_TRUE(r.stats.accepted);
  EXPECT_EQ(r.stats.points, 6U);
  EXPECT_EQ(r.stats.non_finite, 2U);
  EXPECT_EQ(r.stats.outside, 2U);  // -0.2 in z and 1.2 in x; 1.04 is within half a cell
  EXPECT_EQ(r.stats.used, 2U);
  EXPECT_EQ(r.voxels.size(), 2U);
}

// Tests that a cloud above max_points is rejected whole.
TEST_F(VoxelizerTest, RejectsOversizeClouds) {
  options_.max_points = 2;
  Voxelizer v(lattice_, options_);
  const VoxelizeResult r =
      v.run(cloud_of({{0.1F, 0.1F, 0.1F}, {0.2F, 0.2F, 0.2F}, {0.3F, 0.3F, 0.3F}}));
  EXPECT_FALSE(r.stats.accepted);
  EXPECT_TRUE(r.voxels.empty());
  EXPECT_NE(r.stats.problem.find("max_points"), std::string::npos) << r.stats.problem;
}

// Tests that malformed sequences (xyz not a multiple of 3, rgb of the wrong size) are rejected.
TEST_F(VoxelizerTest, RejectsMalformedClouds) {
  Voxelizer v(lattice_, options_);
  msg::PointCloud m;
  m.xyz_m = {0.1F, 0.2F};
  EXPECT_FALSE(v.run(m).stats.accepted);
  m = cloud_of({{0.1F, 0.1F, 0.1F}});
  m.rgb.pop_back();
  const VoxelizeResult r = v.run(m);
  EXPECT_FALSE(r.stats.accepted);
  EXPECT_NE(r.stats.problem.find("rgb"), std::string::npos) << r.stats.problem;
}

// Tests that the scratch is cleared between clouds and voxels come sorted.
TEST_F(VoxelizerTest, ScratchIsClearedAndVoxelsSorted) {
  options_.points_for_full = 1;
  Voxelizer v(lattice_, options_);
  (void)v.run(cloud_of({{0.9F, 0.9F, 0.4F}, {0.1F, 0.1F, 0.1F}}));
  const VoxelizeResult r = v.run(cloud_of({{0.9F, 0.9F, 0.4F}, {0.0F, 0.0F, 0.0F}}));
  ASSERT_EQ(r.voxels.size(), 2U);
  EXPECT_LT(r.voxels[0].index, r.voxels[1].index);
  EXPECT_EQ(r.voxels[0].points, 1U);
  EXPECT_EQ(r.voxels[1].points, 1U);
}

// Tests that clouds without colour give colour 0 and that min_points filters sparse voxels.
TEST_F(VoxelizerTest, MinPointsFiltersAndNoColourIsZero) {
  options_.min_points = 2;
  Voxelizer v(lattice_, options_);
  const VoxelizeResult r =
      v.run(cloud_of({{0.5F, 0.5F, 0.2F}, {0.5F, 0.5F, 0.2F}, {0.1F, 0.1F, 0.1F}}, false));
  ASSERT_EQ(r.voxels.size(), 1U);
  EXPECT_EQ(r.voxels[0].mean_rgb, (std::array<std::uint8_t, 3>{0, 0, 0}));
  const msg::VoxelGrid g = to_voxel_grid(r, lattice_, {});
  EXPECT_EQ(g.indices.size(), 1U);
  EXPECT_EQ(g.lattice.x_bins, 11);
}

// Tests that bad options are refused with the field named.
TEST_F(VoxelizerTest, RejectsBadOptions) {
  options_.points_for_full = 0;
  EXPECT_THROW(Voxelizer(lattice_, options_), std::invalid_argument);
}

}  // namespace
}  // namespace dvpf::estimator
