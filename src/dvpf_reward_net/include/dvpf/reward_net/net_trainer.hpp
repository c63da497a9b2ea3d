// Algorithm 1 with the reward network: per world VI with R from the network, the QMDP softmax
// over the belief along each demonstration, cross entropy against beta, and dL/dR fed into the
// network's backward pass: either with V held fixed (the paper's gradient) or the exact
// gradient through value iteration's fixed point (the tabular learner's kFixedPoint).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <vector>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/belief.hpp"
#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/transition_model.hpp"
#include "dvpf/core/value_iteration.hpp"
#include "dvpf/reward_net/reward_network.hpp"

namespace dvpf::reward_net {

/// One trained-on step: the belief of o_t (multilinear memberships) and beta(a_t).
struct NetSample {
  core::SparseBelief belief;
  core::Beta target{};
};

/// A world's features and its demonstrations' samples, grouped into trajectories (chunks).
struct TrainWorld {
  FeatureGrid features;
  std::vector<std::vector<NetSample>> chunks;
};

struct NetTrainOptions {
  /// How dL/dR reaches the network.
  /// kValueHeldFixed: the paper's Algorithm 1 (per trajectory, see chunk_steps).
  /// kFixedPoint: per world, one update from the exact gradient of the world's mean loss at the
  /// fixed point of value iteration (core::RewardTrainOptions::Gradient::kFixedPoint):
  /// forward_sweeps VI sweeps from the world's V with R from the network, g = dL/dQ over the
  /// world's samples, adjoint_sweeps iterations of lambda = gamma sum_a T_a^T (g_a + pi_a lambda)
  /// from the world's lambda (both warm-started across epochs), dL/dR = g + pi lambda, summed
  /// over yaw into the backward pass (fixed_point_gradient). Worlds shuffled per epoch.
  enum class Gradient { kValueHeldFixed, kFixedPoint };
  /// The default: on the Table 3 task the held-fixed gradient leaves a value sink metres from
  /// the goal (src/dvpf_reward_net/README.md).
  Gradient gradient = Gradient::kFixedPoint;
  /// kFixedPoint: VI sweeps per update (>= 1; solve() stops at vi.tolerance). The gradient is
  /// exact at the fixed point only: with 20 sweeps the synthetic-world test's training
  /// diverged after 58 epochs, with 100 it does not.
  int forward_sweeps = 100;
  int adjoint_sweeps = 100;  ///< kFixedPoint: adjoint iterations per update (>= 1)
  int epochs = 40;
  double learning_rate = 1e-2;  ///< Adam
  double weight_decay = 0.0;
  double temperature = 1.0;
  /// Delayed feedback: a demonstration is split into trajectories of at most chunk_steps
  /// steps; per trajectory one network forward, `sweeps_per_trajectory` Bellman sweeps with
  /// that R (from the world's V of its previous trajectory), the loss of its steps with V held
  /// fixed, one backward and one optimiser step.
  std::size_t chunk_steps = 64;
  int sweeps_per_trajectory = 1;
  /// Demonstration steps slower than this [m/s] are skipped.
  double min_speed_mps = 0.05;
  std::uint64_t seed = 1;
  RewardNetOptions net;
  core::ValueIterationOptions vi;
};

struct NetEpochReport {
  int epoch = 0;
  double mean_loss = 0.0;  ///< mean L_t over the epoch's steps, before each update
  std::size_t steps = 0;
  std::size_t trajectories = 0;
  double seconds = 0.0;
};

/// Builds the samples of a world's demonstrations (steps with speed >= min_speed_mps).
TrainWorld make_train_world(const core::Lattice& lattice, const core::ActionBasis& basis,
                            const FeatureGrid& features, std::span<const core::Demonstration> demos,
                            const NetTrainOptions& options);

/// Sum over samples of L_t = CE(beta_t, softmax(Q(b_t) / temperature)), Q action-major from a
/// ValueIteration. When grad4 is not empty (8 * cells) it receives += dL/dR(s, a) =
/// b_t(s) dL/dQ(b_t, a) (V held fixed), exactly the tabular learner's gradient.
double trajectory_loss(std::span<const float> q, std::size_t cells,
                       std::span<const NetSample> samples, double temperature,
                       std::span<double> grad4);

/// The mean of L_t over every sample of `chunks` under vi's current Q, and its gradient with
/// respect to R at the fixed point of value iteration (treating vi's V as the fixed point, exact
/// once it has converged), action-major 8 * N, into grad4 (overwritten):
///   dL/dR(s, a) = g(s, a) + pi(a | s) lambda(s),  g = dL/dQ at fixed V (trajectory_loss / n),
///   lambda = gamma sum_a T_a^T (g_a + pi_a lambda)   (core::ValueIteration::adjoint),
/// pi(a | s) = dV(s)/dQ(s, a): the softmax of the soft backup (vi.options().soft_temperature)
/// or the argmax of the hard one. `lambda` (one lattice array) is iterated adjoint_sweeps times
/// from its value on entry (warm start) and left there. Throws std::invalid_argument on a size
/// mismatch or adjoint_sweeps < 1.
double fixed_point_gradient(core::ValueIteration& vi,
                            std::span<const std::vector<NetSample>> chunks, double temperature,
                            std::span<float> lambda, int adjoint_sweeps, std::span<double> grad4);

/// Trains the network over many worlds (Algorithm 1). Deterministic for a seed (torch's
/// global generator is seeded in the constructor; LibTorch on 2 threads).
class RewardNetTrainer {
 public:
  RewardNetTrainer(const core::Lattice& lattice, const core::TransitionModel& model,
                   const NetTrainOptions& options, std::vector<TrainWorld> worlds);
  ~RewardNetTrainer();

  /// One epoch: every trajectory of every world (kValueHeldFixed) or one update per world
  /// (kFixedPoint; trajectories counts the worlds), in a seeded shuffled order.
  NetEpochReport train_epoch();
  std::vector<NetEpochReport> train(const std::function<void(const NetEpochReport&)>& progress,
                                    const std::function<bool()>& stop = {});
  /// Mean loss over every world's samples with R from the network and V = the world's V
  /// solved to convergence (no update).
  double evaluate_loss(int solve_sweeps);

  RewardNet& net() { return net_; }
  const std::vector<TrainWorld>& worlds() const { return worlds_; }

 private:
  core::Lattice lattice_;
  NetTrainOptions options_;
  std::vector<TrainWorld> worlds_;
  std::vector<std::vector<float>> values_;   // per world V
  std::vector<std::vector<float>> lambdas_;  // per world adjoint (kFixedPoint)
  NetEpochReport train_epoch_fixed_point();
  std::vector<torch::Tensor> inputs_;
  RewardNet net_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  core::ValueIteration vi_;
  std::uint64_t shuffle_state_;
  int epoch_ = 0;
};

/// R from the network for one world's features, solved with VI (max_sweeps), into `vi`.
void solve_with_network(RewardNet& net, const FeatureGrid& features, core::ValueIteration& vi,
                        int max_sweeps);

}  // namespace dvpf::reward_net
