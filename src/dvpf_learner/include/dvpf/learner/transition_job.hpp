// The transition-learning job behind `dvpf_learn transition`: train the kernels on
// demonstrations, evaluate paper Table 1, and format the results. No argument parsing and no
// file access here, so tests run the job directly.
#pragma once

#include <cstddef>
#include <functional>
#include <ostream>
#include <span>
#include <string>

#include "dvpf/core/demonstration.hpp"
#include "dvpf/core/transition_learner.hpp"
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
};

/// Trains on `demos` (already resampled to config.dt_s) with config.lattice and
/// config.training (skipping near-zero actions, see io::DvpfConfig::min_speed_mps), then
/// evaluates Table 1 on the same demonstrations (as the paper does).
/// `progress` is called after every epoch; it may throw to abort (e.g. io::StopRequested).
/// Throws std::invalid_argument when a demonstration's dt_s differs from config.dt_s or no
/// training sample can be built.
TransitionJobResult learn_transitions(
    std::span<const core::Demonstration> demos, const io::DvpfConfig& config,
    const std::function<void(const core::TransitionEpochReport&)>& progress = {});

/// Table 1 in the paper's layout: one row of cosines for +x -x +y -y +z -z +yaw -yaw and
/// "all", and one row of sample counts ("-" for an action with no samples).
std::string format_table1(const core::Table1& table);

/// The metrics JSON:
///   {"table1": {"+x": c, ..., "-yaw": c, "all": c},   (null for an action with no samples)
///    "samples": n,                                     (samples scored in Table 1)
///    "counts": {"+x": n, ...},                         (per dominant action)
///    "training_samples": n, "skipped_samples": n, "clamped_states": n, "final_loss": x,
///    "lattice": {...}, "dt_s": x, "epochs": n}
void write_metrics_json(std::ostream& out, const TransitionJobResult& result,
                        const io::DvpfConfig& config);

}  // namespace dvpf::learner
