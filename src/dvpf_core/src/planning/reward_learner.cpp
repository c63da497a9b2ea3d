#include "dvpf/core/reward_learner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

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
  if (!std::isfinite(o.cell_move_loop_max_m))
    fail("cell_move_loop_max_m", o.cell_move_loop_max_m, "finite");
  if (o.target == RewardTrainOptions::Target::kCellMove &&
      o.belief != RewardTrainOptions::BeliefSource::kNearestCell) {
    throw std::invalid_argument(
        "RewardTrainOptions.target kCellMove: needs belief kNearestCell (discrete states)");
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

std::vector<CellMove> discretise(const Lattice& lattice, const Demonstration& d,
                                 double loop_max_m) {
  const std::size_t steps = d.steps();
  std::vector<Coord4> coord(d.state.size());
  std::vector<Eigen::Vector4d> u(d.state.size());
  for (std::size_t t = 0; t < d.state.size(); ++t) {
    coord[t] = lattice.coord(nearest_cell_belief(lattice, d.state[t]).index[0]);
    u[t] = lattice.continuous_coord(d.state[t]);
  }
  const int nyaw = lattice.nyaw();
  const auto wrap = [nyaw](double v) {  // yaw difference onto [-n/2, n/2)
    const double n = static_cast<double>(nyaw);
    return v - n * std::floor((v + n / 2.0) / n);
  };
  struct Crossing {
    double fraction;
    int action;
  };
  // The erased path: its cells, their coordinates, and the move out of each but the last.
  std::vector<Coord4> path;
  std::vector<CellMove> moves;
  std::unordered_map<std::size_t, std::size_t> position;  // cell -> its index in path
  if (!coord.empty()) {
    path.push_back(coord[0]);
    position[lattice.index(coord[0])] = 0;
  }
  const auto arrive = [&](const Coord4& c, int action, std::size_t t) {
    const std::size_t cell = lattice.index(c);
    const auto it = position.find(cell);
    if (loop_max_m >= 0.0 && it != position.end()) {
      const std::size_t i = it->second;
      bool small = true;
      for (std::size_t axis = 0; axis < 3 && small; ++axis) {
        int lo = path[i][axis], hi = lo;
        for (std::size_t k = i; k < path.size(); ++k) {
          lo = std::min(lo, path[k][axis]);
          hi = std::max(hi, path[k][axis]);
        }
        small = (hi - lo) * lattice.cell(static_cast<int>(axis)) <= loop_max_m + 1e-9;
      }
      if (small) {
        for (std::size_t k = i + 1; k < path.size(); ++k) position.erase(lattice.index(path[k]));
        path.resize(i + 1);
        moves.resize(i);
        return;
      }
    }
    moves.push_back({lattice.index(path.back()), action, t});
    path.push_back(c);
    position[cell] = path.size() - 1;
  };
  for (std::size_t t = 0; t < steps; ++t) {
    std::vector<Crossing> crossings;
    for (int axis = 0; axis < 4; ++axis) {
      const auto ua = static_cast<std::size_t>(axis);
      int delta = coord[t + 1][ua] - coord[t][ua];
      double du = u[t + 1][axis] - u[t][axis];
      if (axis == 3) {
        delta = static_cast<int>(std::lround(wrap(static_cast<double>(delta))));
        du = wrap(du);
      }
      const int n = std::abs(delta);
      const int sign = delta > 0 ? 1 : -1;
      for (int k = 1; k <= n; ++k) {
        // The k-th boundary crossed: halfway between cell coord + sign (k - 1) and the next.
        const double boundary = coord[t][ua] + sign * (k - 0.5);
        double f = static_cast<double>(k) / static_cast<double>(n + 1);
        if (du * sign > 0.0) {
          double offset = boundary - u[t][axis];
          if (axis == 3) offset = wrap(offset);
          f = std::clamp(offset / du, 0.0, 1.0);
        }
        crossings.push_back({f, 2 * axis + (sign > 0 ? 0 : 1)});
      }
    }
    std::sort(crossings.begin(), crossings.end(), [](const Crossing& a, const Crossing& b) {
      return a.fraction < b.fraction || (a.fraction == b.fraction && a.action < b.action);
    });
    Coord4 c = coord[t];
    for (const Crossing& x : crossings) {
      const int axis = action_axis(x.action);
      const auto ua = static_cast<std::size_t>(axis);
      c[ua] += action_sign(x.action);
      if (axis == 3) c[ua] = (c[ua] % nyaw + nyaw) % nyaw;
      arrive(c, x.action, t);
    }
  }
  return moves;
}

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
    if (options_.target == RewardTrainOptions::Target::kCellMove) {
      // The discretised demonstration: one sample per move, in order.
      for (const CellMove& m : discretise(lattice_, d, options_.cell_move_loop_max_m)) {
        if (!selected[m.step]) continue;
        RewardSample s;
        s.belief.index.push_back(m.cell);
        s.belief.prob.push_back(1.0);
        s.target = one_hot(m.action);
        chunk.push_back(std::move(s));
        if (chunk.size() >= options_.chunk_steps) {
          chunks_.push_back(std::move(chunk));
          chunk.clear();
        }
      }
      if (!chunk.empty()) chunks_.push_back(std::move(chunk));
      continue;
    }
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
        switch (options_.target) {
          case RewardTrainOptions::Target::kSoft:
            s.target = beta;
            break;
          case RewardTrainOptions::Target::kOneHot:
            s.target = one_hot(ActionBasis::dominant(beta));
            break;
          case RewardTrainOptions::Target::kCellMove:  // handled above
            break;
        }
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
