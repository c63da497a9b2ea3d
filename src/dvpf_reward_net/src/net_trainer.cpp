#include "dvpf/reward_net/net_trainer.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <random>
#include <stdexcept>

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
      options_.sweeps_per_trajectory < 1) {
    throw std::invalid_argument(
        "NetTrainOptions: epochs >= 0, learning_rate > 0, temperature > 0 and "
        "sweeps_per_trajectory >= 1 are required");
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
    inputs_.push_back(features_tensor(w.features));
  }
}

RewardNetTrainer::~RewardNetTrainer() = default;

NetEpochReport RewardNetTrainer::train_epoch() {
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
