// The reward-learning job behind `dvpf_learn reward` and the learner service's "learn reward":
// QMDP-RCNN inverse RL (the paper's Algorithm 1) of the DVPF policy (soft targets) and of the
// vanilla QMDP-RCNN baseline (one-hot targets, discrete states) on the same demonstrations and
// transition model, packed into one io::PolicyBundle (a DVPF-POLICY file). No argument parsing
// and no file access here, so tests and the service run the job directly.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <ostream>
#include <span>
#include <vector>

#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/qmdp_policy.hpp"
#include "dvpf/core/reward_learner.hpp"
#include "dvpf/core/step_selection.hpp"
#include "dvpf/core/transition_model.hpp"
#include "dvpf/core/vehicle_limits.hpp"
#include "dvpf/io/policy_file.hpp"

namespace dvpf::learner {

struct RewardJobOptions {
  /// Training of both policies. The DVPF run uses it as given (its target and belief source
  /// included); the vanilla run overrides target = kOneHot and belief = kNearestCell (the
  /// paper's discrete baseline). train.temperature is also the run-time softmax temperature.
  core::RewardTrainOptions train = default_train_options();
  /// Run-time options stored in the policy (policy.temperature is replaced by
  /// train.temperature, so training and run time agree). Default: default_policy_options().
  core::PolicyOptions policy = default_policy_options();
  /// core::SpeedModel prior weight (fitted on the demonstrations, hover steps left out with
  /// train.steps).
  double speed_prior_weight = 1.0;
  /// The vehicle's limits (0: none). When set, the speed model is fitted on the demonstrated
  /// actions shaped to them (core::shape_to_limits, the planner's rule), so the learned field
  /// asks for speeds the vehicle can fly; the reward (directions) is learned as before. They
  /// are also the policy's core::PolicyOptions::limits (stored in the policy file): every
  /// command of the field is shaped to them, a hard bound (policy.limits is replaced).
  core::VehicleLimits vehicle_limits;
  /// The vanilla run's target: kCellMove (default: the moves of the discretised
  /// demonstration, core::cell_move_targets) or kOneHot (the dominant basis action of a_t).
  core::RewardTrainOptions::Target vanilla_target = core::RewardTrainOptions::Target::kCellMove;
  /// The steps the vanilla run trains on. Unset: train.steps, except that with kCellMove the
  /// hover and altitude filters (min_window_speed_mps, min_altitude_m) are off (the
  /// discretisation handles hovers and the floor; the cruise band and skip_landing apply).
  std::optional<core::StepSelection> vanilla_steps;
  /// kCellMove: the loops of the discretised demonstration erased (core::discretise).
  double vanilla_loop_max_m = 0.5;

  /// The defaults of dvpf_learn reward: 20 epochs, gamma 0.9, plain SGD at 0.05, 128-step
  /// chunks, teacher-forced memberships, seed 1; moving steps only (net speed >= 0.2 m/s over
  /// 1 s, z >= 0.3 m). The core's RewardTrainOptions defaults are the paper's plain setting
  /// (Adam, gamma 0.95, every step); these are what works on real flights with take-off,
  /// hovers and landing (docs/ARCHITECTURE.md, "Table 2").
  static core::RewardTrainOptions default_train_options();
  /// core::PolicyOptions with vanilla_scaled_speed = 0: the vanilla command flies at the
  /// demonstrations' mean speed (the speed model's global mean, about 1.2 m/s on the real
  /// flights) rather than one lattice cell per step (2.4 m/s on the default lattice).
  static core::PolicyOptions default_policy_options();
};

/// Which policy a progress report is about.
using RewardProgress = std::function<void(core::PolicyKind kind, const core::RewardEpochReport&)>;

/// How much of the demonstrations (the steps the speed model is fitted on) exceeded the
/// vehicle limits.
struct LimitReport {
  std::size_t steps = 0;        ///< selected steps (as the speed model's)
  std::size_t over_limits = 0;  ///< of those: over any limit
  std::size_t over_xy = 0;      ///< over the horizontal speed limit
  std::size_t over_z = 0;       ///< over the vertical speed limit
  std::size_t over_yaw_rate = 0;
  double max_xy_mps = 0.0;  ///< largest demonstrated |(vx, vy)|, |vz|, |yaw rate| on those steps
  double max_z_mps = 0.0;
  double max_yaw_rate_radps = 0.0;
  double fraction_over() const {
    return steps > 0 ? static_cast<double>(over_limits) / static_cast<double>(steps) : 0.0;
  }
};

/// The LimitReport of `demos` against `limits`, on the steps `selection` keeps.
LimitReport check_demo_limits(std::span<const core::Demonstration> demos,
                              const core::ActionBasis& basis, const core::StepSelection& selection,
                              const core::VehicleLimits& limits);

struct RewardJobResult {
  io::PolicyBundle policy;
  std::vector<core::RewardEpochReport> dvpf_epochs;
  std::vector<core::RewardEpochReport> vanilla_epochs;
  double dvpf_final_loss = 0.0;     ///< mean loss over all samples after training
  double vanilla_final_loss = 0.0;  ///< same for the vanilla policy (its one-hot targets)
  std::size_t dvpf_samples = 0;     ///< training steps (hover steps skipped)
  std::size_t vanilla_samples = 0;
  std::size_t demonstrations = 0;
  LimitReport limits;  ///< of the demonstrations against options.vehicle_limits
};

/// Trains DVPF, then vanilla, on `demos` (resampled to model.dt_s) with `model` frozen.
/// `progress` is called after every epoch of each; it may throw to abort (e.g.
/// io::StopRequested). Throws std::invalid_argument when a demonstration's dt_s differs from
/// model.dt_s (naming both), no demonstration has a usable step, or options are bad.
RewardJobResult learn_rewards(std::span<const core::Demonstration> demos,
                              const core::DynamicsModel& model, const RewardJobOptions& options,
                              const RewardProgress& progress = {});

/// Throws std::invalid_argument when a demonstration's dt_s differs from dt_s.
void check_demo_steps(std::span<const core::Demonstration> demos, double dt_s);

/// The metrics JSON of the reward job:
///   {"dvpf": {"final_loss": x, "samples": n, "epoch_loss": [x, ...]},
///    "vanilla": {...same...}, "demonstrations": n, "epochs": n, "seed": n,
///    "temperature": x, "gamma": x, "learning_rate": x, "dt_s": x, "lattice": {...},
///    "vehicle_limits": {"max_speed_xy_mps": x, "max_speed_z_mps": x, "max_yaw_rate_radps": x,
///      "max_accel_mps2": x, "steps": n, "over_limits": n, "fraction_over": x, "over_xy": n,
///      "over_z": n, "over_yaw_rate": n, "max_xy_mps": x, "max_z_mps": x,
///      "max_yaw_rate_radps_seen": x}}
void write_reward_metrics_json(std::ostream& out, const RewardJobResult& result,
                               const RewardJobOptions& options);

}  // namespace dvpf::learner
