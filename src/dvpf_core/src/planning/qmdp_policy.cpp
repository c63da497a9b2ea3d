#include "dvpf/core/qmdp_policy.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace dvpf::core {

ActionValues belief_q(std::span<const float> q, std::size_t cells, const SparseBelief& belief) {
  if (q.size() != kNumActions * cells) {
    throw std::invalid_argument("belief_q: q has " + std::to_string(q.size()) +
                                " elements, expected 8 * " + std::to_string(cells));
  }
  ActionValues out{};
  for (std::size_t i = 0; i < belief.size(); ++i) {
    const std::size_t s = belief.index[i];
    if (s >= cells) {
      throw std::invalid_argument("belief_q: belief index " + std::to_string(s) +
                                  " outside the lattice (" + std::to_string(cells) + " cells)");
    }
    const double p = belief.prob[i];
    for (std::size_t a = 0; a < kNumActions; ++a)
      out[a] += p * static_cast<double>(q[a * cells + s]);
  }
  return out;
}

Beta softmax(const ActionValues& q, double temperature) {
  if (!(temperature > 0.0) || !std::isfinite(temperature)) {
    std::ostringstream os;
    os << "softmax: temperature " << temperature << " must be finite and > 0";
    throw std::invalid_argument(os.str());
  }
  const double m = *std::max_element(q.begin(), q.end());
  Beta y{};
  double sum = 0.0;
  for (std::size_t j = 0; j < kNumActions; ++j) {
    y[j] = std::exp((q[j] - m) / temperature);
    sum += y[j];
  }
  for (double& v : y) v /= sum;
  return y;
}

Beta one_hot(int action) {
  if (action < 0 || action >= kNumActions)
    throw std::invalid_argument("one_hot: action " + std::to_string(action) + " out of range");
  Beta b{};
  b[static_cast<std::size_t>(action)] = 1.0;
  return b;
}

SparseBelief nearest_cell_belief(const Lattice& lattice, const State4& s) {
  const Memberships m = lattice.memberships(s);
  int best = 0;
  for (int i = 1; i < Memberships::kCorners; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const auto ub = static_cast<std::size_t>(best);
    if (m.weight[ui] > m.weight[ub] || (m.weight[ui] == m.weight[ub] && m.index[ui] < m.index[ub]))
      best = i;
  }
  SparseBelief b;
  b.index.push_back(m.index[static_cast<std::size_t>(best)]);
  b.prob.push_back(1.0);
  return b;
}

SpeedModel::SpeedModel(const Lattice& lattice, double prior_weight)
    : lattice_(lattice),
      prior_weight_(prior_weight),
      weight_(lattice.size(), 0.0),
      weighted_speed_(lattice.size(), 0.0) {
  if (!(prior_weight > 0.0) || !std::isfinite(prior_weight)) {
    std::ostringstream os;
    os << "SpeedModel: prior_weight " << prior_weight << " must be finite and > 0";
    throw std::invalid_argument(os.str());
  }
}

SpeedModel SpeedModel::fit(const Lattice& lattice, const ActionBasis& basis,
                           std::span<const Demonstration> demos, double prior_weight,
                           const StepSelection& selection) {
  selection.validate();
  SpeedModel m(lattice, prior_weight);
  double sum = 0.0;
  std::size_t count = 0;
  for (const Demonstration& d : demos) {
    d.validate();
    const std::vector<bool> selected = select_steps(d, basis, selection);
    for (std::size_t t = 0; t < d.steps(); ++t) {
      if (!selected[t]) continue;
      const double speed = basis.scaled_l1(d.action[t]);
      const Memberships mb = lattice.memberships(d.state[t]);
      for (int i = 0; i < Memberships::kCorners; ++i) {
        const std::size_t c = mb.index[static_cast<std::size_t>(i)];
        const double w = mb.weight[static_cast<std::size_t>(i)];
        m.weight_[c] += w;
        m.weighted_speed_[c] += w * speed;
      }
      sum += speed;
      ++count;
    }
  }
  m.global_mean_ = count > 0 ? sum / static_cast<double>(count) : 0.0;
  return m;
}

SpeedModel SpeedModel::from_parts(const Lattice& lattice, std::vector<double> weight,
                                  std::vector<double> weighted_speed, double global_mean,
                                  double prior_weight) {
  SpeedModel m(lattice, prior_weight);
  if (weight.size() != lattice.size() || weighted_speed.size() != lattice.size()) {
    throw std::invalid_argument("SpeedModel::from_parts: sizes " + std::to_string(weight.size()) +
                                ", " + std::to_string(weighted_speed.size()) + " != lattice size " +
                                std::to_string(lattice.size()));
  }
  for (std::size_t i = 0; i < weight.size(); ++i) {
    if (!(weight[i] >= 0.0) || !std::isfinite(weight[i]) || !(weighted_speed[i] >= 0.0) ||
        !std::isfinite(weighted_speed[i])) {
      throw std::invalid_argument("SpeedModel::from_parts: bad entry at cell " + std::to_string(i));
    }
  }
  if (!(global_mean >= 0.0) || !std::isfinite(global_mean)) {
    throw std::invalid_argument("SpeedModel::from_parts: bad global mean");
  }
  m.weight_ = std::move(weight);
  m.weighted_speed_ = std::move(weighted_speed);
  m.global_mean_ = global_mean;
  return m;
}

double SpeedModel::scaled_speed(const State4& s) const {
  const Memberships mb = lattice_.memberships(s);
  double num = prior_weight_ * global_mean_;
  double den = prior_weight_;
  for (int i = 0; i < Memberships::kCorners; ++i) {
    const std::size_t c = mb.index[static_cast<std::size_t>(i)];
    const double w = mb.weight[static_cast<std::size_t>(i)];
    num += w * weighted_speed_[c];
    den += w * weight_[c];
  }
  return num / den;
}

VectorPolicyField::VectorPolicyField(const Lattice& lattice, const ActionBasis& basis,
                                     std::vector<float> q, SpeedModel speed, PolicyKind kind,
                                     const PolicyOptions& options)
    : lattice_(lattice),
      basis_(basis),
      q_(std::move(q)),
      speed_(std::move(speed)),
      kind_(kind),
      options_(options) {
  if (q_.size() != kNumActions * lattice_.size()) {
    throw std::invalid_argument("VectorPolicyField: q has " + std::to_string(q_.size()) +
                                " elements, expected 8 * " + std::to_string(lattice_.size()));
  }
  if (!(speed_.lattice().spec() == lattice_.spec())) {
    throw std::invalid_argument("VectorPolicyField: speed model lattice " +
                                speed_.lattice().describe() + " != policy lattice " +
                                lattice_.describe());
  }
  for (std::size_t i = 0; i < q_.size(); ++i) {
    if (!std::isfinite(q_[i]))
      throw std::invalid_argument("VectorPolicyField: non-finite Q at element " +
                                  std::to_string(i));
  }
  softmax(ActionValues{}, options_.temperature);  // validates the temperature
  if (!std::isfinite(options_.vanilla_scaled_speed)) {
    throw std::invalid_argument("VectorPolicyField: vanilla_scaled_speed must be finite");
  }
  if (!(options_.min_direction_l1 >= 0.0)) {
    throw std::invalid_argument("VectorPolicyField: min_direction_l1 must be >= 0");
  }
  try {
    options_.limits.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("VectorPolicyField: ") + e.what());
  }
}

ActionValues VectorPolicyField::belief_values(const State4& s) const {
  return belief_q(q_, lattice_.size(), SparseBelief::from_memberships(lattice_.memberships(s)));
}

Beta VectorPolicyField::action_probabilities(const State4& s) const {
  return softmax(belief_values(s), options_.temperature);
}

Eigen::Vector4d VectorPolicyField::field(const State4& s) const {
  const Beta y = action_probabilities(s);
  Eigen::Vector4d d = Eigen::Vector4d::Zero();
  for (int j = 0; j < kNumActions; ++j)
    d[action_axis(j)] += action_sign(j) * y[static_cast<std::size_t>(j)];
  return d;
}

Velocity4 VectorPolicyField::command_from_values(const ActionValues& values,
                                                 const State4& s) const {
  const Velocity4 v = unshaped_command(values, s);
  return options_.limits.any() ? shape_to_limits(v, options_.limits).velocity : v;
}

Velocity4 VectorPolicyField::unshaped_command(const ActionValues& values, const State4& s) const {
  const double speed = speed_.scaled_speed(s);
  if (kind_ == PolicyKind::kVanilla) {
    const int best =
        static_cast<int>(std::max_element(values.begin(), values.end()) - values.begin());
    const double v =
        options_.vanilla_scaled_speed > 0.0 ? options_.vanilla_scaled_speed : speed_.global_mean();
    return basis_.velocity(one_hot(best), v);
  }
  const Beta y = softmax(values, options_.temperature);
  Eigen::Vector4d d = Eigen::Vector4d::Zero();
  for (int j = 0; j < kNumActions; ++j)
    d[action_axis(j)] += action_sign(j) * y[static_cast<std::size_t>(j)];
  const double l1 = d.lpNorm<1>();
  if (l1 < options_.min_direction_l1 || l1 <= 0.0) return Velocity4::Zero();
  // Memberships of the unit-L1 direction d / |d|_1 (positive parts to +e_j, negative to -e_j).
  Beta dir{};
  for (int axis = 0; axis < 4; ++axis) {
    const double c = options_.normalise_direction ? d[axis] / l1 : d[axis];
    dir[static_cast<std::size_t>(2 * axis + (c >= 0.0 ? 0 : 1))] = std::abs(c);
  }
  return basis_.velocity(dir, speed);
}

Velocity4 VectorPolicyField::command(const SparseBelief& belief) const {
  return command_from_values(belief_q(q_, lattice_.size(), belief), mean_state(lattice_, belief));
}

Velocity4 VectorPolicyField::command(const State4& observed) {
  if (kind_ == PolicyKind::kVanilla && options_.vanilla_nearest_cell) {
    return command_from_values(
        belief_q(q_, lattice_.size(), nearest_cell_belief(lattice_, observed)), observed);
  }
  return command_from_values(belief_values(observed), observed);
}

}  // namespace dvpf::core
