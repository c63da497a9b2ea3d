// Simulated third-person RGB-D camera (like the paper's Kinect) that ray-casts a coloured
// point cloud of the arena, its obstacles, the goal and the vehicle.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "dvpf/sim/world.hpp"

namespace dvpf::sim {

struct RgbdCameraParams {
  /// Image size; 160x120 up to 320x240 (any size from 8x6 to 1280x960 is accepted).
  int width_px = 160;
  int height_px = 120;
  /// Horizontal field of view (Kinect v1: 57 degrees); square pixels.
  double horizontal_fov_rad = 0.995;
  /// Camera position and the point it looks at; world z is "up" in the image.
  Eigen::Vector3d p_W_m{0.0, -6.0, 2.6};
  Eigen::Vector3d target_W_m{0.0, 0.0, 0.6};
  double min_range_m = 0.4;
  double max_range_m = 9.0;
  /// Depth noise standard deviation sigma(z) = a + b z^2 along the optical axis.
  double depth_noise_a_m = 0.001;
  double depth_noise_b_1pm = 0.0025;
  /// Points in the world frame (true) or the camera optical frame (false: x right, y down,
  /// z forward, the PCL/ROS convention).
  bool express_in_world = false;
  /// Colour of the vehicle's bounding sphere in the image.
  Color vehicle_color{30, 30, 30};

  void validate() const;
};

/// Renders organised clouds (width x height, row-major, NaN where no surface is within range).
/// Deterministic: noise comes from the `seed` passed to each render. Thread-compatible: render
/// is const and may run concurrently on distinct output clouds.
class RgbdCamera {
 public:
  explicit RgbdCamera(const RgbdCameraParams& params);

  /// Renders the world plus, when given, the vehicle as a sphere of `vehicle_radius_m`.
  /// Resizes `cloud` once; later calls with the same camera do not allocate.
  void render(const World& world, const std::optional<Eigen::Vector3d>& vehicle_p_W_m,
              double vehicle_radius_m, std::uint64_t seed,
              pcl::PointCloud<pcl::PointXYZRGB>& cloud) const;

  /// Pose of the optical frame C in the world: p_W = T_W_C * p_C.
  const Eigen::Isometry3d& T_W_C() const { return T_W_C_; }
  const RgbdCameraParams& params() const { return params_; }

 private:
  RgbdCameraParams params_;
  Eigen::Isometry3d T_W_C_;
  std::vector<Eigen::Vector3d> rays_C_;  // unit ray per pixel, optical frame
  std::vector<Eigen::Vector3d> rays_W_;
};

}  // namespace dvpf::sim
