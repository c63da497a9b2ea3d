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

  /// The sample of a step from `from` to `to` under the action mix `beta`.
  static TransitionSample make(const Lattice& lattice, const State4& from, const Beta& beta,
                               const State4& to);
};

/// Builds teacher-forced samples from demonstrations (ground-truth beliefs are the memberships
/// of the observations; states outside the lattice are clamped and counted).
struct SampleSet {
  std::vector<TransitionSample> samples;
  std::size_t clamped_states = 0;
};
SampleSet make_transition_samples(const Lattice& lattice, const ActionBasis& basis,
                                  std::span<const Demonstration> demos);

/// The BP-RCNN training loss and its gradient with respect to every kernel tap:
///
///   L = sum_s (b'(s) - g(s))^2  +  moment_weight * |E_b'[s] - E_b[s] - d|^2
///
/// with b' = (sum_j beta_j T_j) * b the prediction, g the ground-truth belief and d the
/// observed displacement in cells. The first term is the paper's squared belief loss. On its
/// own it is biased for deterministic sub-cell motion (multilinear beliefs of a state moved
/// by 0.4 cell are not a kernel-shifted copy of the original's), and learns steps that are
/// far too short, worst on the slowest axis. The second term matches the first moment of the
/// prediction to the observed motion (memberships are mean preserving, so it is unbiased);
/// moment_weight = 0 gives the paper's loss.
class TransitionLoss {
 public:
  explicit TransitionLoss(const Lattice& lattice, double moment_weight = 0.0);
  /// Returns L; when dkernel is not null, ADDS dL/dT_j(k) into it.
  double evaluate(const TransitionModel& model, const TransitionSample& sample,
                  std::array<Kernel, kNumActions>* dkernel);

 private:
  Lattice lattice_;
  double moment_weight_;
  std::vector<double> scratch_;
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
Table1 evaluate_table1(const Lattice& lattice, const ActionBasis& basis,
                       const TransitionModel& model, std::span<const Demonstration> demos,
                       double min_speed_mps = 0.05);

}  // namespace dvpf::core
