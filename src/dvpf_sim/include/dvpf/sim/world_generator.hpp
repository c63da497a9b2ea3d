// Seeded random obstacle worlds with a start and a goal.
#pragma once

#include <cstdint>

#include "dvpf/sim/world.hpp"

namespace dvpf::sim {

struct WorldGeneratorParams {
  ArenaBounds arena;
  int min_cylinders = 2;
  int max_cylinders = 5;
  int min_cuboids = 0;
  int max_cuboids = 3;
  double min_radius_m = 0.15;
  double max_radius_m = 0.35;
  /// Free space kept around the start and the goal.
  double clearance_m = 0.6;
  /// Minimum horizontal distance from start to goal.
  double min_start_goal_distance_m = 2.5;
  double min_altitude_m = 0.6;
  double max_altitude_m = 1.4;
  double goal_radius_m = 0.1;
};

/// Returns a world with obstacles, `start_m` and a red `goal`, the same for the same seed.
/// Start and goal keep `clearance_m` from every obstacle and from the arena walls. A path
/// between them is not guaranteed (plan one and draw another seed when none exists).
World generate_world(const WorldGeneratorParams& params, std::uint64_t seed);

}  // namespace dvpf::sim
