#include "dvpf/core/transition_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

#include "dvpf/core/belief.hpp"
#include "table1_accumulator.hpp"

namespace dvpf::core {

Kernel fractional_shift_kernel(const Eigen::Vector4d& offset_cells) {
  if (!offset_cells.allFinite()) {
    std::ostringstream err;
    err << "fractional_shift_kernel: offset is not finite (" << offset_cells.transpose() << ")";
    throw std::invalid_argument(err.str());
  }
  // Per axis: probability of offsets -1, 0, +1.
  std::array<std::array<double, 3>, 4> p{};
  for (int a = 0; a < 4; ++a) {
    const double o = std::clamp(offset_cells[a], -1.0, 1.0);
    auto& pa = p[static_cast<std::size_t>(a)];
    pa = {o < 0.0 ? -o : 0.0, 1.0 - std::abs(o), o > 0.0 ? o : 0.0};
  }
  Kernel k{};
  for (int t = 0; t < kKernelTaps; ++t) {
    const auto o = tap_offset(t);
    double v = 1.0;
    for (int a = 0; a < 4; ++a) {
      v *= p[static_cast<std::size_t>(a)]
            [static_cast<std::size_t>(o[static_cast<std::size_t>(a)] + 1)];
    }
    k[static_cast<std::size_t>(t)] = v;
  }
  return k;
}

LinearVelocityMap::LinearVelocityMap() {
  w_.setZero();
  w_.leftCols<4>().setIdentity();
}

LinearVelocityMap::LinearVelocityMap(const Matrix& w) : w_(w) {
  if (!w.allFinite()) throw std::invalid_argument("LinearVelocityMap: matrix is not finite");
}

LinearVelocityMap LinearVelocityMap::fit(std::span<const Demonstration> demos, const StepRule& rule,
                                         double ridge) {
  if (!(ridge > 0.0) || !std::isfinite(ridge)) {
    throw std::invalid_argument("LinearVelocityMap::fit: ridge must be finite and > 0");
  }
  Eigen::Matrix<double, 5, 5> xx = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 4, 5> vx = Eigen::Matrix<double, 4, 5>::Zero();
  std::size_t n = 0;
  for (const Demonstration& d : demos) {
    d.validate();
    for (std::size_t t = 0; t < d.steps(); ++t) {
      if (!rule.scored(d.action[t])) continue;
      Eigen::Matrix<double, 5, 1> x;
      x << d.action[t], 1.0;
      xx += x * x.transpose();
      vx += d.executed_velocity(t) * x.transpose();
      ++n;
    }
  }
  const LinearVelocityMap nominal;
  if (n == 0) return nominal;
  // min |W X - V|^2 + lambda |W - W0|^2  =>  W (X X^T + lambda I) = V X^T + lambda W0.
  const double lambda = ridge * static_cast<double>(n);
  const Eigen::Matrix<double, 5, 5> a = xx + lambda * Eigen::Matrix<double, 5, 5>::Identity();
  const Eigen::Matrix<double, 4, 5> b = vx + lambda * nominal.matrix();
  // W = b a^-1  <=>  a^T W^T = b^T (a symmetric).
  const Eigen::Matrix<double, 5, 4> wt = a.ldlt().solve(b.transpose());
  return LinearVelocityMap(wt.transpose());
}

Velocity4 LinearVelocityMap::predict(const Velocity4& action) const {
  return w_.leftCols<4>() * action + w_.col(4);
}

TransitionPredictor TransitionPredictor::learned(const TransitionModel& model, bool speed_scaled) {
  TransitionPredictor p;
  p.kind_ = Kind::kLearned;
  p.model_ = &model;
  p.speed_scaled_ = speed_scaled;
  return p;
}

TransitionPredictor TransitionPredictor::nominal() {
  TransitionPredictor p;
  p.kind_ = Kind::kNominal;
  return p;
}

TransitionPredictor TransitionPredictor::linear(const LinearVelocityMap& map) {
  TransitionPredictor p;
  p.kind_ = Kind::kLinear;
  p.map_ = map;
  return p;
}

Kernel TransitionPredictor::kernel(const Lattice& lattice, const ActionBasis& basis,
                                   const Velocity4& action, double dt_s) const {
  if (kind_ == Kind::kLearned) return prediction_kernel(*model_, basis, action, speed_scaled_);
  const Velocity4 v = kind_ == Kind::kNominal ? action : map_.predict(action);
  Eigen::Vector4d cells;
  for (int a = 0; a < 4; ++a) cells[a] = v[a] * dt_s / lattice.cell(a);
  return fractional_shift_kernel(cells);
}

bool StepRule::steady(const Demonstration& d, std::size_t t) const {
  const Velocity4& a = d.action.at(t);
  if (!scored(a)) return false;
  const auto back = static_cast<std::size_t>(std::ceil(steady_s / d.dt_s - 1e-9));
  if (t < back) return false;
  for (std::size_t i = t - back; i < t; ++i) {
    if ((d.action[i] - a).cwiseAbs().maxCoeff() > steady_tolerance) return false;
  }
  return true;
}

void TransitionMetricsOptions::validate() const {
  const auto fail = [](const char* field, double v, const char* need) {
    std::ostringstream err;
    err << "TransitionMetricsOptions: " << field << " must be " << need << " (got " << v << ")";
    throw std::invalid_argument(err.str());
  };
  if (!(steps.min_speed_mps >= 0.0)) fail("steps.min_speed_mps", steps.min_speed_mps, ">= 0");
  if (!(steps.min_yaw_rate_radps >= 0.0)) {
    fail("steps.min_yaw_rate_radps", steps.min_yaw_rate_radps, ">= 0");
  }
  if (!(steps.moving_speed_mps >= 0.0) || !std::isfinite(steps.moving_speed_mps)) {
    fail("steps.moving_speed_mps", steps.moving_speed_mps, "finite and >= 0");
  }
  if (!(steps.steady_s >= 0.0) || !std::isfinite(steps.steady_s)) {
    fail("steps.steady_s", steps.steady_s, "finite and >= 0");
  }
  if (!(steps.steady_tolerance >= 0.0) || !std::isfinite(steps.steady_tolerance)) {
    fail("steps.steady_tolerance", steps.steady_tolerance, "finite and >= 0");
  }
  if (!(table1_min_speed_mps >= 0.0)) {
    fail("table1_min_speed_mps", table1_min_speed_mps, ">= 0");
  }
  if (!(likelihood_floor > 0.0 && likelihood_floor < 1.0)) {
    fail("likelihood_floor", likelihood_floor, "in (0, 1)");
  }
  if (drop_every < 2) fail("drop_every", drop_every, ">= 2");
  observation.validate();
}

using detail::Table1Accumulator;

TransitionScore score_transition_model(const Lattice& lattice, const ActionBasis& basis,
                                       const TransitionPredictor& predictor,
                                       std::span<const Demonstration> demos,
                                       const TransitionMetricsOptions& options) {
  options.validate();
  TransitionScore score;
  Table1Accumulator all, moving;
  double sq_err = 0.0, sq_speed = 0.0, log_lik = 0.0, track = 0.0;
  double sq_err_steady = 0.0, log_lik_steady = 0.0;
  std::vector<double> scratch(lattice.size(), 0.0);
  std::vector<std::uint8_t> flags(lattice.size(), 0);
  std::vector<std::uint32_t> touched;
  touched.reserve(4096);
  const double log_floor = std::log(options.likelihood_floor);
  BeliefFilter filter(lattice, {options.observation, 1e-12});
  for (const Demonstration& d : demos) {
    d.validate();
    if (d.steps() == 0) continue;
    filter.reset(d.state[0]);
    for (std::size_t t = 0; t < d.steps(); ++t) {
      const Velocity4& a = d.action[t];
      const Kernel k = predictor.kernel(lattice, basis, a, d.dt_s);
      const Eigen::Vector4d off = expected_offset_cells(k);
      const Eigen::Vector3d q(off[0] * lattice.cell(0) / d.dt_s, off[1] * lattice.cell(1) / d.dt_s,
                              off[2] * lattice.cell(2) / d.dt_s);
      const Eigen::Vector3d v = d.executed_velocity(t).head<3>();
      const Beta beta = basis.beta(a);
      all.add(v, q, beta, options.table1_min_speed_mps);
      if (options.steps.moving(a)) moving.add(v, q, beta, options.table1_min_speed_mps);

      if (options.steps.scored(a)) {
        sq_err += (q - v).squaredNorm();
        sq_speed += v.squaredNorm();
        const SparseBelief from = SparseBelief::from_memberships(lattice.memberships(d.state[t]));
        const SparseBelief to = SparseBelief::from_memberships(lattice.memberships(d.state[t + 1]));
        predict_sparse_into(lattice, k, from, scratch, flags, touched);
        double ll = 0.0;
        for (std::size_t i = 0; i < to.size(); ++i) {
          const double p = scratch[to.index[i]];
          ll += to.prob[i] * (p > options.likelihood_floor ? std::log(p) : log_floor);
        }
        log_lik += ll;
        if (options.steps.steady(d, t)) {
          sq_err_steady += (q - v).squaredNorm();
          log_lik_steady += ll;
          ++score.steady_samples;
        }
        for (std::uint32_t c : touched) {
          scratch[c] = 0.0;
          flags[c] = 0;
        }
        touched.clear();
        ++score.samples;
      }

      // Tracking: predict with the model, withhold every drop_every-th observation.
      filter.predict(k);
      if ((t + 1) % static_cast<std::size_t>(options.drop_every) == 0) {
        const State4 truth = lattice.clamp(d.state[t + 1]);
        track += (filter.mean().head<3>() - truth.head<3>()).norm();
        ++score.tracking_steps;
      } else {
        filter.correct(d.state[t + 1]);
      }
    }
  }
  score.table1 = all.finish();
  score.table1_moving = moving.finish();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (score.samples > 0) {
    const double n = static_cast<double>(score.samples);
    score.velocity_rmse_mps = std::sqrt(sq_err / n);
    score.velocity_rmse_relative = sq_speed > 0.0 ? std::sqrt(sq_err / sq_speed) : nan;
    score.log_likelihood = log_lik / n;
  } else {
    score.velocity_rmse_mps = score.velocity_rmse_relative = score.log_likelihood = nan;
  }
  if (score.steady_samples > 0) {
    const double n = static_cast<double>(score.steady_samples);
    score.velocity_rmse_steady_mps = std::sqrt(sq_err_steady / n);
    score.log_likelihood_steady = log_lik_steady / n;
  } else {
    score.velocity_rmse_steady_mps = score.log_likelihood_steady = nan;
  }
  score.tracking_error_m =
      score.tracking_steps > 0 ? track / static_cast<double>(score.tracking_steps) : nan;
  return score;
}

TransitionComparison compare_transition_models(const Lattice& lattice, const ActionBasis& basis,
                                               const TransitionModel& learned, bool speed_scaled,
                                               const LinearVelocityMap& linear,
                                               std::span<const Demonstration> demos,
                                               const TransitionMetricsOptions& options) {
  TransitionComparison c;
  c.learned = score_transition_model(
      lattice, basis, TransitionPredictor::learned(learned, speed_scaled), demos, options);
  c.nominal =
      score_transition_model(lattice, basis, TransitionPredictor::nominal(), demos, options);
  c.linear =
      score_transition_model(lattice, basis, TransitionPredictor::linear(linear), demos, options);
  return c;
}

}  // namespace dvpf::core
