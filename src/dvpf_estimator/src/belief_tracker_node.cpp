#include "dvpf/estimator/belief_tracker_node.hpp"

#include <exception>

#include "dvpf/core/nominal_model.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/io/model_file.hpp"
#include "dvpf/msg_codec/conversions.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf::estimator {

std::optional<core::DynamicsModel> initial_model(const BeliefTrackerParams& params) {
  if (!params.model_file.empty()) return io::load_dynamics_model(params.model_file);
  if (params.wait_for_model) return std::nullopt;
  return core::nominal_dynamics_model(params.lattice, params.dt_s, params.nominal_move_probability);
}

BeliefTrackerNode::BeliefTrackerNode(const BeliefTrackerParams& params,
                                     std::optional<core::DynamicsModel> model,
                                     transport::Participant& participant)
    : params_(params) {
  if (model) {
    tracker_ = std::make_unique<core::BeliefTracker>(*model, params_.tracker);
    stats_.has_model = true;
  }
  belief_pub_ =
      participant.create_publisher<msg::SparseBelief>(topics::kBelief, topics::pose_qos());
  if (params_.publish_estimate) {
    estimate_pub_ =
        participant.create_publisher<msg::Odometry>(topics::kEstimate, topics::pose_qos());
  }
  transport::SubscriberOptions<msg::TransitionModel> mo;
  mo.on_message = [this](const msg::TransitionModel& m) { on_model(m); };
  mo.on_rejected = [this](const std::string& p) { on_rejected(topics::kTransitionModel, p); };
  model_sub_ = participant.create_subscriber<msg::TransitionModel>(topics::kTransitionModel,
                                                                   topics::model_qos(), mo);
  transport::SubscriberOptions<msg::VelocityCommand> co;
  co.on_message = [this](const msg::VelocityCommand& m) { on_command(m); };
  co.on_rejected = [this](const std::string& p) { on_rejected(topics::kVelocityCommand, p); };
  command_sub_ = participant.create_subscriber<msg::VelocityCommand>(topics::kVelocityCommand,
                                                                     topics::command_qos(), co);
  transport::SubscriberOptions<msg::PoseStamped> po;
  po.on_message = [this](const msg::PoseStamped& m) { on_pose(m); };
  po.on_rejected = [this](const std::string& p) { on_rejected(topics::kPose, p); };
  pose_sub_ =
      participant.create_subscriber<msg::PoseStamped>(topics::kPose, topics::pose_qos(), po);
}

BeliefTrackerNode::~BeliefTrackerNode() {
  // Subscribers first: no callback may run into a half-destroyed node.
  pose_sub_.reset();
  command_sub_.reset();
  model_sub_.reset();
}

BeliefTrackerNodeStats BeliefTrackerNode::stats() const {
  std::lock_guard lock(mutex_);
  BeliefTrackerNodeStats s = stats_;
  if (tracker_) {
    s.filter_steps = tracker_->counters().filter_steps;
    s.reinitialisations = tracker_->counters().reinitialisations;
    s.timeline_resets = tracker_->counters().timeline_resets;
  }
  return s;
}

void BeliefTrackerNode::on_rejected(const char* topic, const std::string& problem) {
  std::lock_guard lock(mutex_);
  const std::string t(topic);
  if (t == topics::kPose) {
    ++stats_.poses_received;
    ++stats_.poses_rejected;
  } else if (t == topics::kVelocityCommand) {
    ++stats_.commands_received;
    ++stats_.commands_rejected;
  } else {
    ++stats_.models_received;
    ++stats_.models_rejected;
  }
  stats_.last_problem = t + ": " + problem;
  if (problem_log_.count()) {
    io::log_warn("rejected a message on ", t, " (", problem_log_.occurrences(),
                 " so far): ", problem);
  }
}

void BeliefTrackerNode::on_command(const msg::VelocityCommand& m) {
  std::lock_guard lock(mutex_);
  ++stats_.commands_received;
  const core::Velocity4 v = msg_codec::to_velocity(m);
  if (tracker_ && !tracker_->on_command(m.header.stamp_ns, v)) {
    ++stats_.commands_rejected;
    return;
  }
  last_command_ = v;
}

void BeliefTrackerNode::on_model(const msg::TransitionModel& m) {
  core::DynamicsModel model;
  try {
    model = msg_codec::to_dynamics_model(m);
  } catch (const std::exception& e) {
    on_rejected(topics::kTransitionModel, e.what());
    return;
  }
  std::lock_guard lock(mutex_);
  ++stats_.models_received;
  try {
    if (tracker_) {
      tracker_->set_model(model);
    } else {
      tracker_ = std::make_unique<core::BeliefTracker>(model, params_.tracker);
    }
  } catch (const std::exception& e) {
    ++stats_.models_rejected;
    stats_.last_problem = std::string("model: ") + e.what();
    io::log_warn("rejected transition model version ", m.version, ": ", e.what());
    return;
  }
  stats_.has_model = true;
  stats_.model_version = m.version;
  io::log_info("transition model version ", m.version, " in use (", tracker_->lattice().describe(),
               ", dt ", model.dt_s, " s)");
}

void BeliefTrackerNode::on_pose(const msg::PoseStamped& m) {
  msg::SparseBelief belief;
  msg::Odometry estimate;
  {
    std::lock_guard lock(mutex_);
    ++stats_.poses_received;
    if (!tracker_) return;
    const auto rejected_before = tracker_->counters().rejected_poses;
    const bool stepped = tracker_->on_pose(m.header.stamp_ns, msg_codec::to_state(m));
    if (tracker_->counters().rejected_poses != rejected_before) {
      ++stats_.poses_rejected;
      return;
    }
    if (!stepped) return;
    msg::Header h;
    // The stamp of the pose this step corrected with (belief_time_ns() is on the model's step
    // grid, up to one pose period earlier); downstream commands carry it on.
    h.stamp_ns = m.header.stamp_ns;
    h.frame_id = params_.common.frame_id;
    const core::State4 mean = tracker_->mean();
    belief = msg_codec::to_msg(tracker_->belief(), tracker_->lattice(), mean, h);
    if (estimate_pub_) {
      estimate = msg_codec::estimate_odometry(tracker_->belief(), tracker_->lattice(), mean,
                                              last_command_, h, "base_link");
    }
  }
  const bool ok =
      belief_pub_->publish(belief) && (!estimate_pub_ || estimate_pub_->publish(estimate));
  std::lock_guard lock(mutex_);
  if (ok) {
    ++stats_.beliefs_published;
  } else {
    ++stats_.publish_failures;
  }
}

}  // namespace dvpf::estimator
