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
  if (o.gradient == RewardTrainOptions::Gradient::kFixedPoint) {
    if (o.forward_sweeps < 1) fail("forward_sweeps", o.forward_sweeps, ">= 1");
    if (o.adjoint_sweeps < 1) fail("adjoint_sweeps", o.adjoint_sweeps, ">= 1");
    if (!(o.visit_prior >= 0.0) || !std::isfinite(o.visit_prior))
      fail("visit_prior", o.visit_prior, "finite and >= 0");
    if (o.zero_mean_reward) {
      throw std::invalid_argument(
          "RewardTrainOptions.zero_mean_reward: only with gradient kValueHeldFixed (a per-state "
          "shift of R moves V at the fixed point)");
    }
  }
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

double RewardLearner::next_step_rate() {
  ++step_count_;
  if (options_.optimizer != RewardTrainOptions::Optimizer::kAdam) return options_.learning_rate;
  const double t = static_cast<double>(step_count_);
  return options_.learning_rate * std::sqrt(1.0 - std::pow(options_.adam_beta2, t)) /
         (1.0 - std::pow(options_.adam_beta1, t));
}

double RewardLearner::update(std::size_t k, double g, double adam_lr) {
  const double lr = options_.learning_rate;
  double delta = 0.0;
  switch (options_.optimizer) {
    case RewardTrainOptions::Optimizer::kSgd:
      delta = -lr * g;
      break;
    case RewardTrainOptions::Optimizer::kRmsProp: {
      const double v = options_.rms_decay * m2_[k] + (1.0 - options_.rms_decay) * g * g;
      m2_[k] = v;
      delta = -lr * g / (std::sqrt(v) + options_.epsilon);
      break;
    }
    case RewardTrainOptions::Optimizer::kAdam: {
      const double m = options_.adam_beta1 * m1_[k] + (1.0 - options_.adam_beta1) * g;
      const double v = options_.adam_beta2 * m2_[k] + (1.0 - options_.adam_beta2) * g * g;
      m1_[k] = m;
      m2_[k] = v;
      delta = -adam_lr * m / (std::sqrt(v) + options_.epsilon);
      break;
    }
  }
  if (options_.reward_decay > 0.0) {
    delta -= lr * options_.reward_decay * static_cast<double>(vi_.reward()[k]);
  }
  return delta;
}

double RewardLearner::step(const RewardSample& sample) {
  const std::size_t cells = lattice_.size();
  ActionValues dq{};
  const double loss =
      qmdp_loss(vi_.q(), cells, sample.belief, sample.target, options_.temperature, &dq);
  const double adam_lr = next_step_rate();
  for (std::size_t i = 0; i < sample.belief.size(); ++i) {
    const std::size_t s = sample.belief.index[i];
    const double b = sample.belief.prob[i];
    for (int a = 0; a < kNumActions; ++a) {
      const double g = b * dq[static_cast<std::size_t>(a)];  // dL/dR(s, a), V fixed
      const std::size_t k = static_cast<std::size_t>(a) * cells + s;
      vi_.add_reward(s, a, static_cast<float>(update(k, g, adam_lr)));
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

void RewardLearner::reset_adjoint() { std::fill(lambda_.begin(), lambda_.end(), 0.0f); }

double RewardLearner::fixed_point_gradient(std::span<float> grad, int adjoint_sweeps) {
  const std::size_t n = lattice_.size();
  if (grad.size() != kNumActions * n) {
    throw std::invalid_argument("RewardLearner::fixed_point_gradient: grad has " +
                                std::to_string(grad.size()) + " entries, want " +
                                std::to_string(kNumActions * n));
  }
  if (adjoint_sweeps < 1) {
    throw std::invalid_argument("RewardLearner::fixed_point_gradient: adjoint_sweeps " +
                                std::to_string(adjoint_sweeps) + " < 1");
  }
  if (g_.size() != kNumActions * n) {
    g_.assign(kNumActions * n, 0.0f);
    pi_.assign(kNumActions * n, 0.0f);
    w_.assign(kNumActions * n, 0.0f);
    lambda_.assign(n, 0.0f);
  }
  // g = dL/dQ(s, a) with V fixed, for the mean loss over every sample.
  std::fill(g_.begin(), g_.end(), 0.0f);
  const std::size_t samples = num_samples();
  const double inv = samples > 0 ? 1.0 / static_cast<double>(samples) : 0.0;
  const std::span<const float> q = vi_.q();
  double loss = 0.0;
  for (const auto& chunk : chunks_) {
    for (const RewardSample& sample : chunk) {
      ActionValues dq{};
      loss += qmdp_loss(q, n, sample.belief, sample.target, options_.temperature, &dq);
      for (std::size_t i = 0; i < sample.belief.size(); ++i) {
        const std::size_t s = sample.belief.index[i];
        const double b = sample.belief.prob[i] * inv;
        for (std::size_t a = 0; a < kNumActions; ++a) {
          g_[a * n + s] += static_cast<float>(b * dq[a]);
        }
      }
    }
  }
  // pi(a | s) = dV(s) / dQ(s, a) of the backup.
  const double tau = options_.vi.soft_temperature;
  for (std::size_t s = 0; s < n; ++s) {
    float m = q[s];
    std::size_t best = 0;
    for (std::size_t a = 1; a < kNumActions; ++a) {
      if (q[a * n + s] > m) {
        m = q[a * n + s];
        best = a;
      }
    }
    if (tau > 0.0) {
      double e[kNumActions];
      double sum = 0.0;
      for (std::size_t a = 0; a < kNumActions; ++a) {
        e[a] = std::exp(static_cast<double>(q[a * n + s] - m) / tau);
        sum += e[a];
      }
      for (std::size_t a = 0; a < kNumActions; ++a) pi_[a * n + s] = static_cast<float>(e[a] / sum);
    } else {
      for (std::size_t a = 0; a < kNumActions; ++a) pi_[a * n + s] = a == best ? 1.0f : 0.0f;
    }
  }
  // lambda = gamma sum_a T_a^T (g_a + pi_a lambda), iterated from the previous lambda.
  const auto weights = [&](std::span<float> out) {
    for (std::size_t a = 0; a < kNumActions; ++a) {
      for (std::size_t s = 0; s < n; ++s)
        out[a * n + s] = g_[a * n + s] + pi_[a * n + s] * lambda_[s];
    }
  };
  for (int it = 0; it < adjoint_sweeps; ++it) {
    weights(w_);
    vi_.adjoint(w_, lambda_);
  }
  weights(grad);
  return samples > 0 ? loss * inv : 0.0;
}

RewardEpochReport RewardLearner::train_epoch_fixed_point() {
  RewardEpochReport report;
  report.epoch = ++epoch_;
  const std::size_t n = lattice_.size();
  if (grad_.size() != kNumActions * n) grad_.assign(kNumActions * n, 0.0f);
  report.bellman_residual = vi_.solve(options_.forward_sweeps).residual;
  report.mean_loss = fixed_point_gradient(grad_, options_.adjoint_sweeps);
  report.steps = num_samples();
  report.chunks = chunks_.size();
  const double total = static_cast<double>(report.steps);
  if (visits_.size() != n) {
    visits_.assign(n, 0.0f);
    for (const auto& chunk : chunks_)
      for (const RewardSample& sample : chunk)
        for (std::size_t i = 0; i < sample.belief.size(); ++i)
          visits_[sample.belief.index[i]] += static_cast<float>(sample.belief.prob[i]);
  }
  const double adam_lr = next_step_rate();
  for (std::size_t a = 0; a < kNumActions; ++a) {
    for (std::size_t s = 0; s < n; ++s) {
      const std::size_t k = a * n + s;
      // The summed loss's gradient (grad_ is the mean's), preconditioned per state.
      if (!options_.update_unvisited && visits_[s] <= 0.0f) continue;
      double g = static_cast<double>(grad_[k]) * total;
      if (options_.visit_prior > 0.0) g /= static_cast<double>(visits_[s]) + options_.visit_prior;
      if (g == 0.0 && vi_.reward()[k] == 0.0f && m1_[k] == 0.0 && m2_[k] == 0.0) continue;
      vi_.add_reward(s, static_cast<int>(a), static_cast<float>(update(k, g, adam_lr)));
    }
  }
  return report;
}

RewardEpochReport RewardLearner::train_epoch() {
  if (options_.gradient == RewardTrainOptions::Gradient::kFixedPoint)
    return train_epoch_fixed_point();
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
