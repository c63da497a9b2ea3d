// Spatial memory of coloured point clouds: an OctoMap ColorOcTree (probabilistic occupancy,
// free space by ray casting, colour per voxel), and its features on the planning lattice.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <Eigen/Core>

#include "dvpf/core/lattice.hpp"

namespace octomap {
class ColorOcTree;
}

namespace dvpf::reward_net {

struct ColorMapOptions {
  /// Octree leaf size [m].
  double resolution_m = 0.1;
  /// PCL voxel-grid leaf applied to every cloud before insertion [m]; 0: no downsampling.
  double downsample_leaf_m = 0.05;
  /// Points farther than this from the sensor are cast as free space only [m]; <= 0: no limit.
  double max_range_m = 9.0;
  /// Throws std::invalid_argument on a non-positive resolution or a negative leaf.
  void validate() const;
};

/// An OctoMap ColorOcTree fed with world-frame clouds. Insertion uses OctoMap's discretised
/// ray casting (one ray per occupied leaf, not per point), after PCL voxel-grid downsampling.
/// Move-only.
class ColorMap {
 public:
  explicit ColorMap(const ColorMapOptions& options = {});
  ~ColorMap();
  ColorMap(ColorMap&&) noexcept;
  ColorMap& operator=(ColorMap&&) noexcept;

  /// Integrates a cloud expressed in the world frame W (NaN points are skipped) seen from
  /// origin_W_m: free space along the rays, occupied at the end points, the points' colour
  /// averaged into the end voxels. Returns the number of points inserted (after downsampling).
  std::size_t insert_cloud(const pcl::PointCloud<pcl::PointXYZRGB>& cloud_W,
                           const Eigen::Vector3d& origin_W_m);

  /// Occupancy probability of the leaf containing p, nullopt when it is unknown.
  std::optional<double> occupancy(const Eigen::Vector3d& p_W_m) const;
  /// Colour (r, g, b in [0, 255]) of the leaf containing p, nullopt when unknown.
  std::optional<std::array<std::uint8_t, 3>> color(const Eigen::Vector3d& p_W_m) const;
  /// Writes the map as an OctoMap .ot file. Throws std::runtime_error on failure.
  void save(const std::filesystem::path& path) const;
  std::size_t leaf_count() const;
  const ColorMapOptions& options() const { return options_; }

 private:
  ColorMapOptions options_;
  std::unique_ptr<octomap::ColorOcTree> tree_;
};

/// Feature channels on the planning lattice's x, y, z.
enum FeatureChannel : int {
  kOccupancy = 0,  ///< max occupancy probability of the known samples of the cell (0.5 unknown)
  kRed = 1,        ///< mean colour of the occupied samples / 255 (0 when none)
  kGreen = 2,
  kBlue = 3,
  kKnown = 4,  ///< fraction of the cell's samples that are known (observed free or occupied)
};
inline constexpr int kFeatureChannels = 5;

/// C x nz x ny x nx floats, channel-major, x innermost: element (c, ix, iy, iz) at
/// ((c * nz + iz) * ny + iy) * nx + ix, i.e. the lattice's flat layout of one yaw slab per
/// channel (the layout of a [1, C, nz, ny, nx] tensor).
struct FeatureGrid {
  int nx = 0;
  int ny = 0;
  int nz = 0;
  std::vector<float> data;

  std::size_t cells() const {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) *
           static_cast<std::size_t>(nz);
  }
  std::size_t offset(int c, int ix, int iy, int iz) const {
    return ((static_cast<std::size_t>(c) * static_cast<std::size_t>(nz) +
             static_cast<std::size_t>(iz)) *
                static_cast<std::size_t>(ny) +
            static_cast<std::size_t>(iy)) *
               static_cast<std::size_t>(nx) +
           static_cast<std::size_t>(ix);
  }
  float at(int c, int ix, int iy, int iz) const { return data[offset(c, ix, iy, iz)]; }
};

/// Samples the map on the lattice: per cell 3 x 3 x 3 points at offsets {-1/3, 0, 1/3} cell
/// around the lattice point; see FeatureChannel. O(cells * 27 * tree depth).
FeatureGrid lattice_features(const ColorMap& map, const core::Lattice& lattice);

}  // namespace dvpf::reward_net
