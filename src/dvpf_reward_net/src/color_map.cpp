#include "dvpf/reward_net/color_map.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

// The voxel grid is instantiated here, with this target's Eigen and -march flags, not taken
// from libpcl_filters (built with other flags; mixing them corrupted the heap).
#define PCL_NO_PRECOMPILE
#include <octomap/ColorOcTree.h>
#include <pcl/filters/voxel_grid.h>

namespace dvpf::reward_net {

void ColorMapOptions::validate() const {
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    throw std::invalid_argument("ColorMapOptions::resolution_m must be > 0, got " +
                                std::to_string(resolution_m));
  }
  if (!(downsample_leaf_m >= 0.0) || !std::isfinite(downsample_leaf_m)) {
    throw std::invalid_argument("ColorMapOptions::downsample_leaf_m must be >= 0, got " +
                                std::to_string(downsample_leaf_m));
  }
}

ColorMap::ColorMap(const ColorMapOptions& options) : options_(options) {
  options_.validate();
  tree_ = std::make_unique<octomap::ColorOcTree>(options_.resolution_m);
}
ColorMap::~ColorMap() = default;
ColorMap::ColorMap(ColorMap&&) noexcept = default;
ColorMap& ColorMap::operator=(ColorMap&&) noexcept = default;

std::size_t ColorMap::insert_cloud(const pcl::PointCloud<pcl::PointXYZRGB>& cloud_W,
                                   const Eigen::Vector3d& origin_W_m) {
  auto finite = std::make_shared<pcl::PointCloud<pcl::PointXYZRGB>>();
  finite->reserve(cloud_W.size());
  for (const auto& p : cloud_W.points) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) finite->push_back(p);
  }
  pcl::PointCloud<pcl::PointXYZRGB> down;
  if (options_.downsample_leaf_m > 0.0 && !finite->empty()) {
    pcl::VoxelGrid<pcl::PointXYZRGB> grid;
    const auto leaf = static_cast<float>(options_.downsample_leaf_m);
    grid.setInputCloud(finite);
    grid.setLeafSize(leaf, leaf, leaf);
    grid.filter(down);
  } else {
    down = *finite;
  }
  octomap::Pointcloud scan;
  scan.reserve(down.size());
  for (const auto& p : down.points) scan.push_back(p.x, p.y, p.z);
  const octomap::point3d origin(static_cast<float>(origin_W_m.x()),
                                static_cast<float>(origin_W_m.y()),
                                static_cast<float>(origin_W_m.z()));
  tree_->insertPointCloud(scan, origin, options_.max_range_m, /*lazy_eval=*/true,
                          /*discretize=*/true);
  for (const auto& p : down.points) {
    tree_->integrateNodeColor(p.x, p.y, p.z, p.r, p.g, p.b);
  }
  tree_->updateInnerOccupancy();
  return down.size();
}

std::optional<double> ColorMap::occupancy(const Eigen::Vector3d& p_W_m) const {
  const auto* node = tree_->search(p_W_m.x(), p_W_m.y(), p_W_m.z());
  if (node == nullptr) return std::nullopt;
  return node->getOccupancy();
}

std::optional<std::array<std::uint8_t, 3>> ColorMap::color(const Eigen::Vector3d& p_W_m) const {
  const auto* node = tree_->search(p_W_m.x(), p_W_m.y(), p_W_m.z());
  if (node == nullptr) return std::nullopt;
  const auto c = node->getColor();
  return std::array<std::uint8_t, 3>{c.r, c.g, c.b};
}

void ColorMap::save(const std::filesystem::path& path) const {
  if (!tree_->write(path.string())) {
    throw std::runtime_error("cannot write OctoMap file " + path.string());
  }
}

std::size_t ColorMap::leaf_count() const { return tree_->getNumLeafNodes(); }

FeatureGrid lattice_features(const ColorMap& map, const core::Lattice& lattice) {
  FeatureGrid g;
  g.nx = lattice.nx();
  g.ny = lattice.ny();
  g.nz = lattice.nz();
  g.data.assign(static_cast<std::size_t>(kFeatureChannels) * g.cells(), 0.0F);
  const double cx = lattice.cell(0), cy = lattice.cell(1), cz = lattice.cell(2);
  for (int iz = 0; iz < g.nz; ++iz) {
    for (int iy = 0; iy < g.ny; ++iy) {
      for (int ix = 0; ix < g.nx; ++ix) {
        const core::State4 s = lattice.point(core::Coord4{ix, iy, iz, 0});
        double occ = -1.0;
        int known = 0, occupied = 0;
        double r = 0.0, gr = 0.0, b = 0.0;
        for (int dz = -1; dz <= 1; ++dz) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const Eigen::Vector3d p(s.x() + dx * cx / 3.0, s.y() + dy * cy / 3.0,
                                      s.z() + dz * cz / 3.0);
              const auto o = map.occupancy(p);
              if (!o) continue;
              ++known;
              occ = std::max(occ, *o);
              if (*o > 0.5) {
                const auto c = map.color(p);
                ++occupied;
                r += (*c)[0];
                gr += (*c)[1];
                b += (*c)[2];
              }
            }
          }
        }
        g.data[g.offset(kOccupancy, ix, iy, iz)] = known > 0 ? static_cast<float>(occ) : 0.5F;
        if (occupied > 0) {
          const double k = 1.0 / (255.0 * occupied);
          g.data[g.offset(kRed, ix, iy, iz)] = static_cast<float>(r * k);
          g.data[g.offset(kGreen, ix, iy, iz)] = static_cast<float>(gr * k);
          g.data[g.offset(kBlue, ix, iy, iz)] = static_cast<float>(b * k);
        }
        g.data[g.offset(kKnown, ix, iy, iz)] = static_cast<float>(known / 27.0);
      }
    }
  }
  return g;
}

}  // namespace dvpf::reward_net
