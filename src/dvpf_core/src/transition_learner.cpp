#include "dvpf/core/transition_learner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>

#include "dvpf/core/belief_filter.hpp"
#include "table1_accumulator.hpp"

namespace dvpf::core {

double speed_fraction(const ActionBasis& basis, const Velocity4& action) {
  return std::min(1.0, basis.scaled_l1(action));
}

Kernel speed_scaled_kernel(const Kernel& blended, double speed) {
  if (!(speed >= 0.0 && speed <= 1.0)) {
    throw std::invalid_argument("speed_scaled_kernel: speed must be in [0, 1] (got " +
                                std::to_string(speed) + ")");
  }
  Kernel k;
  for (std::size_t t = 0; t < kKernelTaps; ++t) k[t] = speed * blended[t];
  k[kCentreTap] += 1.0 - speed;
  return k;
}

Kernel prediction_kernel(const TransitionModel& model, const ActionBasis& basis,
                         const Velocity4& action, bool speed_scaled) {
  const Kernel k = model.blend(basis.beta(action));
  return speed_scaled ? speed_scaled_kernel(k, speed_fraction(basis, action)) : k;
}

TransitionSample TransitionSample::make(const Lattice& lattice, const State4& from,
                                        const Beta& beta, const State4& to, double speed) {
  if (!(speed >= 0.0 && speed <= 1.0)) {
    throw std::invalid_argument("TransitionSample::make: speed must be in [0, 1] (got " +
                                std::to_string(speed) + ")");
  }
  TransitionSample s;
  s.speed = speed;
  s.from = SparseBelief::from_memberships(lattice.memberships(from));
  s.beta = beta;
  s.to = SparseBelief::from_memberships(lattice.memberships(to));
  const Eigen::Vector4d d = Lattice::difference(lattice.clamp(from), lattice.clamp(to));
  for (int a = 0; a < 4; ++a) s.displacement_cells[a] = d[a] / lattice.cell(a);
  return s;
}

SampleSet make_transition_samples(const Lattice& lattice, const ActionBasis& basis,
                                  std::span<const Demonstration> demos, bool speed_scaled) {
  SampleSet set;
  for (const Demonstration& d : demos) {
    d.validate();
    if (d.state.size() < 2) continue;
    for (const State4& s : d.state) {
      if (!lattice.contains(s)) ++set.clamped_states;
    }
    for (std::size_t t = 0; t + 1 < d.state.size(); ++t) {
      set.samples.push_back(
          TransitionSample::make(lattice, d.state[t], basis.beta(d.action[t]), d.state[t + 1],
                                 speed_scaled ? speed_fraction(basis, d.action[t]) : 1.0));
    }
  }
  return set;
}

TransitionLoss::TransitionLoss(const Lattice& lattice, double moment_weight,
                               double likelihood_weight, double likelihood_floor)
    : lattice_(lattice),
      moment_weight_(moment_weight),
      likelihood_weight_(likelihood_weight),
      likelihood_floor_(likelihood_floor),
      scratch_(lattice.size(), 0.0),
      dlik_(lattice.size(), 0.0),
      flags_(lattice.size(), 0) {
  if (!(moment_weight >= 0.0) || !std::isfinite(moment_weight)) {
    throw std::invalid_argument("TransitionLoss: moment_weight must be finite and >= 0 (got " +
                                std::to_string(moment_weight) + ")");
  }
  if (!(likelihood_weight >= 0.0) || !std::isfinite(likelihood_weight)) {
    throw std::invalid_argument("TransitionLoss: likelihood_weight must be finite and >= 0 (got " +
                                std::to_string(likelihood_weight) + ")");
  }
  if (!(likelihood_floor > 0.0) || !std::isfinite(likelihood_floor)) {
    throw std::invalid_argument("TransitionLoss: likelihood_floor must be finite and > 0 (got " +
                                std::to_string(likelihood_floor) + ")");
  }
  touched_.reserve(4096);
}

namespace {
// Offset of tap k from coordinate c after the boundary fold (yaw wraps, so its offset stays).
inline Eigen::Vector4d folded_offset(const Lattice& l, const Coord4& c,
                                     const std::array<int, 4>& o) {
  Eigen::Vector4d e;
  for (int a = 0; a < 3; ++a) {
    const int t = std::clamp(c[static_cast<std::size_t>(a)] + o[static_cast<std::size_t>(a)], 0,
                             l.bins(a) - 1);
    e[a] = t - c[static_cast<std::size_t>(a)];
  }
  e[3] = o[3];
  return e;
}
}  // namespace

double TransitionLoss::evaluate(const TransitionModel& model, const TransitionSample& sample,
                                std::array<Kernel, kNumActions>* dkernel) {
  const Kernel k = sample.speed < 1.0 ? speed_scaled_kernel(model.blend(sample.beta), sample.speed)
                                      : model.blend(sample.beta);
  predict_sparse_into(lattice_, k, sample.from, scratch_, flags_, touched_);
  double loss = 0.0;
  // Cross-entropy -w sum_s g(s) log(b'(s) + floor) (scratch holds b' here; 0 where untouched)
  // and its derivative with respect to b'(s), kept in dlik_ for the gradient below.
  if (likelihood_weight_ > 0.0) {
    for (std::size_t i = 0; i < sample.to.size(); ++i) {
      const std::uint32_t t = sample.to.index[i];
      const double g = sample.to.prob[i];
      const double bp = flags_[t] ? scratch_[t] : 0.0;
      loss -= likelihood_weight_ * g * std::log(bp + likelihood_floor_);
      dlik_[t] = -likelihood_weight_ * g / (bp + likelihood_floor_);
    }
  }
  // scratch := residual b' - g on the union of both supports.
  for (std::size_t i = 0; i < sample.to.size(); ++i) {
    const std::uint32_t t = sample.to.index[i];
    scratch_[t] -= sample.to.prob[i];
    if (!flags_[t]) {
      flags_[t] = 1;
      touched_.push_back(t);
    }
  }
  for (std::uint32_t t : touched_) loss += scratch_[t] * scratch_[t];
  // First moment: predicted displacement sum_i b_i sum_k K(k) folded_offset(i, k).
  Eigen::Vector4d moment_residual = Eigen::Vector4d::Zero();
  if (moment_weight_ > 0.0) {
    Eigen::Vector4d predicted = Eigen::Vector4d::Zero();
    for (std::size_t i = 0; i < sample.from.size(); ++i) {
      const Coord4 c = lattice_.coord(sample.from.index[i]);
      for (int tap = 0; tap < kKernelTaps; ++tap) {
        predicted += sample.from.prob[i] * k[static_cast<std::size_t>(tap)] *
                     folded_offset(lattice_, c, tap_offset(tap));
      }
    }
    moment_residual = predicted - sample.displacement_cells;
    loss += moment_weight_ * moment_residual.squaredNorm();
  }
  if (dkernel != nullptr) {
    // dL/dK(k) = sum_i b(i) [2 r(n) + dlik(n) + 2 w (m - d) . folded_offset(i, k)], n the
    // target of tap k from i (the fold);
    // dL/dT_j(k) = sigma beta_j dL/dK(k) (K = sigma sum_j beta_j T_j + (1 - sigma) identity).
    Kernel dk{};
    const Eigen::Vector4d m2 = 2.0 * moment_weight_ * moment_residual;
    for (std::size_t i = 0; i < sample.from.size(); ++i) {
      const Coord4 c = lattice_.coord(sample.from.index[i]);
      const double p = sample.from.prob[i];
      for (int tap = 0; tap < kKernelTaps; ++tap) {
        const auto o = tap_offset(tap);
        const std::size_t n = lattice_.neighbour(c, o[0], o[1], o[2], o[3]);
        double g = 2.0 * scratch_[n] + dlik_[n];
        if (moment_weight_ > 0.0) g += m2.dot(folded_offset(lattice_, c, o));
        dk[static_cast<std::size_t>(tap)] += p * g;
      }
    }
    for (std::size_t j = 0; j < kNumActions; ++j) {
      const double b = sample.speed * sample.beta[j];
      if (b == 0.0) continue;
      for (std::size_t tap = 0; tap < kKernelTaps; ++tap) (*dkernel)[j][tap] += b * dk[tap];
    }
  }
  for (std::uint32_t t : touched_) {
    scratch_[t] = 0.0;
    flags_[t] = 0;
  }
  touched_.clear();
  if (likelihood_weight_ > 0.0) {
    for (std::size_t i = 0; i < sample.to.size(); ++i) dlik_[sample.to.index[i]] = 0.0;
  }
  return loss;
}

TransitionModel train_transition_model(
    const Lattice& lattice, std::span<const TransitionSample> samples,
    const TransitionTrainOptions& options,
    const std::function<void(const TransitionEpochReport&)>& progress) {
  if (options.epochs < 0 || options.batch_size < 1 || !(options.learning_rate > 0.0)) {
    throw std::invalid_argument(
        "train_transition_model: epochs >= 0, batch_size >= 1 and learning_rate > 0 required");
  }
  TransitionModel model = TransitionModel::random(options.seed, options.init_stddev);
  if (samples.empty()) return model;
  std::mt19937_64 rng(options.seed ^ 0x9e3779b97f4a7c15ULL);
  std::vector<std::size_t> order(samples.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  TransitionLoss loss_fn(lattice, options.moment_weight, options.likelihood_weight);
  std::array<Kernel, kNumActions> dkernel{};
  std::array<Kernel, kNumActions> dlogit{};
  std::array<Kernel, kNumActions> m1{};
  std::array<Kernel, kNumActions> m2{};
  std::array<Kernel, kNumActions> logits = model.all_logits();
  constexpr double kBeta1 = 0.9;
  constexpr double kBeta2 = 0.999;
  constexpr double kEps = 1e-8;
  double lr = options.learning_rate;
  long step = 0;
  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    std::shuffle(order.begin(), order.end(), rng);
    double total = 0.0;
    for (std::size_t start = 0; start < order.size();
         start += static_cast<std::size_t>(options.batch_size)) {
      const std::size_t end =
          std::min(order.size(), start + static_cast<std::size_t>(options.batch_size));
      for (auto& k : dkernel) k.fill(0.0);
      for (std::size_t i = start; i < end; ++i) {
        total += loss_fn.evaluate(model, samples[order[i]], &dkernel);
      }
      const double scale = 1.0 / static_cast<double>(end - start);
      model.kernel_grad_to_logit_grad(dkernel, dlogit);
      ++step;
      for (std::size_t j = 0; j < kNumActions; ++j) {
        for (std::size_t t = 0; t < kKernelTaps; ++t) {
          const double g = dlogit[j][t] * scale;
          if (options.optimizer == TransitionTrainOptions::Optimizer::kSgd) {
            logits[j][t] -= lr * g;
          } else {
            m1[j][t] = kBeta1 * m1[j][t] + (1.0 - kBeta1) * g;
            m2[j][t] = kBeta2 * m2[j][t] + (1.0 - kBeta2) * g * g;
            const double mh = m1[j][t] / (1.0 - std::pow(kBeta1, static_cast<double>(step)));
            const double vh = m2[j][t] / (1.0 - std::pow(kBeta2, static_cast<double>(step)));
            logits[j][t] -= lr * mh / (std::sqrt(vh) + kEps);
          }
        }
        model.set_logits(static_cast<int>(j), logits[j]);
      }
    }
    if (progress) progress({epoch, total / static_cast<double>(samples.size()), lr});
    lr *= options.lr_decay;
  }
  return model;
}

Table1 evaluate_table1(const Lattice& lattice, const ActionBasis& basis,
                       const TransitionModel& model, std::span<const Demonstration> demos,
                       double min_speed_mps, bool speed_scaled) {
  detail::Table1Accumulator acc;
  for (const Demonstration& d : demos) {
    d.validate();
    for (std::size_t t = 0; t < d.steps(); ++t) {
      const Eigen::Vector3d v = d.executed_velocity(t).head<3>();
      const Beta beta = basis.beta(d.action[t]);
      const Eigen::Vector4d off =
          expected_offset_cells(prediction_kernel(model, basis, d.action[t], speed_scaled));
      const Eigen::Vector3d q(off[0] * lattice.cell(0) / d.dt_s, off[1] * lattice.cell(1) / d.dt_s,
                              off[2] * lattice.cell(2) / d.dt_s);
      acc.add(v, q, beta, min_speed_mps);
    }
  }
  return acc.finish();
}

}  // namespace dvpf::core
