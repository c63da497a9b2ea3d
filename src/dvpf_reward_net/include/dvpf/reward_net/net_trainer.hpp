// Algorithm 1 with the reward network: per world VI with R from the network, the QMDP softmax
// over the belief along each demonstration, cross entropy against beta, and dL/dR (V held
// fixed, the tabular learner's gradient) fed into the network's backward pass.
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
  int epochs = 10;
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

/// Trains the network over many worlds (Algorithm 1). Deterministic for a seed (torch's
/// global generator is seeded in the constructor; LibTorch on 2 threads).
class RewardNetTrainer {
 public:
  RewardNetTrainer(const core::Lattice& lattice, const core::TransitionModel& model,
                   const NetTrainOptions& options, std::vector<TrainWorld> worlds);
  ~RewardNetTrainer();

  /// One epoch: every trajectory of every world, in a seeded shuffled order.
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
  std::vector<std::vector<float>> values_;  // per world V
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
