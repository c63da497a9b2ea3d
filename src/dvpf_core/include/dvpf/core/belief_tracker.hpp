// Online belief tracking: the BP filter driven by a pose stream and the commanded velocity.
// This is the logic of the belief tracker node, free of DDS and clocks (time is an argument).
#pragma once

#include <cstdint>
#include <optional>

#include "dvpf/core/action_basis.hpp"
#include "dvpf/core/belief_filter.hpp"
#include "dvpf/core/transition_model.hpp"

namespace dvpf::core {

/// Runs one filter step (predict with the commanded action mix, correct with the latest pose)
/// every model step dt_s of pose time. Poses arrive faster (100 Hz); the ones between filter
/// steps only refresh the latest observation. A command older than command_timeout_ns counts
/// as zero velocity (the uniform action mix).
///
/// Bad input (non-finite pose or command, time going backwards) is rejected, counted and
/// leaves the belief unchanged; it never throws. Time going backwards for good (a pose stamped
/// far in the future was accepted, or the source restarted its clock): after
/// timeline_reset_after consecutive poses stamped before the newest one, each not before the
/// one preceding it, the tracker takes them as the timeline and restarts from the latest, so a
/// single bad stamp cannot lock it out.
class BeliefTracker {
 public:
  struct Options {
    double observation_cell_fraction = 0.35;  ///< observation sigma in cells
    double gate_sigma = 5.0;
    double prune_threshold = 1e-10;
    std::int64_t command_timeout_ns = 500'000'000;
    /// After a pose gap longer than this the belief restarts from the next pose.
    std::int64_t max_gap_ns = 1'000'000'000;
    /// Consecutive, mutually ordered poses stamped before the newest accepted one after which
    /// they are taken as the timeline (0: never; 50 = 0.5 s of a 100 Hz stream).
    std::uint32_t timeline_reset_after = 50;
  };

  struct Counters {
    std::uint64_t poses = 0;
    std::uint64_t filter_steps = 0;
    std::uint64_t reinitialisations = 0;
    std::uint64_t rejected_poses = 0;
    std::uint64_t rejected_commands = 0;
    std::uint64_t clamped_poses = 0;
    std::uint64_t timeline_resets = 0;  ///< restarts on a stream behind the newest stamp
  };

  /// Throws std::invalid_argument on an unusable model (see Lattice, ActionBasis).
  BeliefTracker(const DynamicsModel& model, const Options& options);

  /// Replaces the model (a new latched transition model). The belief restarts from the next
  /// pose when the lattice changed.
  void set_model(const DynamicsModel& model);
  const DynamicsModel& model() const { return model_; }

  /// A velocity command (world frame) sent at t_ns. Returns false when rejected.
  bool on_command(std::int64_t t_ns, const Velocity4& command);
  /// A pose observation at t_ns. Returns true when a filter step ran (a new belief).
  bool on_pose(std::int64_t t_ns, const State4& pose);

  bool initialised() const { return initialised_; }
  const SparseBelief& belief() const { return filter_.belief(); }
  State4 mean() const { return filter_.mean(); }
  std::int64_t belief_time_ns() const { return last_step_ns_; }
  const Counters& counters() const { return counters_; }
  const Lattice& lattice() const { return filter_.lattice(); }

 private:
  static BeliefFilter make_filter(const DynamicsModel& model, const Options& options);

  DynamicsModel model_;
  Options options_;
  ActionBasis basis_;
  BeliefFilter filter_;
  bool initialised_ = false;
  std::int64_t last_step_ns_ = 0;
  std::int64_t last_pose_ns_ = 0;
  std::uint32_t behind_run_ = 0;  ///< consecutive ordered poses stamped before last_pose_ns_
  std::int64_t behind_last_ns_ = 0;
  std::optional<std::int64_t> last_command_ns_;
  Velocity4 command_ = Velocity4::Zero();
  Counters counters_;
};

}  // namespace dvpf::core
