// Inflated 3D occupancy grid of a world, for planning.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "dvpf/sim/world.hpp"

namespace dvpf::sim {

/// Cells of `resolution_m` over the arena; a cell is occupied when its centre lies within
/// `inflation_m` of an obstacle or of the arena walls/ceiling (the floor excepted).
/// Building costs O(cells * obstacles).
class OccupancyGrid {
 public:
  OccupancyGrid(const World& world, double resolution_m, double inflation_m);

  using Index = std::array<int, 3>;

  bool in_bounds(const Index& i) const;
  bool occupied(const Index& i) const;  // out of bounds counts as occupied
  Index index_of(const Eigen::Vector3d& p_W_m) const;
  Eigen::Vector3d center_of(const Index& i) const;
  std::size_t flat(const Index& i) const;
  const Index& size() const { return size_; }
  double resolution_m() const { return resolution_m_; }
  std::size_t occupied_count() const;

 private:
  Eigen::Vector3d origin_m_;
  double resolution_m_;
  Index size_;
  std::vector<std::uint8_t> cells_;
};

}  // namespace dvpf::sim
