// Internal to dvpf_core (not installed): the paper's Table 1 accumulation (cosine between the
// executed and the model's expected velocity, per dominant action and over all), shared by
// evaluate_table1 and score_transition_model.
#pragma once

#include <array>
#include <cstddef>
#include <limits>

#include <Eigen/Dense>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/transition_learner.hpp"

namespace dvpf::core::detail {

struct Table1Accumulator {
  std::array<double, kNumActions> sum{};
  double all = 0.0;
  Table1 table;

  /// Adds one step: executed velocity `v`, expected velocity `q` (m/s), the action's mix
  /// `beta`. Skipped when |v| < min_speed or q is zero.
  void add(const Eigen::Vector3d& v, const Eigen::Vector3d& q, const Beta& beta, double min_speed) {
    if (v.norm() < min_speed || q.norm() < 1e-12) return;
    const double c = v.dot(q) / (v.norm() * q.norm());
    const auto j = static_cast<std::size_t>(ActionBasis::dominant(beta));
    sum[j] += c;
    ++table.count[j];
    all += c;
    ++table.samples;
  }
  /// The means (NaN where no sample).
  Table1 finish() const {
    Table1 t = table;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t j = 0; j < kNumActions; ++j) {
      t.cosine[j] = t.count[j] > 0 ? sum[j] / static_cast<double>(t.count[j]) : nan;
    }
    t.all = t.samples > 0 ? all / static_cast<double>(t.samples) : nan;
    return t;
  }
};

}  // namespace dvpf::core::detail
