// Collision-free paths: A* on an inflated occupancy grid, shortcut and smoothed, and a
// time-parameterised trajectory along the result.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dvpf/sim/occupancy_grid.hpp"
#include "dvpf/sim/world.hpp"

namespace dvpf::sim {

struct PlannerParams {
  double resolution_m = 0.1;
  /// Grid inflation: vehicle radius plus a safety margin.
  double inflation_m = 0.35;
  /// Clearance the smoothed path must keep from obstacles (checked against the world).
  double check_radius_m = 0.3;
  int smoothing_iterations = 3;
};

/// A* (26-connected, Euclidean costs and heuristic) from start to goal on the grid. Returns
/// cell centres with the exact start and goal at the ends, or nullopt when either end is
/// occupied or no path exists. O(cells log cells).
std::optional<std::vector<Eigen::Vector3d>> astar(const OccupancyGrid& grid,
                                                  const Eigen::Vector3d& start_W_m,
                                                  const Eigen::Vector3d& goal_W_m);

/// Plans, removes redundant waypoints by line-of-sight shortcuts, and rounds corners by
/// Chaikin corner cutting where the rounded path stays `check_radius_m` clear.
std::optional<std::vector<Eigen::Vector3d>> plan_path(const World& world,
                                                      const Eigen::Vector3d& start_W_m,
                                                      const Eigen::Vector3d& goal_W_m,
                                                      const PlannerParams& params);

/// Constant-speed motion along a polyline with trapezoidal acceleration at both ends.
class PolylineTrajectory {
 public:
  /// Preconditions: at least two points, speed_mps > 0, accel_mps2 > 0 (throws SimError).
  PolylineTrajectory(std::vector<Eigen::Vector3d> points, double speed_mps, double accel_mps2);

  double duration_s() const { return duration_s_; }
  double length_m() const { return length_m_; }
  /// Position and velocity at time t (clamped to [0, duration]).
  void sample(double t_s, Eigen::Vector3d& p_W_m, Eigen::Vector3d& v_W_mps) const;

 private:
  double arc_length_at(double t_s, double& speed) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<double> cumulative_m_;
  double length_m_ = 0.0;
  double speed_mps_;
  double accel_mps2_;
  double ramp_s_ = 0.0;
  double duration_s_ = 0.0;
};

}  // namespace dvpf::sim
