// QMDP-RCNN backpropagation: inverse reinforcement learning of a tabular reward R(s, a) from
// demonstrations (the paper's Algorithm 1), for DVPF (soft targets) and the vanilla baseline.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/belief.hpp"
#include "dvpf/core/belief_filter.hpp"
#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/qmdp_policy.hpp"
#include "dvpf/core/step_selection.hpp"
#include "dvpf/core/transition_model.hpp"
#include "dvpf/core/value_iteration.hpp"

namespace dvpf::core {

/// One training step: the belief at o_t and the target action distribution.
struct RewardSample {
  SparseBelief belief;
  Beta target{};
};

/// A demonstration as the vanilla QMDP-RCNN sees it (discrete states, discrete actions): the
/// path of nearest lattice cells (nearest_cell_belief) of its states and the one-cell moves
/// between them.
///  - A step whose cells differ on several axes (or by several cells) is split into
///    single-axis one-cell moves in the order the continuous step crosses the cell boundaries
///    (ties: lowest action index), through the intermediate cells. Each move is one basis
///    action (+x .. -yaw; yaw the shorter way round the circle).
///  - Steps that stay in their cell add no move: the move out of a cell is the demonstration's
///    action there, whatever time it spent in it (a slow or hovering demonstrator).
///  - Short loops are erased (chronological loop erasure): when the path returns to a cell it
///    left and the cells visited in between span at most loop_max_m on every metric axis
///    (x, y, z), the loop is dropped, so the cell keeps only the move by which the path
///    finally leaves it. That removes the back-and-forth moves of a hover's position-hold
///    jitter (a 2-cycle for an argmax policy), not the laps of a circuit (loop_max_m below
///    its size). loop_max_m < 0: no erasure.
struct CellMove {
  std::size_t cell = 0;  ///< the cell the move starts from
  int action = 0;        ///< basis action index
  std::size_t step = 0;  ///< the demonstration step the move happens in
};
/// Precondition: d.validate() passes. The moves of the loop-erased path, in order.
std::vector<CellMove> discretise(const Lattice& lattice, const Demonstration& d, double loop_max_m);

/// Cross entropy L = -sum_j target_j log y_j with y = softmax(Q(b) / temperature), Q(b) from
/// belief_q. When dloss_dqb is not null it receives dL/dQ(b, a) = (y_a - target_a) / temperature.
/// The gradient into R with V held fixed is then dL/dR(s, a) = b(s) * dL/dQ(b, a).
double qmdp_loss(std::span<const float> q, std::size_t cells, const SparseBelief& belief,
                 const Beta& target, double temperature, ActionValues* dloss_dqb = nullptr);

struct RewardTrainOptions {
  /// kSoft: DVPF, target beta(a_t). kOneHot: one-hot of the dominant basis action of a_t.
  /// kCellMove: the vanilla QMDP-RCNN on the discretised demonstration: one sample per move
  /// of discretise(lattice, d, cell_move_loop_max_m) (belief: its cell; target: the one-hot
  /// of its action) whose step `steps` selects. Requires belief kNearestCell.
  enum class Target { kSoft, kOneHot, kCellMove };
  enum class Optimizer { kSgd, kRmsProp, kAdam };
  /// Teacher forcing: kMemberships uses b_t = memberships(o_t) (the paper's ground-truth
  /// belief); kFilter runs the BeliefFilter along each demonstration (predict with the blended
  /// kernel of beta_{t-1}, correct with o_t) and uses its corrected belief, truncated to cells
  /// with p >= belief_min_prob and renormalised. kNearestCell puts all mass on the nearest
  /// lattice cell of o_t (discrete states: the vanilla QMDP-RCNN). All are computed once (T is
  /// frozen).
  enum class BeliefSource { kMemberships, kFilter, kNearestCell };

  /// How dL/dR is computed.
  /// kValueHeldFixed: the paper's Algorithm 1: per-step updates with V held fixed within a
  /// chunk (the myopic gradient dL/dR(s, a) = b(s) dL/dQ(b, a)), one VI sweep per chunk.
  /// kFixedPoint: the exact gradient of the mean loss over all samples with respect to R at
  /// the fixed point of value iteration (implicit differentiation, the backward pass of the
  /// VI-RCNN): with g(s, a) = dL/dQ(s, a) at fixed V and pi(a | s) = dV(s)/dQ(s, a) (the
  /// softmax of the soft backup, or the argmax of the hard one),
  ///   dL/dR(s, a) = g(s, a) + pi(a | s) lambda(s),
  ///   lambda = gamma sum_a T_a^T (g_a + pi_a lambda)   (ValueIteration::adjoint),
  /// so it sees how R(s, a) moves V everywhere, unvisited cells included. Full batch: one
  /// update per epoch after forward_sweeps VI sweeps and adjoint_sweeps adjoint iterations,
  /// both warm-started from the previous epoch.
  enum class Gradient { kValueHeldFixed, kFixedPoint };

  Target target = Target::kSoft;
  /// kCellMove: discretise()'s loop_max_m.
  double cell_move_loop_max_m = 0.5;
  Gradient gradient = Gradient::kValueHeldFixed;
  int forward_sweeps = 10;  ///< kFixedPoint: VI sweeps before each update (>= 1)
  int adjoint_sweeps = 10;  ///< kFixedPoint: adjoint iterations per update (>= 1)
  /// kFixedPoint: the update of R(s, a) is the gradient of the summed loss (the sum of the
  /// per-step gradients of one held-fixed epoch) divided by (m(s) + visit_prior), m(s) the
  /// belief mass of all samples at s: a diagonal preconditioner (each visited state's
  /// cross-entropy curvature grows with m(s)), so a state's logits move by about
  /// learning_rate * (y - target) per epoch however often it was visited, and states no
  /// sample touches (moved only through V) by their summed gradient / visit_prior.
  /// 0: no preconditioning (the plain summed gradient).
  double visit_prior = 1.0;
  /// kFixedPoint: false updates R only at states some sample's belief touches (the exact
  /// gradient with respect to those rewards; R stays 0 elsewhere, so off the demonstrations
  /// the field follows V as with the held-fixed gradient). true: every state.
  bool update_unvisited = true;
  Optimizer optimizer = Optimizer::kAdam;
  BeliefSource belief = BeliefSource::kMemberships;
  double temperature = 1.0;
  double learning_rate = 0.05;
  double rms_decay = 0.9;  ///< RMSProp rho
  double adam_beta1 = 0.9;
  double adam_beta2 = 0.999;
  double epsilon = 1e-8;
  /// Decoupled weight decay (as AdamW): every entry a step touches also moves by
  /// -learning_rate * reward_decay * R(s, a). Bounds |R| and so the "reward farms" where a
  /// self-looping action accumulates R / (1 - gamma) in V. 0: none.
  double reward_decay = 0.0;
  /// Zero-mean reward per state: after every update, each touched state's R(s, .) (and Q(s, .)
  /// by the same amount) is shifted so that sum_a R(s, a) = 0. The shift does not change the
  /// softmax at s (the loss of a one-cell belief), but removes the per-state offset that
  /// per-entry optimiser moments (RMSProp, Adam) add where plain SGD would not (with SGD,
  /// sum_a dL/dR(s, a) = 0, so R stays zero-mean): heavily visited cells then cannot
  /// accumulate a positive reward that value iteration turns into a sink
  /// (V ~ R / (1 - gamma p_stay) through the kernels' stay mass).
  bool zero_mean_reward = false;
  /// The demonstration steps trained on (moving, above the floor, optionally the cruise phase
  /// only); see StepSelection. Defaults: every step with a nonzero action.
  StepSelection steps;
  int epochs = 20;
  /// Delayed feedback: each demonstration is split into consecutive "trajectories" of at most
  /// chunk_steps steps; one VI sweep runs after each. A 15,000-step demonstration at 128 steps
  /// gets 118 sweeps per epoch, so V follows R closely while R is learned.
  std::size_t chunk_steps = 128;
  bool shuffle_chunks = true;  ///< chunk order reshuffled every epoch (seeded)
  std::uint64_t seed = 1;
  /// After the last epoch, ValueIteration::solve(final_sweeps) propagates the reward
  /// (0: none). Uses vi.tolerance.
  int final_sweeps = 200;
  ValueIterationOptions vi;
  BeliefFilter::Options filter;
  double belief_min_prob = 1e-4;
};

struct RewardEpochReport {
  int epoch = 0;           ///< 1-based
  double mean_loss = 0.0;  ///< mean L_t over the epoch's steps (before each update)
  std::size_t steps = 0;
  std::size_t chunks = 0;
  double bellman_residual = 0.0;  ///< of the last sweep of the epoch
};

/// Trains R by per-step gradient descent on L_t (Algorithm 1) with V held fixed within a
/// trajectory: an update of R(s, a) also moves Q(s, a) by the same amount
/// (ValueIteration::add_reward), and one VI sweep after each trajectory propagates it into V.
/// Optimiser state is per (s, a); RMSProp and Adam update only the entries a step touches
/// (lazy, Adam's bias correction uses the global step count). Deterministic for a seed.
class RewardLearner {
 public:
  /// Throws std::invalid_argument on bad options (temperature, learning rate, epochs < 0,
  /// chunk_steps == 0, ...) or bad ValueIterationOptions.
  RewardLearner(const Lattice& lattice, const TransitionModel& model, const ActionBasis& basis,
                const RewardTrainOptions& options);

  /// Converts demonstrations into samples, grouped into trajectories (chunks). Validates them.
  void add_demonstrations(std::span<const Demonstration> demos);

  std::size_t num_samples() const;
  std::size_t num_chunks() const { return chunks_.size(); }
  const std::vector<std::vector<RewardSample>>& chunks() const { return chunks_; }

  /// One gradient step on one sample (Q(b), softmax, update of R and Q). Returns L before it.
  double step(const RewardSample& sample);
  /// One epoch over every chunk (one sweep after each chunk).
  RewardEpochReport train_epoch();
  /// options().epochs epochs, then the final propagation sweeps. `progress` (optional) is
  /// called after every epoch.
  std::vector<RewardEpochReport> train(
      const std::function<void(const RewardEpochReport&)>& progress = {});

  /// Mean loss over all samples under the current Q (no update).
  double mean_loss() const;

  /// The mean loss under the current Q and its gradient with respect to R (action-major,
  /// 8 * N) as RewardTrainOptions::Gradient::kFixedPoint defines it, treating the current V
  /// as the fixed point (exact once value iteration has converged). Runs adjoint_sweeps
  /// iterations of the adjoint from the current lambda (warm start across calls;
  /// reset_adjoint() zeroes it). Throws std::invalid_argument on a size mismatch or
  /// adjoint_sweeps < 1.
  double fixed_point_gradient(std::span<float> grad, int adjoint_sweeps);
  void reset_adjoint();
  /// lambda = dL/dV of the last fixed_point_gradient() (one lattice array).
  std::span<const float> adjoint_value() const { return lambda_; }

  ValueIteration& planner() { return vi_; }
  const ValueIteration& planner() const { return vi_; }
  const RewardTrainOptions& options() const { return options_; }
  const Lattice& lattice() const { return lattice_; }

 private:
  Lattice lattice_;
  TransitionModel model_;
  ActionBasis basis_;
  RewardTrainOptions options_;
  ValueIteration vi_;
  std::vector<std::vector<RewardSample>> chunks_;
  std::vector<double> m1_, m2_;  // optimiser moments per (s, a), action-major
  // kFixedPoint buffers: g and pi (8 * N), lambda (N), the gradient (8 * N).
  std::vector<float> g_, pi_, w_, lambda_, grad_;
  std::vector<float> visits_;  // belief mass of all samples per cell (kFixedPoint)
  /// Counts one optimiser step; its learning rate (Adam: with the bias correction).
  double next_step_rate();
  double update(std::size_t k, double g, double adam_lr);
  RewardEpochReport train_epoch_fixed_point();
  std::uint64_t step_count_ = 0;
  std::uint64_t shuffle_state_;
  int epoch_ = 0;
};

}  // namespace dvpf::core
