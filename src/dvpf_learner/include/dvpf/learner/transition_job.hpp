// The transition-learning job behind `dvpf_learn transition`: train the kernels on
// demonstrations, evaluate paper Table 1, and format the results. No argument parsing and no
// file access here, so tests run the job directly.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <ostream>
#include <span>
#include <string>

#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/transition_learner.hpp"
#include "dvpf/core/transition_metrics.hpp"
#include "dvpf/core/transition_model.hpp"
#include "dvpf/io/config.hpp"

namespace dvpf::learner {

struct TransitionJobResult {
  core::DynamicsModel model;
  core::Table1 table1;               ///< evaluated on the training demonstrations
  std::size_t training_samples = 0;  ///< teacher-forced (o_t, a_t, o_t+1) pairs
  std::size_t skipped_samples = 0;   ///< near-zero actions not trained on
  std::size_t clamped_states = 0;    ///< observations outside the lattice (clamped)
  double final_loss = 0.0;           ///< mean loss of the last epoch (NaN with 0 epochs)
  /// False when some training demonstration's actions are executed velocities (a CSV without
  /// commanded columns): Table 1's cosine is then not evidence of learning.
  bool commanded_actions = true;
  /// The least-squares baseline, fitted to the training demonstrations' scored steps.
  core::LinearVelocityMap linear;
  /// Learned, nominal and linear models on the training demonstrations (score_transitions).
  std::optional<core::TransitionComparison> train;
  /// The same on held-out demonstrations (`--eval-demos`), when given.
  std::optional<core::TransitionComparison> eval;
};

/// The metrics options of a config: its observation model and its near-zero action rule.
core::TransitionMetricsOptions metrics_options(const io::DvpfConfig& config);

/// Trains on `demos` (already resampled to config.dt_s) with config.lattice and
/// config.training (skipping near-zero actions, see io::DvpfConfig::min_speed_mps), then
/// evaluates Table 1 on the same demonstrations (as the paper does).
/// `progress` is called after every epoch; it may throw to abort (e.g. io::StopRequested).
/// Throws std::invalid_argument when a demonstration's dt_s differs from config.dt_s or no
/// training sample can be built.
TransitionJobResult learn_transitions(
    std::span<const core::Demonstration> demos, const io::DvpfConfig& config,
    const std::function<void(const core::TransitionEpochReport&)>& progress = {});

/// The learned model of `result` beside the nominal model and result.linear on `demos` (the
/// training demonstrations for result.train, held-out ones for result.eval). Throws
/// std::invalid_argument when a demonstration's dt_s differs from config.dt_s.
core::TransitionComparison score_transitions(const TransitionJobResult& result,
                                             std::span<const core::Demonstration> demos,
                                             const io::DvpfConfig& config);

/// The warning for demonstrations whose actions are executed velocities, or "" when every
/// demonstration carries commanded velocities.
std::string executed_action_warning(std::span<const core::Demonstration> demos);

/// Table 1 in the paper's layout: one row of cosines for +x -x +y -y +z -z +yaw -yaw and
/// "all", and one row of sample counts ("-" for an action with no samples).
std::string format_table1(const core::Table1& table);

/// The learned, nominal and linear models side by side: Table 1's "all" over every step and
/// over moving steps, the velocity RMSE (m/s and relative), the log-likelihood and the
/// tracking error. `title` names the data ("training demonstrations", ...).
std::string format_comparison(const core::TransitionComparison& c, const std::string& title);

/// The metrics JSON:
///   {"table1": {"+x": c, ..., "-yaw": c, "all": c},   (null for an action with no samples)
///    "samples": n,                                     (samples scored in Table 1)
///    "counts": {"+x": n, ...},                         (per dominant action)
///    "training_samples": n, "skipped_samples": n, "clamped_states": n, "final_loss": x,
///    "lattice": {...}, "dt_s": x, "epochs": n,
///    "table1_moving": {...},        (as table1, over moving steps: commanded speed >= 0.2 m/s)
///    "commanded_actions": b, "warnings": ["..."],
///    "train": {"learned": M, "nominal": M, "linear": M, "samples": n, "tracking_steps": n},
///    "eval": {...}}                 (the same over --eval-demos; absent without them)
///   with M = {"cosine_all": c, "cosine_moving": c, "velocity_rmse_mps": r,
///             "velocity_rmse_relative": r, "log_likelihood": l, "tracking_error_m": e,
///             "table1": {...}, "table1_moving": {...}}
///   (train/eval only when result.train/result.eval are set).
void write_metrics_json(std::ostream& out, const TransitionJobResult& result,
                        const io::DvpfConfig& config);

}  // namespace dvpf::learner
