// How the vehicle's executed velocity differs from its velocity command: the "velocity error
// model" a learned transition model should capture (issue 10), and the frozen disturbance
// conditions of the simulated transition-learning data.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "dvpf/sim/control_noise.hpp"
#include "dvpf/sim/flight_controller.hpp"

namespace dvpf::sim {

/// A command-path error, applied only while the controller tracks velocity commands
/// (FlightMode::kVelocity). The velocity set point the controller tracks is
///
///   v_sp = lag( g+ * max(c, 0) + g- * min(c, 0) + push_W_mps )        (per axis, x y z)
///
/// with c the commanded velocity, g+ / g- the response to a positive / negative command
/// component (actuator gain error when equal, direction-dependent drag when not), push a
/// steady drift the velocity loop does not reject (a fan's push) and lag a first-order low
/// pass of time constant lag_time_constant_s (0: none; history dependent, so a per-action
/// kernel cannot learn it). The yaw rate is not affected. The identity (all gains 1, no push,
/// no lag) changes nothing.
struct ResponseErrorParams {
  Eigen::Vector3d gain_positive = Eigen::Vector3d::Ones();
  Eigen::Vector3d gain_negative = Eigen::Vector3d::Ones();
  Eigen::Vector3d push_W_mps = Eigen::Vector3d::Zero();
  double lag_time_constant_s = 0.0;

  bool is_identity() const;
  /// Throws SimError naming the field: gains finite in [0.2, 2], push finite with |push| <= 1
  /// m/s per axis, lag finite in [0, 5] s.
  void validate() const;
};

/// The stateful filter of ResponseErrorParams (the lag remembers the last set point).
class ResponseError {
 public:
  explicit ResponseError(const ResponseErrorParams& params);
  /// The set point for command `command_W_mps` after dt_s (> 0) more seconds.
  Eigen::Vector3d apply(const Eigen::Vector3d& command_W_mps, double dt_s);
  /// Forgets the lag state (the next apply() starts from the unlagged set point).
  void reset();
  const ResponseErrorParams& params() const { return params_; }

 private:
  ResponseErrorParams params_;
  Eigen::Vector3d lagged_ = Eigen::Vector3d::Zero();
  bool primed_ = false;
};

/// A disturbance condition of the transition-learning data. The parameters are frozen (they
/// were fixed before the learner was tuned on them; docs in src/dvpf_sim/README.md):
///   clean          no disturbance
///   push           steady drift (0.25, -0.15, 0) m/s
///   gain           x responds with 0.7 of the command, z with 0.8 (both signs)
///   drag_asymmetry -x responds with 0.6, +y with 0.75 (the opposite directions with 1.0)
///   learnable      all of the above at once: g+ = (0.75, 0.75, 0.8), g- = (0.6, 1.0, 0.8),
///                  push (0.2, -0.1, 0) m/s
///   noise          zero-mean control noise: Ornstein-Uhlenbeck 0.3 m/s (z 0.15), 0.5 s
///   lag            the command reaches the velocity loop through a 0.4 s first-order lag
/// learnable conditions: push, gain, drag_asymmetry, learnable; not learnable by a per-action
/// kernel (only as spread): noise, lag.
struct DisturbanceCondition {
  std::string name;
  std::string description;
  bool learnable = false;
  ResponseErrorParams response;
  ControlNoiseParams noise;
};

/// The names above, in that order.
std::vector<std::string> disturbance_condition_names();
/// The condition of a name; nullopt for an unknown name.
std::optional<DisturbanceCondition> disturbance_condition(std::string_view name);

}  // namespace dvpf::sim
