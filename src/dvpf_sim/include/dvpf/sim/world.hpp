// The arena: bounds, coloured obstacles, the red goal sphere and the fans.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dvpf/sim/wind_field.hpp"

namespace dvpf::sim {

struct Color {
  std::uint8_t r = 128;
  std::uint8_t g = 128;
  std::uint8_t b = 128;
  bool operator==(const Color&) const = default;
};

/// Axis-aligned box of the flyable volume. The floor is z = min_m.z.
struct ArenaBounds {
  Eigen::Vector3d min_m{-2.5, -2.5, 0.0};
  Eigen::Vector3d max_m{2.5, 2.5, 2.0};
};

/// Vertical cylinder with its axis at center_xy_m, from z_min_m to z_max_m.
struct Cylinder {
  Eigen::Vector2d center_xy_m = Eigen::Vector2d::Zero();
  double radius_m = 0.2;
  double z_min_m = 0.0;
  double z_max_m = 2.0;
  Color color{40, 90, 200};
};

/// Axis-aligned cuboid.
struct Cuboid {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_extent_m{0.2, 0.2, 0.5};
  Color color{60, 170, 60};
};

/// The goal: a red sphere. Not an obstacle.
struct GoalSphere {
  Eigen::Vector3d center_m{0.0, 0.0, 1.0};
  double radius_m = 0.1;
  Color color{255, 0, 0};
};

/// A ray hit: distance along the (unit) ray, surface colour, outward normal.
struct RayHit {
  double t_m = 0.0;
  Color color;
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
};

/// A world. Plain data plus geometric queries; all queries are O(number of obstacles).
struct World {
  std::string name = "world";
  ArenaBounds arena;
  std::vector<Cylinder> cylinders;
  std::vector<Cuboid> cuboids;
  std::optional<GoalSphere> goal;
  std::vector<Fan> fans;
  /// Optional start position for goal-directed flights.
  std::optional<Eigen::Vector3d> start_m;

  /// Throws SimError naming the offending element ("cylinders[2].radius_m: ...").
  void validate() const;

  /// Signed distance [m] from a point to the nearest obstacle surface (negative inside).
  /// +infinity when there are no obstacles.
  double obstacle_distance_m(const Eigen::Vector3d& p_W_m) const;
  /// True when a sphere of `radius_m` at p intersects an obstacle or leaves the arena
  /// (the floor excepted: touching the floor is landing, not a collision).
  bool in_collision(const Eigen::Vector3d& p_W_m, double radius_m) const;
  /// True when the segment a-b, swept by a sphere of `radius_m`, stays collision free
  /// (checked at steps of at most radius_m / 2, at least 1 cm).
  bool segment_free(const Eigen::Vector3d& a_W_m, const Eigen::Vector3d& b_W_m,
                    double radius_m) const;
  /// First intersection of the ray origin + t dir (dir unit) with the floor, an obstacle or
  /// the goal, for t in (0, max_t_m].
  std::optional<RayHit> raycast(const Eigen::Vector3d& origin_W_m, const Eigen::Vector3d& dir_W,
                                double max_t_m) const;
};

/// Ray-sphere intersection helper shared with the camera (nearest t > 0, or nullopt).
std::optional<double> ray_sphere(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                                 const Eigen::Vector3d& center, double radius);

}  // namespace dvpf::sim
