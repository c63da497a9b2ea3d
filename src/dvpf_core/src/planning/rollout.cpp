#include "dvpf/core/rollout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

namespace dvpf::core {
namespace {

double point_segment_distance_sq(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len_sq = ab.squaredNorm();
  double t = len_sq > 0.0 ? (p - a).dot(ab) / len_sq : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).squaredNorm();
}

}  // namespace

KinematicPlant::KinematicPlant(double lag_s) : lag_s_(lag_s) {
  if (!(lag_s >= 0.0) || !std::isfinite(lag_s)) {
    std::ostringstream os;
    os << "KinematicPlant: lag_s " << lag_s << " must be finite and >= 0";
    throw std::invalid_argument(os.str());
  }
}

void KinematicPlant::set_bounds(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m) {
  if (!min_m.allFinite() || !max_m.allFinite() || !(min_m.array() < max_m.array()).all()) {
    throw std::invalid_argument("KinematicPlant::set_bounds: need finite min_m < max_m");
  }
  bounded_ = true;
  min_m_ = min_m;
  max_m_ = max_m;
}

void KinematicPlant::set_bounds(const Lattice& lattice) {
  const LatticeSpec& s = lattice.spec();
  set_bounds(Eigen::Vector3d(s.x.min_m, s.y.min_m, s.z.min_m),
             Eigen::Vector3d(s.x.max_m, s.y.max_m, s.z.max_m));
}

void KinematicPlant::reset(const State4& /*start*/) { velocity_ = Velocity4::Zero(); }

State4 KinematicPlant::step(const State4& state, const Velocity4& command, double dt_s) {
  if (lag_s_ > 0.0) {
    velocity_ += (command - velocity_) * (1.0 - std::exp(-dt_s / lag_s_));
  } else {
    velocity_ = command;
  }
  State4 next = state + velocity_ * dt_s;
  next[3] = wrap_angle(next[3]);
  if (bounded_) {
    for (int i = 0; i < 3; ++i) {
      if (next[i] < min_m_[i] || next[i] > max_m_[i]) {
        next[i] = std::clamp(next[i], min_m_[i], max_m_[i]);
        velocity_[i] = 0.0;
      }
    }
  }
  return next;
}

std::vector<State4> rollout(VelocityPolicy& policy, Plant& plant, const State4& start,
                            std::size_t steps, double dt_s) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) {
    std::ostringstream os;
    os << "rollout: dt_s " << dt_s << " must be finite and > 0";
    throw std::invalid_argument(os.str());
  }
  if (!start.allFinite()) throw std::invalid_argument("rollout: non-finite start state");
  std::vector<State4> states;
  states.reserve(steps + 1);
  states.push_back(start);
  policy.reset(start);
  plant.reset(start);
  for (std::size_t t = 0; t < steps; ++t) {
    const Velocity4 cmd = policy.command(states.back());
    states.push_back(plant.step(states.back(), cmd, dt_s));
  }
  return states;
}

double trajectory_deviation(const Lattice& lattice, std::span<const State4> rollout_states,
                            std::span<const State4> path) {
  if (rollout_states.empty() || path.empty())
    throw std::invalid_argument("trajectory_deviation: empty rollout or path");
  double sum = 0.0;
  for (const State4& s : rollout_states) {
    const Eigen::Vector3d p = s.head<3>();
    double best = std::numeric_limits<double>::infinity();
    if (path.size() == 1) best = (path[0].head<3>() - p).squaredNorm();
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      best = std::min(best, point_segment_distance_sq(p, path[i].head<3>(), path[i + 1].head<3>()));
    }
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(rollout_states.size()) / lattice.diagonal_m();
}

double time_aligned_deviation(const Lattice& lattice, std::span<const State4> rollout_states,
                              std::span<const State4> path) {
  if (rollout_states.empty() || path.empty())
    throw std::invalid_argument("time_aligned_deviation: empty rollout or path");
  double sum = 0.0;
  for (std::size_t t = 0; t < rollout_states.size(); ++t) {
    const State4& p = path[std::min(t, path.size() - 1)];
    sum += (rollout_states[t].head<3>() - p.head<3>()).norm();
  }
  return sum / static_cast<double>(rollout_states.size()) / lattice.diagonal_m();
}

double max_acceleration(const Lattice& lattice, std::span<const State4> rollout_states) {
  double best = 0.0;
  for (std::size_t t = 1; t + 1 < rollout_states.size(); ++t) {
    const Eigen::Vector3d a = rollout_states[t + 1].head<3>() - 2.0 * rollout_states[t].head<3>() +
                              rollout_states[t - 1].head<3>();
    best = std::max(best, a.norm());
  }
  return best / lattice.diagonal_m();
}

namespace {

// Running sums of MetricMeans.
struct MetricSums {
  double deviation = 0.0, max_accel = 0.0, coverage = 0.0, to_path = 0.0, symmetric = 0.0,
         progress = 0.0, stuck = 0.0;
  std::size_t rollouts = 0, takeoff_n = 0, takeoff_ok = 0, landing_n = 0, landing_ok = 0;

  void add(const RolloutScore& r, DeviationMetric metric) {
    switch (metric) {
      case DeviationMetric::kToPath:
        deviation += r.to_path;
        break;
      case DeviationMetric::kSymmetric:
        deviation += r.symmetric;
        break;
      case DeviationMetric::kTimeAligned:
        deviation += r.time_aligned;
        break;
    }
    max_accel += r.max_accel;
    coverage += r.coverage;
    to_path += r.to_path;
    symmetric += r.symmetric;
    progress += r.progress;
    stuck += r.stuck_fraction;
    ++rollouts;
    takeoff_n += r.takeoff_applicable ? 1 : 0;
    takeoff_ok += r.takeoff ? 1 : 0;
    landing_n += r.landing_applicable ? 1 : 0;
    landing_ok += r.landing ? 1 : 0;
  }
  void add(const MetricSums& o) {
    deviation += o.deviation;
    max_accel += o.max_accel;
    coverage += o.coverage;
    to_path += o.to_path;
    symmetric += o.symmetric;
    progress += o.progress;
    stuck += o.stuck;
    rollouts += o.rollouts;
    takeoff_n += o.takeoff_n;
    takeoff_ok += o.takeoff_ok;
    landing_n += o.landing_n;
    landing_ok += o.landing_ok;
  }
  void mean_into(MetricMeans& m) const {
    m.rollouts = rollouts;
    if (rollouts == 0) return;
    const double n = static_cast<double>(rollouts);
    m.deviation = deviation / n;
    m.max_accel = max_accel / n;
    m.coverage = coverage / n;
    m.to_path = to_path / n;
    m.symmetric = symmetric / n;
    m.progress = progress / n;
    m.stuck_fraction = stuck / n;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    m.takeoff_rate =
        takeoff_n > 0 ? static_cast<double>(takeoff_ok) / static_cast<double>(takeoff_n) : nan;
    m.landing_rate =
        landing_n > 0 ? static_cast<double>(landing_ok) / static_cast<double>(landing_n) : nan;
  }
};

}  // namespace

PolicyMetrics evaluate_policy(const Lattice& lattice, VelocityPolicy& policy, Plant& plant,
                              std::span<const Demonstration> demos, const RolloutOptions& options,
                              const RolloutObserver& observer) {
  if (options.seeds < 1) throw std::invalid_argument("evaluate_policy: seeds must be >= 1");
  if (!(options.start_noise_m >= 0.0) || !(options.start_noise_yaw_rad >= 0.0))
    throw std::invalid_argument("evaluate_policy: start noise must be >= 0");
  options.path.validate();
  PolicyMetrics m;
  MetricSums all;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (std::size_t di = 0; di < demos.size(); ++di) {
    const Demonstration& d = demos[di];
    d.validate();
    MetricSums sums;
    if (!d.state.empty()) {
      const std::size_t steps = options.steps > 0 ? options.steps : d.steps();
      const double dt = options.dt_s > 0.0 ? options.dt_s : d.dt_s;
      Demonstration scored_against = d;
      scored_against.dt_s = dt;
      for (int k = 0; k < options.seeds; ++k) {
        State4 start = d.state.front();
        for (int i = 0; i < 3; ++i) start[i] += options.start_noise_m * normal(rng);
        start[3] = wrap_angle(start[3] + options.start_noise_yaw_rad * normal(rng));
        const std::vector<State4> states = rollout(policy, plant, start, steps, dt);
        sums.add(score_rollout(lattice, states, scored_against, options.path), options.deviation);
        if (observer) observer(di, k, states);
      }
    }
    MetricMeans per;
    sums.mean_into(per);
    m.per_demo.push_back(per);
    all.add(sums);
  }
  all.mean_into(m);
  return m;
}

std::string format_table2(const Table2& table, const std::string& domain) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%-24s | %-33s | %-33s\n%-24s | %16s %16s | %16s %16s\n%-24s | %16.4f %16.4f | "
                "%16.4f %16.4f\n",
                "Experimental domain", "Deep Vector Policy Fields", "Vanilla QMDP RCNN (discrete)",
                "", "Traj. deviation", "Max acceleration", "Traj. deviation", "Max acceleration",
                domain.c_str(), table.dvpf.deviation, table.dvpf.max_accel, table.vanilla.deviation,
                table.vanilla.max_accel);
  return buf;
}

}  // namespace dvpf::core
