#include "dvpf/reward_net/net_trainer.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "dvpf/core/qmdp_policy.hpp"
#include "dvpf/core/reward_learner.hpp"

namespace dvpf::reward_net {

TrainWorld make_train_world(const core::Lattice& lattice, const core::ActionBasis& basis,
                            const FeatureGrid& features, std::span<const core::Demonstration> demos,
                            const NetTrainOptions& options) {
  if (options.chunk_steps == 0) throw std::invalid_argument("chunk_steps must be >= 1");
  TrainWorld w;
  w.features = features;
  for (const auto& d : demos) {
    d.validate();
    std::vector<NetSample> chunk;
    for (std::size_t t = 0; t < d.steps(); ++t) {
      if (d.action[t].head<3>().norm() < options.min_speed_mps) continue;
      NetSample s;
      s.belief = core::SparseBelief::from_memberships(lattice.memberships(d.state[t]));
      s.target = basis.beta(d.action[t]);
      chunk.push_back(std::move(s));
      if (chunk.size() == options.chunk_steps) {
        w.chunks.push_back(std::move(chunk));
        chunk.clear();
      }
    }
    if (!chunk.empty()) w.chunks.push_back(std::move(chunk));
  }
  return w;
}

double trajectory_loss(std::span<const float> q, std::size_t cells,
                       std::span<const NetSample> samples, double temperature,
                       std::span<double> grad4) {
  double loss = 0.0;
  for (const auto& s : samples) {
    core::ActionValues dq{};
    loss +=
        core::qmdp_loss(q, cells, s.belief, s.target, temperature, grad4.empty() ? nullptr : &dq);
    if (grad4.empty()) continue;
    for (std::size_t i = 0; i < s.belief.size(); ++i) {
      const double b = s.belief.prob[i];
      for (int a = 0; a < core::kNumActions; ++a) {
        grad4[static_cast<std::size_t>(a) * cells + s.belief.index[i]] +=
            b * dq[static_cast<std::size_t>(a)];
      }
    }
  }
  return loss;
}

double fixed_point_gradient(core::ValueIteration& vi,
                            std::span<const std::vector<NetSample>> chunks, double temperature,
                            std::span<float> lambda, int adjoint_sweeps, std::span<double> grad4) {
  const std::size_t n = vi.lattice().size();
  constexpr auto kA = static_cast<std::size_t>(core::kNumActions);
  if (grad4.size() != kA * n || lambda.size() != n) {
    throw std::invalid_argument("fixed_point_gradient: grad4 has " + std::to_string(grad4.size()) +
                                " entries (want " + std::to_string(kA * n) + "), lambda " +
                                std::to_string(lambda.size()) + " (want " + std::to_string(n) +
                                ")");
  }
  if (adjoint_sweeps < 1) {
    throw std::invalid_argument("fixed_point_gradient: adjoint_sweeps " +
                                std::to_string(adjoint_sweeps) + " < 1");
  }
  // g = dL/dQ with V fixed, for the mean loss over every sample.
  std::fill(grad4.begin(), grad4.end(), 0.0);
  const std::span<const float> q = vi.q();
  double loss = 0.0;
  std::size_t samples = 0;
  for (const auto& chunk : chunks) {
    loss += trajectory_loss(q, n, chunk, temperature, grad4);
    samples += chunk.size();
  }
  if (samples == 0) return 0.0;
  const double inv = 1.0 / static_cast<double>(samples);
  for (auto& g : grad4) g *= inv;
  // pi(a | s) = dV(s) / dQ(s, a) of the backup (the tabular learner's rule).
  std::vector<float> pi(kA * n);
  const double tau = vi.options().soft_temperature;
  for (std::size_t s = 0; s < n; ++s) {
    float m = q[s];
    std::size_t best = 0;
    for (std::size_t a = 1; a < kA; ++a) {
      if (q[a * n + s] > m) {
        m = q[a * n + s];
        best = a;
      }
    }
    if (tau > 0.0) {
      std::array<double, core::kNumActions> e{};
      double sum = 0.0;
      for (std::size_t a = 0; a < kA; ++a) {
        e[a] = std::exp(static_cast<double>(q[a * n + s] - m) / tau);
        sum += e[a];
      }
      for (std::size_t a = 0; a < kA; ++a) pi[a * n + s] = static_cast<float>(e[a] / sum);
    } else {
      for (std::size_t a = 0; a < kA; ++a) pi[a * n + s] = a == best ? 1.0F : 0.0F;
    }
  }
  // lambda = gamma sum_a T_a^T (g_a + pi_a lambda), iterated from the caller's lambda.
  std::vector<float> w(kA * n);
  for (int it = 0; it < adjoint_sweeps; ++it) {
    for (std::size_t k = 0; k < kA * n; ++k)
      w[k] = static_cast<float>(grad4[k] + static_cast<double>(pi[k] * lambda[k % n]));
    vi.adjoint(w, lambda);
  }
  for (std::size_t k = 0; k < kA * n; ++k)
    grad4[k] += static_cast<double>(pi[k]) * static_cast<double>(lambda[k % n]);
  return loss * inv;
}

void solve_with_network(RewardNet& net, const FeatureGrid& features, core::ValueIteration& vi,
                        int max_sweeps) {
  torch::NoGradGuard no_grad;
  const auto r3 = net->forward(features_tensor(features));
  vi.reset();
  broadcast_reward(r3, vi.lattice(), vi.reward());
  vi.solve(max_sweeps);
}

RewardNetTrainer::RewardNetTrainer(const core::Lattice& lattice, const core::TransitionModel& model,
                                   const NetTrainOptions& options, std::vector<TrainWorld> worlds)
    : lattice_(lattice),
      options_(options),
      worlds_(std::move(worlds)),
      net_(nullptr),
      vi_(lattice, model, options.vi),
      shuffle_state_(options.seed) {
  if (options_.epochs < 0 || !(options_.learning_rate > 0.0) || !(options_.temperature > 0.0) ||
      options_.sweeps_per_trajectory < 1 || options_.forward_sweeps < 1 ||
      options_.adjoint_sweeps < 1) {
    throw std::invalid_argument(
        "NetTrainOptions: epochs >= 0, learning_rate > 0, temperature > 0, "
        "sweeps_per_trajectory >= 1, forward_sweeps >= 1 and adjoint_sweeps >= 1 are required");
  }
  torch::manual_seed(options_.seed);
  net_ = RewardNet(options_.net);
  optimizer_ = std::make_unique<torch::optim::Adam>(
      net_->parameters(),
      torch::optim::AdamOptions(options_.learning_rate).weight_decay(options_.weight_decay));
  for (const auto& w : worlds_) {
    if (static_cast<std::size_t>(w.features.nx) != static_cast<std::size_t>(lattice.nx()) ||
        w.features.ny != lattice.ny() || w.features.nz != lattice.nz()) {
      throw std::invalid_argument("RewardNetTrainer: a world's features are not on the lattice");
    }
    values_.emplace_back(lattice.size(), 0.0F);
    if (options_.gradient == NetTrainOptions::Gradient::kFixedPoint)
      lambdas_.emplace_back(lattice.size(), 0.0F);
    inputs_.push_back(features_tensor(w.features));
  }
}

RewardNetTrainer::~RewardNetTrainer() = default;

NetEpochReport RewardNetTrainer::train_epoch_fixed_point() {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::size_t> order(worlds_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::mt19937_64 rng(shuffle_state_);
  std::shuffle(order.begin(), order.end(), rng);
  shuffle_state_ = rng();

  std::vector<double> grad4(core::kNumActions * lattice_.size());
  NetEpochReport report;
  report.epoch = ++epoch_;
  double loss_sum = 0.0;
  net_->train();
  for (const std::size_t w : order) {
    const auto& chunks = worlds_[w].chunks;
    std::size_t samples = 0;
    for (const auto& c : chunks) samples += c.size();
    if (samples == 0) continue;
    optimizer_->zero_grad();
    const auto r3 = net_->forward(inputs_[w]);
    vi_.set_value(values_[w]);
    broadcast_reward(r3, lattice_, vi_.reward());
    vi_.solve(options_.forward_sweeps);
    const double loss = fixed_point_gradient(vi_, chunks, options_.temperature, lambdas_[w],
                                             options_.adjoint_sweeps, grad4);
    r3.backward(reduce_reward_gradient(grad4, lattice_));
    optimizer_->step();
    const auto v = vi_.value();
    std::copy(v.begin(), v.end(), values_[w].begin());
    loss_sum += loss * static_cast<double>(samples);
    report.steps += samples;
    ++report.trajectories;
  }
  report.mean_loss = report.steps > 0 ? loss_sum / static_cast<double>(report.steps) : 0.0;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

NetEpochReport RewardNetTrainer::train_epoch() {
  if (options_.gradient == NetTrainOptions::Gradient::kFixedPoint) return train_epoch_fixed_point();
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::pair<std::size_t, std::size_t>> order;
  for (std::size_t w = 0; w < worlds_.size(); ++w) {
    for (std::size_t c = 0; c < worlds_[w].chunks.size(); ++c) order.emplace_back(w, c);
  }
  std::mt19937_64 rng(shuffle_state_);
  std::shuffle(order.begin(), order.end(), rng);
  shuffle_state_ = rng();

  const std::size_t n = lattice_.size();
  std::vector<double> grad4(core::kNumActions * n);
  NetEpochReport report;
  report.epoch = ++epoch_;
  double loss_sum = 0.0;
  net_->train();
  for (const auto& [w, c] : order) {
    const auto& chunk = worlds_[w].chunks[c];
    optimizer_->zero_grad();
    const auto r3 = net_->forward(inputs_[w]);
    vi_.set_value(values_[w]);
    broadcast_reward(r3, lattice_, vi_.reward());
    for (int k = 0; k < options_.sweeps_per_trajectory; ++k) vi_.sweep();
    // Q = R + gamma T V_prev of the last sweep: the loss with V held fixed.
    std::fill(grad4.begin(), grad4.end(), 0.0);
    const double loss = trajectory_loss(vi_.q(), n, chunk, options_.temperature, grad4);
    const double scale = 1.0 / static_cast<double>(chunk.size());
    for (auto& g : grad4) g *= scale;
    r3.backward(reduce_reward_gradient(grad4, lattice_));
    optimizer_->step();
    const auto v = vi_.value();
    std::copy(v.begin(), v.end(), values_[w].begin());
    loss_sum += loss;
    report.steps += chunk.size();
    ++report.trajectories;
  }
  report.mean_loss = report.steps > 0 ? loss_sum / static_cast<double>(report.steps) : 0.0;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

std::vector<NetEpochReport> RewardNetTrainer::train(
    const std::function<void(const NetEpochReport&)>& progress, const std::function<bool()>& stop) {
  std::vector<NetEpochReport> reports;
  for (int e = 0; e < options_.epochs; ++e) {
    if (stop && stop()) break;
    reports.push_back(train_epoch());
    if (progress) progress(reports.back());
  }
  return reports;
}

double RewardNetTrainer::evaluate_loss(int solve_sweeps) {
  double loss = 0.0;
  std::size_t steps = 0;
  for (const auto& w : worlds_) {
    solve_with_network(net_, w.features, vi_, solve_sweeps);
    for (const auto& c : w.chunks) {
      loss += trajectory_loss(vi_.q(), lattice_.size(), c, options_.temperature, {});
      steps += c.size();
    }
  }
  return steps > 0 ? loss / static_cast<double>(steps) : 0.0;
}

}  // namespace dvpf::reward_net
