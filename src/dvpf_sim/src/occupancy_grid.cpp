#include "dvpf/sim/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "dvpf/sim/error.hpp"

namespace dvpf::sim {

OccupancyGrid::OccupancyGrid(const World& world, double resolution_m, double inflation_m)
    : origin_m_(world.arena.min_m), resolution_m_(resolution_m) {
  if (!(resolution_m > 0.005) || !std::isfinite(resolution_m) || !(inflation_m >= 0.0)) {
    throw SimError("OccupancyGrid: resolution_m must be > 0.005 and inflation_m >= 0, got " +
                   std::to_string(resolution_m) + ", " + std::to_string(inflation_m));
  }
  const Eigen::Vector3d extent = world.arena.max_m - world.arena.min_m;
  for (int a = 0; a < 3; ++a) {
    size_[static_cast<std::size_t>(a)] =
        std::max(1, static_cast<int>(std::floor(extent(a) / resolution_m)));
  }
  cells_.assign(static_cast<std::size_t>(size_[0]) * static_cast<std::size_t>(size_[1]) *
                    static_cast<std::size_t>(size_[2]),
                0);
  for (int z = 0; z < size_[2]; ++z) {
    for (int y = 0; y < size_[1]; ++y) {
      for (int x = 0; x < size_[0]; ++x) {
        const Index i{x, y, z};
        const Eigen::Vector3d c = center_of(i);
        const bool wall = c.x() - inflation_m < world.arena.min_m.x() ||
                          c.x() + inflation_m > world.arena.max_m.x() ||
                          c.y() - inflation_m < world.arena.min_m.y() ||
                          c.y() + inflation_m > world.arena.max_m.y() ||
                          c.z() + inflation_m > world.arena.max_m.z();
        cells_[flat(i)] = (wall || world.obstacle_distance_m(c) < inflation_m) ? 1 : 0;
      }
    }
  }
}

bool OccupancyGrid::in_bounds(const Index& i) const {
  return i[0] >= 0 && i[1] >= 0 && i[2] >= 0 && i[0] < size_[0] && i[1] < size_[1] &&
         i[2] < size_[2];
}

bool OccupancyGrid::occupied(const Index& i) const { return !in_bounds(i) || cells_[flat(i)] != 0; }

OccupancyGrid::Index OccupancyGrid::index_of(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d q = (p - origin_m_) / resolution_m_;
  return Index{static_cast<int>(std::floor(q.x())), static_cast<int>(std::floor(q.y())),
               static_cast<int>(std::floor(q.z()))};
}

Eigen::Vector3d OccupancyGrid::center_of(const Index& i) const {
  return origin_m_ + resolution_m_ * Eigen::Vector3d(i[0] + 0.5, i[1] + 0.5, i[2] + 0.5);
}

std::size_t OccupancyGrid::flat(const Index& i) const {
  return (static_cast<std::size_t>(i[2]) * static_cast<std::size_t>(size_[1]) +
          static_cast<std::size_t>(i[1])) *
             static_cast<std::size_t>(size_[0]) +
         static_cast<std::size_t>(i[0]);
}

std::size_t OccupancyGrid::occupied_count() const {
  return static_cast<std::size_t>(std::count(cells_.begin(), cells_.end(), std::uint8_t{1}));
}

}  // namespace dvpf::sim
