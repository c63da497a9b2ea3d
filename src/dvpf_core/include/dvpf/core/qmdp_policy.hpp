// QMDP action selection and vector policy fields: belief-space Q, softmax action memberships,
// the speed model, and the velocity commands of DVPF and of the vanilla QMDP-RCNN baseline.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/belief.hpp"
#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/step_selection.hpp"
#include "dvpf/core/vehicle_limits.hpp"

namespace dvpf::core {

/// Q values of the 8 basis actions.
using ActionValues = std::array<double, kNumActions>;

/// QMDP: Q(b, a) = sum_s b(s) Q(s, a), with q action-major (element (s, a) at a * cells + s,
/// as ValueIteration stores it). O(|support| * 8). Precondition: every index < cells and
/// q.size() == 8 * cells (checked; throws std::invalid_argument).
ActionValues belief_q(std::span<const float> q, std::size_t cells, const SparseBelief& belief);

/// y_j = exp(q_j / temperature) / sum_k exp(q_k / temperature), computed max-subtracted (no
/// overflow). Throws std::invalid_argument unless temperature is finite and > 0.
Beta softmax(const ActionValues& q, double temperature);

/// The one-hot membership of action j.
Beta one_hot(int action);

/// The discrete-state belief of the vanilla QMDP-RCNN: all mass on the corner with the largest
/// membership of s (the nearest lattice point; lowest index on ties).
SparseBelief nearest_cell_belief(const Lattice& lattice, const State4& s);

/// Demonstrated speed near a state: the scaled L1 speed |a_s|_1 of ActionBasis (one unit = one
/// lattice cell per filter step on every axis with ActionScale::from_lattice), so that
/// ActionBasis::velocity(beta, speed) reproduces a demonstrated velocity from its beta.
///
/// Fit: every demonstration step t adds its speed with the memberships alpha_i of o_t to the
/// 16 corner cells: weight[i] += alpha_i, weighted_speed[i] += alpha_i * speed_t.
/// Query at s with memberships alpha_i (a shrinkage mean towards the global mean):
///   speed(s) = (sum_i alpha_i weighted_speed[i] + prior_weight * global_mean)
///            / (sum_i alpha_i weight[i] + prior_weight).
/// Far from the demonstrations it is the global mean speed; on well-visited cells the local one.
class SpeedModel {
 public:
  /// An empty model (global mean 0) on a lattice.
  explicit SpeedModel(const Lattice& lattice, double prior_weight = 1.0);

  /// Throws std::invalid_argument on a bad demonstration, a bad selection or
  /// prior_weight <= 0. Only the selected steps count (hover and rest are left out); use the
  /// selection the reward was learned with (RewardTrainOptions::steps).
  static SpeedModel fit(const Lattice& lattice, const ActionBasis& basis,
                        std::span<const Demonstration> demos, double prior_weight = 1.0,
                        const StepSelection& selection = {});
  /// From stored parts (policy files). Throws std::invalid_argument on size mismatch,
  /// negative or non-finite entries, or prior_weight <= 0.
  static SpeedModel from_parts(const Lattice& lattice, std::vector<double> weight,
                               std::vector<double> weighted_speed, double global_mean,
                               double prior_weight);

  /// Scaled L1 speed at s (>= 0).
  double scaled_speed(const State4& s) const;
  double global_mean() const { return global_mean_; }
  double prior_weight() const { return prior_weight_; }
  const std::vector<double>& weight() const { return weight_; }
  const std::vector<double>& weighted_speed() const { return weighted_speed_; }
  const Lattice& lattice() const { return lattice_; }

 private:
  Lattice lattice_;
  double prior_weight_;
  double global_mean_ = 0.0;
  std::vector<double> weight_;
  std::vector<double> weighted_speed_;
};

/// Something that turns an observed state into a velocity command (a policy for rollouts).
class VelocityPolicy {
 public:
  virtual ~VelocityPolicy() = default;
  /// Called at the start of each rollout.
  virtual void reset(const State4& /*start*/) {}
  /// The velocity command (vx_mps, vy_mps, vz_mps, yaw_rate_radps) at the observed state.
  virtual Velocity4 command(const State4& observed) = 0;
};

/// How a field turns Q values into a command.
enum class PolicyKind {
  /// DVPF: y = softmax(Q(b) / temperature), direction d = sum_j y_j e_j (scaled axes),
  /// command = ActionBasis::velocity(d / |d|_1, speed(s)) (or d * speed(s) without
  /// normalise_direction); |d|_1 below min_direction_l1 (no preferred direction) gives zero.
  kDvpf,
  /// Vanilla QMDP-RCNN (discrete states and actions): b = nearest_cell_belief(s) (unless
  /// PolicyOptions::vanilla_nearest_cell is false), argmax_a Q(b, a) and the unit basis
  /// velocity e_a at the nominal speed PolicyOptions::vanilla_scaled_speed (default 1: the
  /// ActionScale nominal speed, one lattice cell per step with ActionScale::from_lattice;
  /// dvpf_learn reward stores 0: the demonstrations' mean speed).
  kVanilla,
};

struct PolicyOptions {
  double temperature = 1.0;
  double min_direction_l1 = 1e-3;
  /// DVPF only: true commands d / |d|_1 at the model speed; false commands d itself at the
  /// model speed (slower where the field is uncertain, |d|_1 < 1).
  bool normalise_direction = true;
  /// Scaled L1 speed of the vanilla command; <= 0 uses the speed model's global mean (the
  /// demonstrations' mean speed) instead of the nominal speed.
  double vanilla_scaled_speed = 1.0;
  /// Vanilla only: the belief of a state is its nearest lattice cell (discrete states, as in
  /// the paper's baseline); false uses the multilinear memberships like DVPF.
  bool vanilla_nearest_cell = true;
  /// The vehicle's speed and yaw-rate limits (both kinds; all zero: none). Every command is
  /// shaped by core::shape_to_limits (rules 1 and 2 of vehicle_limits.hpp: translation scaled
  /// with its direction kept, yaw rate clamped on its own), so the field never asks for more
  /// than the vehicle can fly: a hard bound, where the speed model fitted on shaped
  /// demonstrations is only a cell mean mixed over directions. The acceleration limit is not
  /// applied (a field has no previous command); the planner applies it.
  VehicleLimits limits;
};

/// A vector policy field over the continuous state space, from Q values on the lattice.
/// The belief of a continuous state is its multilinear memberships (alpha_i = p(s_i | s)).
class VectorPolicyField : public VelocityPolicy {
 public:
  /// q: action-major Q (8 * lattice.size()). Throws std::invalid_argument on a size mismatch,
  /// a speed model on another lattice, a non-finite Q or bad options (limits included).
  VectorPolicyField(const Lattice& lattice, const ActionBasis& basis, std::vector<float> q,
                    SpeedModel speed, PolicyKind kind, const PolicyOptions& options = {});

  PolicyKind kind() const { return kind_; }
  const PolicyOptions& options() const { return options_; }
  const Lattice& lattice() const { return lattice_; }
  std::span<const float> q() const { return q_; }

  /// Q(b(s), a) with b(s) the memberships of s.
  ActionValues belief_values(const State4& s) const;
  /// y(s) = softmax(Q(b(s)) / temperature).
  Beta action_probabilities(const State4& s) const;
  /// The vector policy field pi(s) = sum_j y_j(s) e_j, in scaled axes (x, y, z, yaw).
  Eigen::Vector4d field(const State4& s) const;
  /// The command for a belief (e.g. from a BeliefFilter); speed from the belief's mean state.
  Velocity4 command(const SparseBelief& belief) const;
  /// The command at a continuous state: its memberships as the belief (DVPF), or its nearest
  /// cell (vanilla with vanilla_nearest_cell).
  Velocity4 command(const State4& observed) override;

 private:
  Velocity4 command_from_values(const ActionValues& values, const State4& s) const;
  Velocity4 unshaped_command(const ActionValues& values, const State4& s) const;

  Lattice lattice_;
  ActionBasis basis_;
  std::vector<float> q_;
  SpeedModel speed_;
  PolicyKind kind_;
  PolicyOptions options_;
};

}  // namespace dvpf::core
