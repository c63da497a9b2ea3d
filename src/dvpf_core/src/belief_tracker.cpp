#include "dvpf/core/belief_tracker.hpp"

#include <cmath>
#include <stdexcept>

#include "dvpf/core/duration.hpp"
#include "dvpf/core/transition_learner.hpp"

namespace dvpf::core {

BeliefFilter BeliefTracker::make_filter(const DynamicsModel& model, const Options& options) {
  const Lattice lattice(model.lattice);
  BeliefFilter::Options fo;
  fo.observation = ObservationModel::from_lattice(lattice, options.observation_cell_fraction);
  fo.observation.gate_sigma = options.gate_sigma;
  fo.prune_threshold = options.prune_threshold;
  return BeliefFilter(lattice, fo);
}

BeliefTracker::BeliefTracker(const DynamicsModel& model, const Options& options)
    : model_(model), options_(options), basis_(model.scale), filter_(make_filter(model, options)) {
  if (!(model.dt_s > 0.0) || !std::isfinite(model.dt_s)) {
    throw std::invalid_argument("BeliefTracker: model dt_s must be finite and > 0");
  }
}

void BeliefTracker::set_model(const DynamicsModel& model) {
  const bool lattice_changed = !(model.lattice == model_.lattice);
  basis_ = ActionBasis(model.scale);
  if (!(model.dt_s > 0.0) || !std::isfinite(model.dt_s)) {
    throw std::invalid_argument("BeliefTracker: model dt_s must be finite and > 0");
  }
  if (lattice_changed) {
    filter_ = make_filter(model, options_);
    initialised_ = false;
  }
  model_ = model;
}

bool BeliefTracker::on_command(std::int64_t t_ns, const Velocity4& command) {
  if (!command.allFinite()) {
    ++counters_.rejected_commands;
    return false;
  }
  last_command_ns_ = t_ns;
  command_ = command;
  return true;
}

bool BeliefTracker::on_pose(std::int64_t t_ns, const State4& pose) {
  if (!pose.allFinite()) {
    ++counters_.rejected_poses;
    return false;
  }
  if (initialised_ && t_ns < last_pose_ns_) {
    behind_run_ = (behind_run_ > 0 && t_ns >= behind_last_ns_) ? behind_run_ + 1 : 1;
    behind_last_ns_ = t_ns;
    if (options_.timeline_reset_after == 0 || behind_run_ < options_.timeline_reset_after) {
      ++counters_.rejected_poses;
      return false;
    }
    ++counters_.timeline_resets;  // the newest stamp was the outlier: restart from this pose
    initialised_ = false;
  }
  behind_run_ = 0;
  ++counters_.poses;
  if (!filter_.lattice().contains(pose)) ++counters_.clamped_poses;
  if (!initialised_ || t_ns - last_pose_ns_ > options_.max_gap_ns) {
    filter_.reset(pose);
    initialised_ = true;
    last_step_ns_ = t_ns;
    last_pose_ns_ = t_ns;
    ++counters_.filter_steps;
    return true;
  }
  last_pose_ns_ = t_ns;
  const std::int64_t dt_ns = to_nanos(model_.dt_s);
  const std::int64_t steps = (t_ns - last_step_ns_) / dt_ns;
  if (steps < 1) return false;
  const bool fresh =
      last_command_ns_.has_value() && t_ns - *last_command_ns_ <= options_.command_timeout_ns;
  const Velocity4 action = fresh ? command_ : Velocity4::Zero();
  const Kernel kernel = prediction_kernel(model_.transition, basis_, action, model_.speed_scaled);
  // A gap of several model steps is predicted step by step (bounded by max_gap_ns).
  for (std::int64_t i = 0; i < steps; ++i) filter_.predict(kernel);
  if (filter_.correct(pose).reinitialised) ++counters_.reinitialisations;
  last_step_ns_ += steps * dt_ns;
  ++counters_.filter_steps;
  return true;
}

}  // namespace dvpf::core
