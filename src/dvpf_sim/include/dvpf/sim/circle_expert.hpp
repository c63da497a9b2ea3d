// Circle expert, like the real mocap flights: take off, spiral out, N laps of a horizontal or
// vertical circle, spiral back in and land (or, with land_on_circle, hover and land where the
// laps end). It flies through velocity commands (DVPF's actions).
#pragma once

#include <atomic>

#include <Eigen/Core>

#include "dvpf/sim/demonstration.hpp"
#include "dvpf/sim/simulator.hpp"

namespace dvpf::sim {

enum class CirclePlane { kHorizontal, kVertical };
enum class YawMode { kTangent, kFixed };

struct CircleExpertParams {
  CirclePlane plane = CirclePlane::kHorizontal;
  /// Circle centre; its z is the flight altitude (horizontal) or the centre height (vertical).
  Eigen::Vector3d center_W_m{-0.1, -0.1, 0.77};
  double radius_m = 1.75;
  double speed_mps = 1.4;
  int laps = 2;
  /// Horizontal circles only: after the laps, hover and land on the circle where they end (as
  /// real flights often do) instead of spiralling back to the take-off point. Take-off and
  /// landing then do not share one column, where a stationary policy learned from the flight
  /// could not tell climbing from descending.
  bool land_on_circle = false;
  /// Clockwise seen from above (horizontal) or from -y rotated by plane_heading (vertical).
  bool clockwise = true;
  /// Vertical circles lie in the plane spanned by (cos h, sin h, 0) and world z.
  double plane_heading_rad = 0.0;
  /// kTangent faces along the path (+ yaw_offset_rad); vertical circles always use kFixed.
  YawMode yaw_mode = YawMode::kTangent;
  double yaw_offset_rad = 0.0;
  double fixed_yaw_rad = 0.0;
  /// Expert loop rate: rows of the demonstration.
  double rate_hz = 100.0;
  double climb_speed_mps = 0.5;
  double position_gain_1ps = 1.5;
  /// The commanded velocity leads the reference by this much, to make up for the lag of the
  /// vehicle's velocity loop (0 disables).
  double lookahead_s = 0.2;
  double yaw_gain_1ps = 2.0;
  double max_command_speed_mps = 2.0;

  /// Throws SimError naming the field when a value is invalid.
  void validate() const;
};

/// Reference pose of the circle flight at time t (relative to the flight start).
struct CircleReference {
  Eigen::Vector3d p_W_m;
  Eigen::Vector3d v_W_mps;
  double yaw_rad;  // unwrapped
  bool in_laps;
  bool done;  // past the descent
};

/// The analytic reference of a circle flight starting on the floor below the centre.
class CircleTrajectory {
 public:
  CircleTrajectory(const CircleExpertParams& params, double initial_yaw_rad);
  CircleReference at(double t_s) const;
  double duration_s() const { return t_end_; }
  /// Distance of a point from the ideal circle.
  double distance_to_circle_m(const Eigen::Vector3d& p_W_m) const;

 private:
  Eigen::Vector3d point(double radius, double theta) const;
  Eigen::Vector3d axis_a_, axis_b_;
  CircleExpertParams p_;
  double yaw0_;
  double omega_;
  double t_climb_, t_spiral_, t_laps_;
  double t_out_start_, t_laps_start_, t_in_start_, t_hover_end_, t_end_;
};

/// Flies the circle with `sim` (which must start resting on the floor below the centre) and
/// records it. Stops early and returns what it has when `stop` becomes true.
Demonstration fly_circle(Simulator& sim, const CircleExpertParams& params,
                         const std::atomic<bool>* stop = nullptr);

}  // namespace dvpf::sim
