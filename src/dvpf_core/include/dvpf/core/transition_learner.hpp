// BP-RCNN backpropagation: learning the transition kernels from demonstrations.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/belief.hpp"
#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/transition_model.hpp"

namespace dvpf::core {

/// One teacher-forced training pair: the belief of o_t, the action mix, the belief of o_{t+1},
/// and the observed displacement o_{t+1} - o_t in cells (after clamping; yaw wrapped).
struct TransitionSample {
  SparseBelief from;
  Beta beta{};
  SparseBelief to;
  Eigen::Vector4d displacement_cells = Eigen::Vector4d::Zero();
  /// Speed fraction sigma in [0, 1] of a speed-scaled model (speed_scaled_kernel): the
  /// prediction is sigma * sum_j beta_j T_j + (1 - sigma) * identity. 1 for the paper's model.
  double speed = 1.0;

  /// The sample of a step from `from` to `to` under the action mix `beta`.
  static TransitionSample make(const Lattice& lattice, const State4& from, const Beta& beta,
                               const State4& to, double speed = 1.0);
};

/// The speed fraction of an action for a speed-scaled model: min(1, |a|_1 scaled), so a
/// command of one cell per step (ActionScale::from_lattice) or faster is a whole step.
double speed_fraction(const ActionBasis& basis, const Velocity4& action);

/// The prediction kernel of a speed-scaled model: sigma * blended + (1 - sigma) * identity.
/// The kernels T_j are then the response to a command of one cell per step along e_j, and a
/// slower command moves that fraction of it (the nominal model's "fractional shift"), so the
/// model is right about how far the vehicle moves at every commanded speed, not only at the
/// speed it was trained on. With the paper's model (not speed scaled) the expected motion of
/// an action does not depend on its speed at all.
Kernel speed_scaled_kernel(const Kernel& blended, double speed);

/// The kernel of the filter's prediction step for `action`: model.blend(beta(action)), speed
/// scaled when `speed_scaled`.
Kernel prediction_kernel(const TransitionModel& model, const ActionBasis& basis,
                         const Velocity4& action, bool speed_scaled);

/// Builds teacher-forced samples from demonstrations (ground-truth beliefs are the memberships
/// of the observations; states outside the lattice are clamped and counted).
struct SampleSet {
  std::vector<TransitionSample> samples;
  std::size_t clamped_states = 0;
};
/// `speed_scaled`: samples carry speed_fraction(action) (for a speed-scaled model).
SampleSet make_transition_samples(const Lattice& lattice, const ActionBasis& basis,
                                  std::span<const Demonstration> demos, bool speed_scaled = false);

/// The BP-RCNN training loss and its gradient with respect to every kernel tap:
///
///   L = sum_s (b'(s) - g(s))^2  +  moment_weight * |E_b'[s] - E_b[s] - d|^2
///       - likelihood_weight * sum_s g(s) log(b'(s) + likelihood_floor)
///
/// with b' = (sum_j beta_j T_j) * b the prediction, g the ground-truth belief and d the
/// observed displacement in cells. The first term is the paper's squared belief loss. On its
/// own it is biased for deterministic sub-cell motion (multilinear beliefs of a state moved
/// by 0.4 cell are not a kernel-shifted copy of the original's), and learns steps that are
/// far too short, worst on the slowest axis. The second term matches the first moment of the
/// prediction to the observed motion (memberships are mean preserving, so it is unbiased);
/// moment_weight = 0 gives the paper's loss. The third is the cross-entropy of the next
/// state's memberships under the predicted belief (the log-likelihood score_transition_model
/// reports, with a smooth floor instead of its max(b', floor) so the gradient never vanishes):
/// it trains the spread of the kernels, which the first two terms do not ask for.
class TransitionLoss {
 public:
  /// Throws std::invalid_argument when a weight is negative or not finite, or the floor is not
  /// finite and > 0.
  explicit TransitionLoss(const Lattice& lattice, double moment_weight = 0.0,
                          double likelihood_weight = 0.0, double likelihood_floor = 1e-4);
  /// Returns L; when dkernel is not null, ADDS dL/dT_j(k) into it.
  double evaluate(const TransitionModel& model, const TransitionSample& sample,
                  std::array<Kernel, kNumActions>* dkernel);

 private:
  Lattice lattice_;
  double moment_weight_;
  double likelihood_weight_;
  double likelihood_floor_;
  std::vector<double> scratch_;
  std::vector<double> dlik_;  ///< dL_likelihood/db'(s) on the support of g, zero elsewhere
  std::vector<std::uint8_t> flags_;
  std::vector<std::uint32_t> touched_;
};

struct TransitionTrainOptions {
  enum class Optimizer { kSgd, kAdam };
  Optimizer optimizer = Optimizer::kAdam;
  int epochs = 30;
  int batch_size = 64;
  double learning_rate = 0.05;
  /// Learning rate multiplied by this after every epoch (exponential schedule).
  double lr_decay = 0.93;
  std::uint64_t seed = 1;    ///< initial logits and sample shuffling
  double init_stddev = 0.1;  ///< random initial logits ~ N(0, init_stddev^2)
  /// Weight of the first-moment term of TransitionLoss (0: the paper's squared loss only).
  double moment_weight = 5.0;
  /// Weight of the cross-entropy (next-state log-likelihood) term of TransitionLoss (0: none).
  double likelihood_weight = 0.0;
  /// Learn a speed-scaled model (speed_scaled_kernel): the samples must carry their speed
  /// fraction (make_transition_samples(..., true)); the learner job does this. Not the paper.
  bool speed_scaled = false;
};

struct TransitionEpochReport {
  int epoch = 0;
  double mean_loss = 0.0;
  double learning_rate = 0.0;
};

/// Trains the kernels by minibatch SGD or Adam over shuffled samples (teacher forcing).
/// Deterministic for a given seed. `progress` (optional) is called after every epoch.
TransitionModel train_transition_model(
    const Lattice& lattice, std::span<const TransitionSample> samples,
    const TransitionTrainOptions& options,
    const std::function<void(const TransitionEpochReport&)>& progress = {});

/// Paper Table 1: cosine similarity between the expected velocity under the learned model,
/// q_t = sum_k offset_k * (sum_j beta_j T_j(k)) * cell / dt, and the executed velocity v_t,
/// per dominant basis action and across all samples. Spatial components (x, y, z) only, as in
/// the paper. Samples with |v_t| or |q_t| below min_speed_mps are skipped.
struct Table1 {
  std::array<double, kNumActions> cosine{};      ///< mean cosine per dominant action
  std::array<std::size_t, kNumActions> count{};  ///< samples per dominant action
  double all = 0.0;
  std::size_t samples = 0;
};
/// `speed_scaled`: the model's prediction kernel is speed scaled (a zero action then has no
/// expected motion and is skipped).
Table1 evaluate_table1(const Lattice& lattice, const ActionBasis& basis,
                       const TransitionModel& model, std::span<const Demonstration> demos,
                       double min_speed_mps = 0.05, bool speed_scaled = false);

}  // namespace dvpf::core
