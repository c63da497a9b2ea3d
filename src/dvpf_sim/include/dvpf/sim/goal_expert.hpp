// Goal-directed expert: plan a collision-free path to the goal sphere and track it with
// velocity commands (DVPF's actions).
#pragma once

#include <atomic>

#include "dvpf/sim/demonstration.hpp"
#include "dvpf/sim/path_planner.hpp"
#include "dvpf/sim/simulator.hpp"

namespace dvpf::sim {

struct GoalExpertParams {
  PlannerParams planner;
  double cruise_speed_mps = 0.6;
  double accel_mps2 = 0.6;
  /// Expert loop rate: rows of the demonstration.
  double rate_hz = 50.0;
  double position_gain_1ps = 1.5;
  /// The commanded velocity leads the reference by this much (velocity-loop lag).
  double lookahead_s = 0.2;
  /// Heading follows the direction of travel, turning at most this fast.
  double max_yaw_rate_radps = 1.0;
  double yaw_gain_1ps = 1.5;
  /// Done when the true position is this close to the goal centre after the trajectory ends.
  double goal_tolerance_m = 0.1;
  /// Recording continues this long after the goal is reached.
  double settle_s = 0.5;
  /// Hard cap on recorded rows.
  int max_steps = 1200;
  double max_command_speed_mps = 1.5;

  void validate() const;
};

/// Plans from the vehicle's current position to world().goal and flies there, recording the
/// demonstration. Returns nullopt when no path exists (or the world has no goal). The
/// vehicle should start hovering (SimulatorConfig::start_hovering).
std::optional<Demonstration> fly_to_goal(Simulator& sim, const GoalExpertParams& params,
                                         const std::atomic<bool>* stop = nullptr);

}  // namespace dvpf::sim
