// Tests of the simulated RGB-D camera.
#include "dvpf/sim/rgbd_camera.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/world_generator.hpp"

namespace dvpf::sim {
namespace {

World test_world() {
  World w;
  w.cylinders.push_back(Cylinder{Eigen::Vector2d(-1.0, 0.5), 0.3, 0.0, 2.0, Color{40, 90, 200}});
  w.cuboids.push_back(
      Cuboid{Eigen::Vector3d(1.0, 0.0, 0.5), Eigen::Vector3d(0.3, 0.3, 0.5), Color{60, 170, 60}});
  w.goal = GoalSphere{Eigen::Vector3d(0.0, 1.0, 1.0), 0.15, Color{255, 0, 0}};
  return w;
}

// Tests that the organised cloud has the image size, hits the floor, obstacles, the red goal
// and the vehicle, and that points lie on the surfaces they claim (noise-free camera).
TEST(RgbdCameraTest, RendersColouredSurfacesInWorldFrame) {
  RgbdCameraParams p;
  p.width_px = 320;
  p.height_px = 240;
  p.express_in_world = true;
  p.depth_noise_a_m = 0.0;
  p.depth_noise_b_1pm = 0.0;
  const RgbdCamera cam(p);
  const World w = test_world();
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  const Eigen::Vector3d vehicle(0.0, -1.0, 1.0);
  cam.render(w, vehicle, 0.15, 1, cloud);
  ASSERT_EQ(cloud.width, 320u);
  ASSERT_EQ(cloud.height, 240u);
  ASSERT_EQ(cloud.size(), 320u * 240u);
  int red = 0, blue = 0, green = 0, dark = 0, floor = 0, valid = 0;
  for (const auto& pt : cloud) {
    if (!std::isfinite(pt.x)) continue;
    ++valid;
    const Eigen::Vector3d q(pt.x, pt.y, pt.z);
    if (pt.r == 255 && pt.g == 0) {
      ++red;
      EXPECT_NEAR((q - w.goal->center_m).norm(), 0.15, 1e-3);
    } else if (pt.b == 200) {
      ++blue;
      EXPECT_LT((q.head<2>() - Eigen::Vector2d(-1.0, 0.5)).norm(), 0.3 + 1e-3);
    } else if (pt.g == 170) {
      ++green;
    } else if (pt.r == 30) {
      ++dark;
      EXPECT_NEAR((q - vehicle).norm(), 0.15, 1e-3);
    } else {
      ++floor;
      EXPECT_NEAR(q.z(), 0.0, 1e-3);
    }
  }
  EXPECT_GT(red, 20);
  EXPECT_GT(blue, 200);
  EXPECT_GT(green, 200);
  EXPECT_GT(dark, 20);
  EXPECT_GT(floor, 10000);
  EXPECT_LT(valid, 320 * 240) << "sky pixels are NaN";
}

// Tests that the noise is seeded: same seed same cloud, other seed different depths.
TEST(RgbdCameraTest, NoiseIsDeterministicBySeed) {
  const RgbdCamera cam(RgbdCameraParams{});
  const World w = test_world();
  pcl::PointCloud<pcl::PointXYZRGB> a, b, c;
  cam.render(w, std::nullopt, 0.15, 5, a);
  cam.render(w, std::nullopt, 0.15, 5, b);
  cam.render(w, std::nullopt, 0.15, 6, c);
  int diff_ab = 0, diff_ac = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i].z)) continue;
    diff_ab += a[i].z != b[i].z;
    diff_ac += a[i].z != c[i].z;
  }
  EXPECT_EQ(diff_ab, 0);
  EXPECT_GT(diff_ac, 1000);
  // Depth noise grows with depth: sigma(z) = a + b z^2 (about 0.1 m at 6.5 m by default).
  double sum_sq = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i].z)) continue;
    const double d = static_cast<double>(a[i].z) - static_cast<double>(c[i].z);
    sum_sq += d * d;
    ++n;
  }
  const double rms_diff = std::sqrt(sum_sq / n);  // sqrt(2) sigma
  EXPECT_GT(rms_diff, 0.02);
  EXPECT_LT(rms_diff, 0.3);
}

// Tests that optical-frame points map to world points through T_W_C.
TEST(RgbdCameraTest, OpticalFrameMatchesWorldFrame) {
  RgbdCameraParams p;
  p.depth_noise_a_m = 0.0;
  p.depth_noise_b_1pm = 0.0;
  const RgbdCamera cam_c(p);
  p.express_in_world = true;
  const RgbdCamera cam_w(p);
  const World w = test_world();
  pcl::PointCloud<pcl::PointXYZRGB> c, wc;
  cam_c.render(w, std::nullopt, 0.15, 1, c);
  cam_w.render(w, std::nullopt, 0.15, 1, wc);
  for (std::size_t i = 0; i < c.size(); i += 97) {
    if (!std::isfinite(c[i].z)) continue;
    EXPECT_GT(c[i].z, 0.0f);
    const Eigen::Vector3d q = cam_c.T_W_C() * Eigen::Vector3d(c[i].x, c[i].y, c[i].z);
    EXPECT_NEAR(q.x(), wc[i].x, 1e-3);
    EXPECT_NEAR(q.z(), wc[i].z, 1e-3);
  }
}

// Tests that invalid camera parameters are rejected.
TEST(RgbdCameraTest, RejectsInvalidParams) {
  RgbdCameraParams p;
  p.width_px = 2;
  EXPECT_THROW(RgbdCamera{p}, SimError);
  p = RgbdCameraParams{};
  p.target_W_m = p.p_W_m;
  EXPECT_THROW(RgbdCamera{p}, SimError);
  p = RgbdCameraParams{};
  p.horizontal_fov_rad = std::nan("");
  EXPECT_THROW(RgbdCamera{p}, SimError);
}

}  // namespace
}  // namespace dvpf::sim
