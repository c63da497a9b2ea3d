// Metrics of a rollout against the demonstration it should reproduce that a stalled, a
// backwards or a hovering rollout cannot pass: progress along the demonstrated path, the
// stuck fraction, take-off and landing reproduced. The symmetric deviation and the paper's
// metrics (rollout.hpp) sit beside them in RolloutScore.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/lattice.hpp"

namespace dvpf::core {

struct PathMetricOptions {
  /// The demonstrated path is decimated to points at least this far apart (x, y, z) before
  /// its arc length is measured: position-hold jitter during hovers then adds no length.
  double path_spacing_m = 0.2;
  /// A rollout point advances along the path only when it is within this distance of it.
  double on_path_m = 0.3;
  /// Stuck: a window of stuck_window_s whose net displacement (x, y, z) is below
  /// stuck_displacement_m.
  double stuck_window_s = 2.0;
  double stuck_displacement_m = 0.3;
  /// A demonstration takes off when it starts within phase_floor_m of its lowest z and its
  /// cruise altitude (90th percentile of z) is at least phase_min_rise_m above the start; it
  /// lands when it ends so (measured from its end).
  double phase_floor_m = 0.1;
  double phase_min_rise_m = 0.3;
  /// A rollout reproduces the take-off when it climbs to at least phase_fraction of the
  /// demonstration's rise; it reproduces the landing when it first reached that altitude and
  /// ends within (1 - phase_fraction) of the rise above the demonstration's end altitude and
  /// within landing_radius_m (x, y) of the demonstrated touchdown.
  double phase_fraction = 0.8;
  double landing_radius_m = 0.5;

  /// Throws std::invalid_argument naming the field (non-positive or non-finite values,
  /// phase_fraction outside (0, 1)).
  void validate() const;
};

/// The demonstrated path decimated (see path_spacing_m): first point kept, then every point
/// at least spacing_m from the last kept one, and the last point.
std::vector<Eigen::Vector3d> decimate_path(std::span<const State4> path, double spacing_m);

/// Arc length (m) of the decimated path.
double path_arc_length(std::span<const State4> path, const PathMetricOptions& options = {});

/// Fraction of the demonstrated path's (decimated) arc length the rollout flew along it, in
/// order and in its direction, in [0, 1]: the longest in-order alignment of rollout steps with
/// path segments (a weighted longest common subsequence), where a step matches a segment when
/// it ends within on_path_m of it and moves along it (positive dot product), each step matches
/// one segment (steps longer than half path_spacing_m are split) and each segment counts once.
/// Laps flown again cannot count twice, a rollout cannot skip ahead to where the path passes
/// the same place later and keep the laps in between, and a brief excursion (a dip towards a
/// landing spot the laps pass over) costs only its own length. Stalled (also oscillating in
/// place): ~0 (the segments within on_path_m of the spot); backwards: ~0; the whole path in
/// order: ~1. A path with zero length gives 1 when the rollout stays within on_path_m of it,
/// else 0. O(|rollout| * |path| / spacing). Throws std::invalid_argument on an empty path or
/// rollout.
double path_progress(std::span<const State4> rollout, std::span<const State4> path,
                     const PathMetricOptions& options = {});

/// Fraction of windows of stuck_window_s (every start step, overlapping) whose net
/// displacement is below stuck_displacement_m. A rollout shorter than the window is one
/// window from its first to its last state. Throws std::invalid_argument on dt_s <= 0 or no
/// states.
double stuck_fraction(std::span<const State4> states, double dt_s,
                      const PathMetricOptions& options = {});

/// Whether a demonstration takes off / lands (see PathMetricOptions).
bool has_takeoff(std::span<const State4> path, const PathMetricOptions& options = {});
bool has_landing(std::span<const State4> path, const PathMetricOptions& options = {});
/// Whether the rollout reproduces the path's take-off / landing. False when the path has none.
bool takeoff_reproduced(std::span<const State4> rollout, std::span<const State4> path,
                        const PathMetricOptions& options = {});
bool landing_reproduced(std::span<const State4> rollout, std::span<const State4> path,
                        const PathMetricOptions& options = {});

/// Every metric of one rollout against its demonstration. Deviations and the maximum
/// acceleration are normalised by the lattice diagonal (Table 2's units).
struct RolloutScore {
  double to_path = 0.0;       ///< the paper's deviation: rollout -> path
  double coverage = 0.0;      ///< path -> rollout
  double symmetric = 0.0;     ///< (to_path + coverage) / 2
  double time_aligned = 0.0;  ///< time_aligned_deviation
  double max_accel = 0.0;     ///< per step^2
  double progress = 0.0;      ///< path_progress
  double stuck_fraction = 0.0;
  bool takeoff_applicable = false;  ///< the demonstration takes off
  bool takeoff = false;
  bool landing_applicable = false;  ///< the demonstration lands
  bool landing = false;
};

/// Scores a rollout (states at demo.dt_s) against demo.state. Throws std::invalid_argument on
/// an empty rollout or demonstration, or bad options.
RolloutScore score_rollout(const Lattice& lattice, std::span<const State4> rollout,
                           const Demonstration& demo, const PathMetricOptions& options = {});

}  // namespace dvpf::core
