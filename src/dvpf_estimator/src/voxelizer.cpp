#include "dvpf/estimator/voxelizer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dvpf/msg_codec/conversions.hpp"

namespace dvpf::estimator {

void VoxelizerOptions::validate() const {
  if (max_points < 1) throw std::invalid_argument("VoxelizerOptions.max_points = 0: must be >= 1");
  if (min_points < 1) {
    throw std::invalid_argument("VoxelizerOptions.min_points = " + std::to_string(min_points) +
                                ": must be >= 1");
  }
  if (points_for_full < 1) {
    throw std::invalid_argument(
        "VoxelizerOptions.points_for_full = " + std::to_string(points_for_full) + ": must be >= 1");
  }
}

pcl::PointCloud<pcl::PointXYZRGB> to_pcl(const msg::PointCloud& m) {
  if (m.xyz_m.size() % 3 != 0) {
    throw std::invalid_argument("PointCloud.xyz_m.size() = " + std::to_string(m.xyz_m.size()) +
                                " is not a multiple of 3");
  }
  if (!m.rgb.empty() && m.rgb.size() != m.xyz_m.size()) {
    throw std::invalid_argument("PointCloud.rgb.size() = " + std::to_string(m.rgb.size()) +
                                " but xyz_m.size() = " + std::to_string(m.xyz_m.size()));
  }
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  const std::size_t n = m.xyz_m.size() / 3;
  cloud.resize(n);
  cloud.width = static_cast<std::uint32_t>(n);
  cloud.height = 1;
  cloud.is_dense = false;
  for (std::size_t i = 0; i < n; ++i) {
    pcl::PointXYZRGB& p = cloud[i];
    p.x = m.xyz_m[3 * i];
    p.y = m.xyz_m[3 * i + 1];
    p.z = m.xyz_m[3 * i + 2];
    if (!m.rgb.empty()) {
      p.r = m.rgb[3 * i];
      p.g = m.rgb[3 * i + 1];
      p.b = m.rgb[3 * i + 2];
    } else {
      p.r = p.g = p.b = 0;
    }
  }
  return cloud;
}

Voxelizer::Voxelizer(const core::Lattice& lattice, const VoxelizerOptions& options)
    : lattice_(lattice), options_(options) {
  options_.validate();
  const std::size_t n = static_cast<std::size_t>(lattice_.nx()) *
                        static_cast<std::size_t>(lattice_.ny()) *
                        static_cast<std::size_t>(lattice_.nz());
  count_.assign(n, 0);
  rgb_sum_.assign(n, {0, 0, 0});
}

VoxelizeResult Voxelizer::run(const msg::PointCloud& m) {
  VoxelizeResult r;
  r.stats.points = m.xyz_m.size() / 3;
  if (r.stats.points > options_.max_points) {
    r.stats.problem = "cloud of " + std::to_string(r.stats.points) + " points exceeds max_points " +
                      std::to_string(options_.max_points);
    return r;
  }
  try {
    return run(to_pcl(m));
  } catch (const std::invalid_argument& e) {
    r.stats.problem = e.what();
    return r;
  }
}

VoxelizeResult Voxelizer::run(const pcl::PointCloud<pcl::PointXYZRGB>& cloud) {
  VoxelizeResult r;
  r.stats.points = cloud.size();
  if (cloud.size() > options_.max_points) {
    r.stats.problem = "cloud of " + std::to_string(cloud.size()) + " points exceeds max_points " +
                      std::to_string(options_.max_points);
    return r;
  }
  r.stats.accepted = true;
  const std::array<int, 3> n{lattice_.nx(), lattice_.ny(), lattice_.nz()};
  const std::array<double, 3> lo{lattice_.spec().x.min_m, lattice_.spec().y.min_m,
                                 lattice_.spec().z.min_m};
  const std::array<double, 3> inv{1.0 / lattice_.cell(0), 1.0 / lattice_.cell(1),
                                  1.0 / lattice_.cell(2)};
  touched_.clear();
  for (const pcl::PointXYZRGB& p : cloud) {
    const std::array<double, 3> v{static_cast<double>(p.x), static_cast<double>(p.y),
                                  static_cast<double>(p.z)};
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
      ++r.stats.non_finite;
      continue;
    }
    std::array<long, 3> c{};
    bool inside = true;
    for (std::size_t a = 0; a < 3; ++a) {
      const double u = std::round((v[a] - lo[a]) * inv[a]);
      if (!(u >= 0.0 && u <= static_cast<double>(n[a] - 1))) {
        inside = false;
        break;
      }
      c[a] = static_cast<long>(u);
    }
    if (!inside) {
      ++r.stats.outside;
      continue;
    }
    const auto idx = static_cast<std::uint32_t>((c[2] * n[1] + c[1]) * n[0] + c[0]);
    if (count_[idx]++ == 0) touched_.push_back(idx);
    rgb_sum_[idx][0] += p.r;
    rgb_sum_[idx][1] += p.g;
    rgb_sum_[idx][2] += p.b;
    ++r.stats.used;
  }
  std::sort(touched_.begin(), touched_.end());
  for (const std::uint32_t idx : touched_) {
    const std::uint32_t k = count_[idx];
    if (k >= static_cast<std::uint32_t>(options_.min_points)) {
      Voxel vx;
      vx.index = idx;
      vx.points = k;
      vx.occupancy =
          std::min(1.0F, static_cast<float>(k) / static_cast<float>(options_.points_for_full));
      for (std::size_t ch = 0; ch < 3; ++ch) {
        vx.mean_rgb[ch] = static_cast<std::uint8_t>((rgb_sum_[idx][ch] + k / 2) / k);
      }
      r.voxels.push_back(vx);
    }
    count_[idx] = 0;
    rgb_sum_[idx] = {0, 0, 0};
  }
  return r;
}

msg::VoxelGrid to_voxel_grid(const VoxelizeResult& result, const core::Lattice& lattice,
                             const msg::Header& header) {
  msg::VoxelGrid g;
  g.header = header;
  g.lattice = msg_codec::to_msg(lattice.spec());
  g.indices.reserve(result.voxels.size());
  g.occupancy.reserve(result.voxels.size());
  for (const Voxel& v : result.voxels) {
    g.indices.push_back(v.index);
    g.occupancy.push_back(v.occupancy);
  }
  return g;
}

}  // namespace dvpf::estimator
