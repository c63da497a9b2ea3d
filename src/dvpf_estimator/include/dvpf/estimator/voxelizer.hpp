// Point cloud -> voxel grid on the x, y, z axes of the planning lattice (the perception node's
// logic; no transport, no clock).
//
// Voxel (ix, iy, iz) is the cell centred on lattice point (ix, iy, iz): it holds the points
// with round((x - x_min_m) / cell_x) == ix (same for y, z). Points farther than half a cell
// outside the lattice bounds fall in no voxel and are counted as `outside`. Flat index
// (iz * ny + iy) * nx + ix, as msg::VoxelGrid. Occupancy = min(1, points / points_for_full);
// voxels with fewer than min_points are left out. Mean RGB is the per-channel mean of the
// voxel's points (0 when the cloud has no colour).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "dvpf/core/lattice.hpp"
#include "dvpf/msg/messages.hpp"

namespace dvpf::estimator {

struct VoxelizerOptions {
  /// Clouds with more points are rejected whole (counted, never binned).
  std::size_t max_points = 1'000'000;
  /// Voxels with fewer points are left out (noise).
  int min_points = 1;
  /// Points for occupancy 1.
  int points_for_full = 4;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

struct Voxel {
  std::uint32_t index = 0;  ///< flat 3D index
  std::uint32_t points = 0;
  float occupancy = 0.0F;  ///< in (0, 1]
  std::array<std::uint8_t, 3> mean_rgb{};
};

/// What happened to one cloud.
struct VoxelizeStats {
  bool accepted = false;       ///< false: oversize or malformed, nothing binned
  std::size_t points = 0;      ///< points in the cloud
  std::size_t used = 0;        ///< points binned
  std::size_t non_finite = 0;  ///< NaN / Inf points dropped
  std::size_t outside = 0;     ///< points outside the lattice dropped
  std::string problem;         ///< why a cloud was rejected
};

struct VoxelizeResult {
  std::vector<Voxel> voxels;  ///< sorted by index
  VoxelizeStats stats;
};

/// The cloud of a message as PCL points (non-finite points kept; colour 0 when rgb is
/// empty). Throws std::invalid_argument when xyz_m.size() % 3 != 0 or rgb has the wrong size.
pcl::PointCloud<pcl::PointXYZRGB> to_pcl(const msg::PointCloud& m);

/// Bins clouds on one lattice. Keeps dense scratch of nx * ny * nz voxels, so a call allocates
/// only its result. O(points + occupied voxels log occupied voxels).
class Voxelizer {
 public:
  /// Throws std::invalid_argument on bad options.
  Voxelizer(const core::Lattice& lattice, const VoxelizerOptions& options);
  /// Never throws for bad points (dropped and counted).
  VoxelizeResult run(const pcl::PointCloud<pcl::PointXYZRGB>& cloud);
  /// A message: malformed sizes or more than max_points reject the cloud (stats say why);
  /// otherwise as run(to_pcl(m)).
  VoxelizeResult run(const msg::PointCloud& m);
  std::size_t voxel_count() const { return count_.size(); }
  const core::Lattice& lattice() const { return lattice_; }

 private:
  core::Lattice lattice_;
  VoxelizerOptions options_;
  std::vector<std::uint32_t> count_;
  std::vector<std::array<std::uint32_t, 3>> rgb_sum_;
  std::vector<std::uint32_t> touched_;
};

/// The message of a result (occupancy only: msg::VoxelGrid has no colour field).
msg::VoxelGrid to_voxel_grid(const VoxelizeResult& result, const core::Lattice& lattice,
                             const msg::Header& header);

}  // namespace dvpf::estimator
