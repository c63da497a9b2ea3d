#include "dvpf/sim/rgbd_camera.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "dvpf/sim/error.hpp"
#include "random.hpp"

namespace dvpf::sim {

void RgbdCameraParams::validate() const {
  if (width_px < 8 || width_px > 1280 || height_px < 6 || height_px > 960) {
    throw SimError("RgbdCameraParams: image size " + std::to_string(width_px) + "x" +
                   std::to_string(height_px) + " outside 8x6 .. 1280x960");
  }
  if (!(horizontal_fov_rad > 0.05 && horizontal_fov_rad < 3.0)) {
    throw SimError("RgbdCameraParams: horizontal_fov_rad out of (0.05, 3): " +
                   std::to_string(horizontal_fov_rad));
  }
  if (!p_W_m.allFinite() || !target_W_m.allFinite() || (target_W_m - p_W_m).norm() < 1e-6) {
    throw SimError("RgbdCameraParams: p_W_m and target_W_m must be finite and distinct");
  }
  if (!(min_range_m >= 0.0 && max_range_m > min_range_m && std::isfinite(max_range_m))) {
    throw SimError("RgbdCameraParams: need 0 <= min_range_m < max_range_m");
  }
  if (!(depth_noise_a_m >= 0.0 && depth_noise_b_1pm >= 0.0)) {
    throw SimError("RgbdCameraParams: depth noise coefficients must be >= 0");
  }
}

RgbdCamera::RgbdCamera(const RgbdCameraParams& params) : params_(params) {
  params_.validate();
  const Eigen::Vector3d z = (params_.target_W_m - params_.p_W_m).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // down in the image
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = y;
  R.col(2) = z;
  T_W_C_.setIdentity();
  T_W_C_.linear() = R;
  T_W_C_.translation() = params_.p_W_m;

  const double f = 0.5 * params_.width_px / std::tan(0.5 * params_.horizontal_fov_rad);
  const double cx = 0.5 * params_.width_px;
  const double cy = 0.5 * params_.height_px;
  const auto n = static_cast<std::size_t>(params_.width_px * params_.height_px);
  rays_C_.reserve(n);
  rays_W_.reserve(n);
  for (int v = 0; v < params_.height_px; ++v) {
    for (int u = 0; u < params_.width_px; ++u) {
      const Eigen::Vector3d d =
          Eigen::Vector3d((u + 0.5 - cx) / f, (v + 0.5 - cy) / f, 1.0).normalized();
      rays_C_.push_back(d);
      rays_W_.push_back(R * d);
    }
  }
}

void RgbdCamera::render(const World& world, const std::optional<Eigen::Vector3d>& vehicle_p_W_m,
                        double vehicle_radius_m, std::uint64_t seed,
                        pcl::PointCloud<pcl::PointXYZRGB>& cloud) const {
  std::mt19937_64 rng(detail::mix_seed(seed, 0x43414D));
  cloud.width = static_cast<std::uint32_t>(params_.width_px);
  cloud.height = static_cast<std::uint32_t>(params_.height_px);
  cloud.is_dense = false;
  cloud.points.resize(rays_C_.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3d& origin = params_.p_W_m;
  for (std::size_t i = 0; i < rays_C_.size(); ++i) {
    const Eigen::Vector3d& d_W = rays_W_[i];
    std::optional<RayHit> hit = world.raycast(origin, d_W, params_.max_range_m);
    if (vehicle_p_W_m) {
      if (auto t = ray_sphere(origin, d_W, *vehicle_p_W_m, vehicle_radius_m);
          t && (!hit || *t < hit->t_m)) {
        hit = RayHit{*t, params_.vehicle_color, Eigen::Vector3d::UnitZ()};
      }
    }
    const double noise = detail::gaussian(rng);  // drawn for every pixel: stable streams
    pcl::PointXYZRGB& pt = cloud.points[i];
    if (!hit || hit->t_m < params_.min_range_m) {
      pt.x = pt.y = pt.z = nan;
      pt.r = pt.g = pt.b = 0;
      continue;
    }
    const double depth = hit->t_m * rays_C_[i].z();
    const double sigma = params_.depth_noise_a_m + params_.depth_noise_b_1pm * depth * depth;
    const double scale = (depth + sigma * noise) / rays_C_[i].z();
    Eigen::Vector3d p = rays_C_[i] * scale;
    if (params_.express_in_world) p = T_W_C_ * p;
    pt.x = static_cast<float>(p.x());
    pt.y = static_cast<float>(p.y());
    pt.z = static_cast<float>(p.z());
    pt.r = hit->color.r;
    pt.g = hit->color.g;
    pt.b = hit->color.b;
  }
}

}  // namespace dvpf::sim
