// Transition-model metrics beside the baselines a sceptic would try (issue 10): the nominal
// model (each action moves along its axis at the commanded speed) and a least-squares linear
// velocity map, scored by Table 1's cosine, the expected-velocity RMSE, the log-likelihood of
// the observed next state and the filter's tracking error with thinned observations.
#pragma once

#include <cmath>
#include <cstddef>
#include <span>

#include <Eigen/Core>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/belief_filter.hpp"
#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/transition_learner.hpp"
#include "dvpf/core/transition_model.hpp"

namespace dvpf::core {

/// The kernel that moves a state by `offset_cells` (dx, dy, dz, dyaw) in expectation, the
/// "fractional shift": per axis a two-point distribution (stay with 1 - |o_a|, move one cell
/// towards sign(o_a) with |o_a|), multiplied over the four axes. |o_a| is clamped to 1 (a
/// 3x3x3x3 kernel moves at most one cell per step). The kernel is nonnegative, sums to 1 and
/// its expected offset is the clamped offset. Throws std::invalid_argument on a non-finite
/// offset.
Kernel fractional_shift_kernel(const Eigen::Vector4d& offset_cells);

/// Which steps of a demonstration are fitted and scored. A step whose action is near zero
/// (translational speed below min_speed_mps AND |yaw rate| below min_yaw_rate_radps) is
/// skipped, the rule the transition job trains with (io::DvpfConfig::min_speed_mps): the
/// vehicle resting on the floor tells nothing about the model. A step is "moving" when its
/// action's translational speed is at least moving_speed_mps (for `table1_moving`: hovers,
/// position-hold transits with a near-zero command, take-off spin-up are not moving).
///
/// A scored step is "steady" when its action has not changed (every component within
/// steady_tolerance, m/s or rad/s) over the steady_s before it: the vehicle's response to a
/// command change (its velocity loop, ~0.33 s in dvpf_sim) has settled, so what is left
/// between the command and the motion is what a per-action kernel can represent. The
/// transient after a change depends on the command's history, which no per-action model (nor
/// the linear map) sees; scores over steady steps separate that floor from the model's error.
struct StepRule {
  double min_speed_mps = 0.05;
  double min_yaw_rate_radps = 0.05;
  double moving_speed_mps = 0.2;
  double steady_s = 1.0;
  double steady_tolerance = 0.02;

  bool scored(const Velocity4& action) const {
    return action.head<3>().norm() >= min_speed_mps || std::abs(action[3]) >= min_yaw_rate_radps;
  }
  bool moving(const Velocity4& action) const { return action.head<3>().norm() >= moving_speed_mps; }
  /// Step t of `d` is scored and its action equals (within steady_tolerance) every action of
  /// the steady_s before it (so no step earlier than steady_s into the demonstration).
  bool steady(const Demonstration& d, std::size_t t) const;
};

/// The strongest simple baseline: an affine map from the action to the executed velocity,
/// v = W [a; 1] with W 4 x 5 (vx, vy, vz, yaw rate), least squares over the scored steps of
/// some demonstrations. Regularised towards the nominal map W0 = [I 0] by `ridge` times the
/// number of steps, so an axis that is never commanded keeps the nominal response instead of
/// an arbitrary one.
class LinearVelocityMap {
 public:
  using Matrix = Eigen::Matrix<double, 4, 5>;

  /// The nominal map v = a.
  LinearVelocityMap();
  explicit LinearVelocityMap(const Matrix& w);

  /// Throws std::invalid_argument when a demonstration is invalid or ridge is not finite and
  /// > 0. No scored step gives the nominal map.
  static LinearVelocityMap fit(std::span<const Demonstration> demos, const StepRule& rule = {},
                               double ridge = 1e-6);

  Velocity4 predict(const Velocity4& action) const;
  const Matrix& matrix() const { return w_; }

 private:
  Matrix w_;
};

/// A model under test: how it turns an action into the kernel of the filter's prediction step.
///  - learned: the BP-RCNN kernels blended by beta (exactly what the belief tracker does);
///  - nominal: the fractional shift at the commanded velocity (each basis action moves along
///    its axis at the commanded speed: what a user assumes without learning);
///  - linear: the fractional shift at LinearVelocityMap::predict(action).
class TransitionPredictor {
 public:
  enum class Kind { kLearned, kNominal, kLinear };

  /// `model` must outlive the predictor. `speed_scaled`: the model's kernels are speed scaled
  /// (DynamicsModel::speed_scaled).
  static TransitionPredictor learned(const TransitionModel& model, bool speed_scaled = false);
  static TransitionPredictor nominal();
  static TransitionPredictor linear(const LinearVelocityMap& map);

  Kind kind() const { return kind_; }
  /// The prediction kernel of `action` on `lattice` for a step of dt_s.
  Kernel kernel(const Lattice& lattice, const ActionBasis& basis, const Velocity4& action,
                double dt_s) const;

 private:
  TransitionPredictor() = default;
  Kind kind_ = Kind::kNominal;
  const TransitionModel* model_ = nullptr;
  bool speed_scaled_ = false;
  LinearVelocityMap map_;
};

struct TransitionMetricsOptions {
  StepRule steps;
  /// Table 1 skips steps whose executed or expected speed is below this (evaluate_table1).
  double table1_min_speed_mps = 0.05;
  /// Per-cell floor of the predicted belief in the log-likelihood, so a model that puts no
  /// mass where the vehicle went scores log(floor) instead of minus infinity.
  double likelihood_floor = 1e-4;
  /// Tracking: every drop_every-th observation is withheld from the filter (>= 2).
  int drop_every = 4;
  /// The filter's observation model in the tracking run.
  ObservationModel observation;

  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// The scores of one model on a set of demonstrations. Velocities are spatial (x, y, z) as in
/// the paper's Table 1; the expected velocity of a model is its kernel's expected offset times
/// cell / dt (ignoring the boundary fold).
struct TransitionScore {
  Table1 table1;         ///< every step (as evaluate_table1)
  Table1 table1_moving;  ///< steps whose action is moving (StepRule::moving)
  /// RMS of |q - v| over the scored steps, q expected and v executed velocity [m/s].
  double velocity_rmse_mps = 0.0;
  /// velocity_rmse_mps divided by the RMS executed speed over the same steps.
  double velocity_rmse_relative = 0.0;
  /// Mean over the scored steps of sum_i g_i log(max(b'_i, floor)), g the memberships of the
  /// observed next state and b' the prediction from the memberships of the current one [nats].
  double log_likelihood = 0.0;
  /// The filter run over every demonstration with the model in the prediction step and every
  /// drop_every-th observation withheld: mean distance [m] between the belief mean and the
  /// withheld observation (x, y, z), over the withheld steps.
  double tracking_error_m = 0.0;
  std::size_t samples = 0;         ///< scored steps (RMSE, log-likelihood)
  std::size_t tracking_steps = 0;  ///< withheld observations
  /// velocity_rmse_mps and log_likelihood over the steady steps only (StepRule::steady).
  double velocity_rmse_steady_mps = 0.0;
  double log_likelihood_steady = 0.0;
  std::size_t steady_samples = 0;
};

/// Scores one predictor. Deterministic. O(steps * support * 81). Throws std::invalid_argument
/// on an invalid demonstration or options.
TransitionScore score_transition_model(const Lattice& lattice, const ActionBasis& basis,
                                       const TransitionPredictor& predictor,
                                       std::span<const Demonstration> demos,
                                       const TransitionMetricsOptions& options = {});

/// The learned model beside both baselines on the same demonstrations.
struct TransitionComparison {
  TransitionScore learned;
  TransitionScore nominal;
  TransitionScore linear;
};
TransitionComparison compare_transition_models(const Lattice& lattice, const ActionBasis& basis,
                                               const TransitionModel& learned, bool speed_scaled,
                                               const LinearVelocityMap& linear,
                                               std::span<const Demonstration> demos,
                                               const TransitionMetricsOptions& options = {});

}  // namespace dvpf::core
