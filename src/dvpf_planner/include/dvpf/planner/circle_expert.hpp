// The circle expert of the planner: dvpf_sim's analytic circle reference (CircleTrajectory:
// climb, spiral out, laps, spiral in, land) tracked with a velocity controller, as
// dvpf::sim::fly_circle does, but driven by observations and time arguments (no simulator).
//
// The interface uses plain arrays so that the planner's headers expose neither dvpf_sim nor
// its types (only circle_expert.cpp sees dvpf_sim); the reference itself is dvpf_sim's, not a
// second implementation.
#pragma once

#include <array>
#include <memory>

namespace dvpf::planner {

struct CircleExpertOptions {
  bool vertical = false;  ///< vertical circle (plane through world z) instead of horizontal
  std::array<double, 3> center_m{-0.1, -0.1, 0.77};
  double radius_m = 1.75;
  double speed_mps = 1.4;
  int laps = 2;
  bool clockwise = true;
  bool tangent_yaw = true;  ///< face along the path (horizontal only); else fixed_yaw_rad
  double fixed_yaw_rad = 0.0;
  double climb_speed_mps = 0.5;
  double position_gain_1ps = 1.5;
  double lookahead_s = 0.2;
  double yaw_gain_1ps = 2.0;
  double max_speed_mps = 2.0;
  /// Start above the centre at flight altitude (the vehicle is already hovering) instead of on
  /// the floor below it.
  bool skip_takeoff = true;
  /// After the laps: spiral in and land (true) or spiral in and hover above the centre.
  bool land_at_end = true;
};

struct ExpertCommand {
  std::array<double, 4> velocity{};  ///< vx_mps, vy_mps, vz_mps, yaw_rate_radps (world)
  std::array<double, 3> reference_m{};
  bool in_laps = false;
  bool done = false;  ///< past the end of the flight: zero velocity
};

class CircleExpert {
 public:
  /// Throws std::invalid_argument naming the field for bad options.
  CircleExpert(const CircleExpertOptions& options, double initial_yaw_rad);
  ~CircleExpert();
  CircleExpert(CircleExpert&&) noexcept;
  CircleExpert& operator=(CircleExpert&&) noexcept;

  /// The command at flight time t_s (>= 0, since the expert started) for the observed state
  /// (x_m, y_m, z_m, yaw_rad).
  ExpertCommand command(double t_s, const std::array<double, 4>& observed) const;
  /// Flight duration from the expert's start.
  double duration_s() const;
  /// Distance of a point from the ideal circle.
  double distance_to_circle_m(const std::array<double, 3>& p_m) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dvpf::planner
