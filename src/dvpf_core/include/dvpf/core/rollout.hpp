// Policy rollouts on a plant and the paper's Table 2 metrics (trajectory deviation, maximum
// acceleration, both normalised by the lattice diagonal).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/lattice.hpp"
#include "dvpf/core/path_metrics.hpp"
#include "dvpf/core/qmdp_policy.hpp"

namespace dvpf::core {

/// The system a policy drives. step() advances by dt_s under a velocity command and returns
/// the new (observed) state. The quadrotor simulator plugs in here.
class Plant {
 public:
  virtual ~Plant() = default;
  /// Called at the start of each rollout (clear internal state, e.g. the current velocity).
  virtual void reset(const State4& start) = 0;
  virtual State4 step(const State4& state, const Velocity4& command, double dt_s) = 0;
};

/// A kinematic point: x += v dt (yaw wrapped), with an optional first-order velocity lag
/// v += (command - v) (1 - exp(-dt / lag_s)); lag_s = 0 executes the command exactly.
/// The velocity starts at zero on reset() when lagged.
class KinematicPlant : public Plant {
 public:
  /// Throws std::invalid_argument on a negative or non-finite lag.
  explicit KinematicPlant(double lag_s = 0.0);
  /// Keeps x, y, z inside [min_m, max_m] (walls and the ground): a step that would leave the
  /// box ends on its face and the velocity component into the face is zeroed. Typically the
  /// lattice bounds (the modelled world). Throws std::invalid_argument unless min < max.
  void set_bounds(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m);
  /// Bounds from a lattice's metric axes.
  void set_bounds(const Lattice& lattice);
  void reset(const State4& start) override;
  State4 step(const State4& state, const Velocity4& command, double dt_s) override;
  const Velocity4& velocity() const { return velocity_; }

 private:
  double lag_s_;
  bool bounded_ = false;
  Eigen::Vector3d min_m_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m_ = Eigen::Vector3d::Zero();
  Velocity4 velocity_ = Velocity4::Zero();
};

/// Rolls a policy out: states[0] = start, states[t+1] = plant.step(states[t],
/// policy.command(states[t]), dt_s). Returns steps + 1 states. Throws std::invalid_argument on
/// dt_s <= 0 or a non-finite start.
std::vector<State4> rollout(VelocityPolicy& policy, Plant& plant, const State4& start,
                            std::size_t steps, double dt_s);

/// Mean over the rollout's points of the distance (x, y, z in metres) to the demonstrated path
/// as a polyline, divided by lattice.diagonal_m(). Yaw is not part of the distance.
/// O(|rollout| * |path|). Throws std::invalid_argument on an empty path or rollout.
double trajectory_deviation(const Lattice& lattice, std::span<const State4> rollout,
                            std::span<const State4> path);

/// Maximum acceleration in normalised units of distance per step^2:
///   max_t |p_{t+1} - 2 p_t + p_{t-1}| / lattice.diagonal_m()   (x, y, z).
/// Per step^2, i.e. |dv| * dt / diagonal; multiply by 1 / dt^2 for per s^2. 0 for < 3 states.
double max_acceleration(const Lattice& lattice, std::span<const State4> rollout);

/// Time-aligned variant: mean over t of |p_rollout(t) - p_path(min(t, end))| / diagonal.
/// Penalises a rollout that stalls on the path or runs at the wrong speed.
double time_aligned_deviation(const Lattice& lattice, std::span<const State4> rollout,
                              std::span<const State4> path);

/// How evaluate_policy measures deviation.
enum class DeviationMetric {
  /// trajectory_deviation: rollout points to the path polyline (the paper's wording; a
  /// rollout that stalls on the path scores well).
  kToPath,
  /// (rollout -> path + path -> rollout) / 2: also requires the rollout to cover the path.
  kSymmetric,
  /// time_aligned_deviation.
  kTimeAligned,
};

struct RolloutOptions {
  /// Rollout length; 0: as long as the demonstration.
  std::size_t steps = 0;
  /// Step; 0: the demonstration's dt_s.
  double dt_s = 0.0;
  /// Rollouts per demonstration, from start states near the demonstration's start.
  int seeds = 5;
  /// Start = demo start + N(0, start_noise_m^2) on x, y, z and N(0, start_noise_yaw_rad^2) on
  /// yaw (the first rollout of each demonstration uses the same noise scheme; seeded).
  double start_noise_m = 0.05;
  double start_noise_yaw_rad = 0.05;
  std::uint64_t seed = 1;
  DeviationMetric deviation = DeviationMetric::kToPath;
  /// Thresholds of progress, stuck fraction, take-off and landing.
  PathMetricOptions path;
};

/// Means over rollouts (of one demonstration, or of all). deviation is the mean of the chosen
/// DeviationMetric; to_path, coverage (path -> rollout: small only when the rollout flies the
/// whole path), symmetric ((to_path + coverage) / 2), max_accel, progress and stuck_fraction
/// the means of RolloutScore's fields; takeoff_rate / landing_rate the fraction of rollouts
/// that reproduce the take-off / landing among those whose demonstration has one (NaN when
/// none has).
struct MetricMeans {
  double deviation = 0.0;
  double max_accel = 0.0;
  double coverage = 0.0;
  double to_path = 0.0;
  double symmetric = 0.0;
  double progress = 0.0;
  double stuck_fraction = 0.0;
  double takeoff_rate = std::numeric_limits<double>::quiet_NaN();
  double landing_rate = std::numeric_limits<double>::quiet_NaN();
  std::size_t rollouts = 0;
};

/// MetricMeans over every rollout, and per demonstration (in the order given).
struct PolicyMetrics : MetricMeans {
  std::vector<MetricMeans> per_demo;
};

/// Sees every rollout of evaluate_policy: the demonstration's index, the seed index
/// (0 .. seeds - 1) and the rolled-out states (steps + 1, the start first).
using RolloutObserver =
    std::function<void(std::size_t demo, int seed, std::span<const State4> states)>;

/// Rolls the policy out `seeds` times per demonstration and averages the metrics. The same
/// options give the same start states for every policy (paired comparison). `observer`
/// (optional) is called after each rollout, e.g. to record the trajectories.
PolicyMetrics evaluate_policy(const Lattice& lattice, VelocityPolicy& policy, Plant& plant,
                              std::span<const Demonstration> demos, const RolloutOptions& options,
                              const RolloutObserver& observer = {});

/// The paper's Table 2 for one experimental domain: DVPF beside the vanilla QMDP-RCNN.
struct Table2 {
  PolicyMetrics dvpf;
  PolicyMetrics vanilla;
};

/// Table 2 as aligned text (one header, one row), e.g. for a report.
std::string format_table2(const Table2& table, const std::string& domain = "");

}  // namespace dvpf::core
