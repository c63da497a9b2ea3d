#include "dvpf/core/reward_learner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

namespace dvpf::core {
namespace {

void validate(const RewardTrainOptions& o) {
  const auto fail = [](const char* field, double value, const char* want) {
    std::ostringstream os;
    os << "RewardTrainOptions." << field << " = " << value << ": must be " << want;
    throw std::invalid_argument(os.str());
  };
  if (!(o.temperature > 0.0) || !std::isfinite(o.temperature))
    fail("temperature", o.temperature, "finite and > 0");
  if (!(o.learning_rate > 0.0) || !std::isfinite(o.learning_rate))
    fail("learning_rate", o.learning_rate, "finite and > 0");
  if (!(o.rms_decay >= 0.0 && o.rms_decay < 1.0)) fail("rms_decay", o.rms_decay, "in [0, 1)");
  if (!(o.adam_beta1 >= 0.0 && o.adam_beta1 < 1.0)) fail("adam_beta1", o.adam_beta1, "in [0, 1)");
  if (!(o.adam_beta2 >= 0.0 && o.adam_beta2 < 1.0)) fail("adam_beta2", o.adam_beta2, "in [0, 1)");
  if (!(o.epsilon > 0.0)) fail("epsilon", o.epsilon, "> 0");
  if (!(o.reward_decay >= 0.0) || !std::isfinite(o.reward_decay))
    fail("reward_decay", o.reward_decay, "finite and >= 0");
  if (o.epochs < 0) fail("epochs", o.epochs, ">= 0");
  if (o.chunk_steps == 0) fail("chunk_steps", 0.0, ">= 1");
  if (o.final_sweeps < 0) fail("final_sweeps", o.final_sweeps, ">= 0");
  if (!(o.belief_min_prob >= 0.0 && o.belief_min_prob < 1.0))
    fail("belief_min_prob", o.belief_min_prob, "in [0, 1)");
  o.steps.validate();
}

SparseBelief truncate(const SparseBelief& b, double min_prob) {
  SparseBelief out;
  double mass = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b.prob[i] >= min_prob) {
      out.index.push_back(b.index[i]);
      out.prob.push_back(b.prob[i]);
      mass += b.prob[i];
    }
  }
  if (out.size() == 0) return b;
  for (double& p : out.prob) p /= mass;
  return out;
}

}  // namespace

double qmdp_loss(std::span<const float> q, std::size_t cells, const SparseBelief& belief,
                 const Beta& target, double temperature, ActionValues* dloss_dqb) {
  const ActionValues qb = belief_q(q, cells, belief);
  const Beta y = softmax(qb, temperature);
  // log y_j = (q_j - m) / tau - log sum_k exp((q_k - m) / tau), stable for tiny y_j.
  const double m = *std::max_element(qb.begin(), qb.end());
  double sum = 0.0;
  for (double v : qb) sum += std::exp((v - m) / temperature);
  const double log_sum = std::log(sum);
  double loss = 0.0;
  for (std::size_t j = 0; j < kNumActions; ++j) {
    if (target[j] != 0.0) loss -= target[j] * ((qb[j] - m) / temperature - log_sum);
  }
  if (dloss_dqb != nullptr) {
    for (std::size_t j = 0; j < kNumActions; ++j)
      (*dloss_dqb)[j] = (y[j] - target[j]) / temperature;
  }
  return loss;
}

RewardLearner::RewardLearner(const Lattice& lattice, const TransitionModel& model,
                             const ActionBasis& basis, const RewardTrainOptions& options)
    : lattice_(lattice),
      model_(model),
      basis_(basis),
      options_((validate(options), options)),
      vi_(lattice, model, options.vi),
      m1_(kNumActions * lattice.size(), 0.0),
      m2_(kNumActions * lattice.size(), 0.0),
      shuffle_state_(options.seed) {
  if (options_.belief == RewardTrainOptions::BeliefSource::kFilter)
    options_.filter.observation.validate();
}

void RewardLearner::add_demonstrations(std::span<const Demonstration> demos) {
  for (const Demonstration& d : demos) d.validate();
  for (const Demonstration& d : demos) {
    std::vector<RewardSample> chunk;
    const bool filter = options_.belief == RewardTrainOptions::BeliefSource::kFilter;
    std::unique_ptr<BeliefFilter> bf;
    if (filter && d.steps() > 0) {
      bf = std::make_unique<BeliefFilter>(lattice_, options_.filter);
      bf->reset(d.state[0]);
    }
    const std::vector<bool> selected = select_steps(d, basis_, options_.steps);
    for (std::size_t t = 0; t < d.steps(); ++t) {
      const Beta beta = basis_.beta(d.action[t]);
      if (filter && t > 0) {
        bf->predict(model_.blend(basis_.beta(d.action[t - 1])));
        bf->correct(d.state[t]);
      }
      if (selected[t]) {
        RewardSample s;
        if (filter) {
          s.belief = truncate(bf->belief(), options_.belief_min_prob);
        } else if (options_.belief == RewardTrainOptions::BeliefSource::kNearestCell) {
          s.belief = nearest_cell_belief(lattice_, d.state[t]);
        } else {
          s.belief = SparseBelief::from_memberships(lattice_.memberships(d.state[t]));
        }
        s.target = options_.target == RewardTrainOptions::Target::kSoft
                       ? beta
                       : one_hot(ActionBasis::dominant(beta));
        chunk.push_back(std::move(s));
      }
      if (chunk.size() >= options_.chunk_steps) {
        chunks_.push_back(std::move(chunk));
        chunk.clear();
      }
    }
    if (!chunk.empty()) chunks_.push_back(std::move(chunk));
  }
}

std::size_t RewardLearner::num_samples() const {
  std::size_t n = 0;
  for (const auto& c : chunks_) n += c.size();
  return n;
}

double RewardLearner::step(const RewardSample& sample) {
  const std::size_t cells = lattice_.size();
  ActionValues dq{};
  const double loss =
      qmdp_loss(vi_.q(), cells, sample.belief, sample.target, options_.temperature, &dq);
  ++step_count_;
  const double lr = options_.learning_rate;
  const double eps = options_.epsilon;
  double adam_lr = lr;
  if (options_.optimizer == RewardTrainOptions::Optimizer::kAdam) {
    const double t = static_cast<double>(step_count_);
    adam_lr = lr * std::sqrt(1.0 - std::pow(options_.adam_beta2, t)) /
              (1.0 - std::pow(options_.adam_beta1, t));
  }
  for (std::size_t i = 0; i < sample.belief.size(); ++i) {
    const std::size_t s = sample.belief.index[i];
    const double b = sample.belief.prob[i];
    for (int a = 0; a < kNumActions; ++a) {
      const double g = b * dq[static_cast<std::size_t>(a)];  // dL/dR(s, a), V fixed
      const std::size_t k = static_cast<std::size_t>(a) * cells + s;
      double delta = 0.0;
      switch (options_.optimizer) {
        case RewardTrainOptions::Optimizer::kSgd:
          delta = -lr * g;
          break;
        case RewardTrainOptions::Optimizer::kRmsProp: {
          const double v = options_.rms_decay * m2_[k] + (1.0 - options_.rms_decay) * g * g;
          m2_[k] = v;
          delta = -lr * g / (std::sqrt(v) + eps);
          break;
        }
        case RewardTrainOptions::Optimizer::kAdam: {
          const double m = options_.adam_beta1 * m1_[k] + (1.0 - options_.adam_beta1) * g;
          const double v = options_.adam_beta2 * m2_[k] + (1.0 - options_.adam_beta2) * g * g;
          m1_[k] = m;
          m2_[k] = v;
          delta = -adam_lr * m / (std::sqrt(v) + eps);
          break;
        }
      }
      if (options_.reward_decay > 0.0) {
        delta -= lr * options_.reward_decay * static_cast<double>(vi_.reward()[k]);
      }
      vi_.add_reward(s, a, static_cast<float>(delta));
    }
    if (options_.zero_mean_reward) {
      double mean = 0.0;
      for (int a = 0; a < kNumActions; ++a)
        mean += static_cast<double>(vi_.reward()[static_cast<std::size_t>(a) * cells + s]);
      mean /= static_cast<double>(kNumActions);
      for (int a = 0; a < kNumActions; ++a) vi_.add_reward(s, a, static_cast<float>(-mean));
    }
  }
  return loss;
}

RewardEpochReport RewardLearner::train_epoch() {
  RewardEpochReport report;
  report.epoch = ++epoch_;
  std::vector<std::size_t> order(chunks_.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (options_.shuffle_chunks) {
    std::mt19937_64 rng(shuffle_state_);
    std::shuffle(order.begin(), order.end(), rng);
    shuffle_state_ = rng();
  }
  double loss_sum = 0.0;
  for (std::size_t c : order) {
    for (const RewardSample& s : chunks_[c]) {
      loss_sum += step(s);
      ++report.steps;
    }
    report.bellman_residual = vi_.sweep();  // delayed feedback: one VI pass per trajectory
    ++report.chunks;
  }
  report.mean_loss = report.steps > 0 ? loss_sum / static_cast<double>(report.steps) : 0.0;
  return report;
}

std::vector<RewardEpochReport> RewardLearner::train(
    const std::function<void(const RewardEpochReport&)>& progress) {
  std::vector<RewardEpochReport> reports;
  for (int e = 0; e < options_.epochs; ++e) {
    reports.push_back(train_epoch());
    if (progress) progress(reports.back());
  }
  if (options_.final_sweeps > 0) vi_.solve(options_.final_sweeps);
  return reports;
}

double RewardLearner::mean_loss() const {
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& c : chunks_) {
    for (const RewardSample& s : c) {
      sum += qmdp_loss(vi_.q(), lattice_.size(), s.belief, s.target, options_.temperature);
      ++n;
    }
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

}  // namespace dvpf::core
