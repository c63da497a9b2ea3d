#include "dvpf/planner/planner_node.hpp"

#include <cmath>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "dvpf/io/log.hpp"
#include "dvpf/msg_codec/conversions.hpp"
#include "dvpf/msg_codec/provenance.hpp"
#include "dvpf/planner/field_cache.hpp"
#include "dvpf/transport/service.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf::planner {

PlannerNode::PlannerNode(const PlannerParams& params, transport::Participant& participant)
    : params_(params),
      // 10% slack so inputs at exactly the control rate are never skipped for jitter.
      min_period_ns_(static_cast<std::int64_t>(0.9e9 / params.control_rate_hz)),
      planner_(params.planner) {
  if (params_.planner.mode == PlannerMode::kExpert && !params_.demo_file.empty()) {
    recorder_ = std::make_unique<io::DemoRecorder>(params_.demo_file);
  }
  command_pub_ = participant.create_publisher<msg::VelocityCommand>(topics::kVelocityCommand,
                                                                    topics::command_qos());
  if (params_.planner.mode != PlannerMode::kExpert && !params_.field_cache.empty() &&
      std::filesystem::exists(params_.field_cache)) {
    // A reboot while the ground is unreachable: fly the field we had until a new one arrives.
    try {
      on_field(load_field_cache(params_.field_cache), /*from_cache=*/true);
    } catch (const std::exception& e) {
      std::lock_guard lock(mutex_);
      ++stats_.field_cache_failures;
      stats_.last_problem = std::string("field cache: ") + e.what();
      io::log_error("field cache not used: ", e.what());
    }
  }
  if (params_.planner.mode != PlannerMode::kExpert) {
    transport::SubscriberOptions<msg::PolicyField> fo;
    fo.on_message = [this](const msg::PolicyField& m) { on_field(m); };
    fo.on_rejected = [this](const std::string& p) { on_rejected(topics::kPolicyField, p); };
    field_sub_ = participant.create_subscriber<msg::PolicyField>(topics::kPolicyField,
                                                                 topics::model_qos(), fo);
  }
  if (params_.limits_from_vehicle || params_.field_update == FieldUpdate::kSafeMoment) {
    transport::SubscriberOptions<msg::VehicleStatus> so;
    so.on_message = [this](const msg::VehicleStatus& m) { on_status(m); };
    so.on_rejected = [this](const std::string& p) { on_rejected(topics::kVehicleStatus, p); };
    status_sub_ = participant.create_subscriber<msg::VehicleStatus>(topics::kVehicleStatus,
                                                                    topics::status_qos(), so);
  }
  if (params_.planner.mode != PlannerMode::kExpert &&
      params_.field_update == FieldUpdate::kOperator) {
    approval_pub_ = participant.create_publisher<msg::FieldApprovalReply>(
        transport::reply_topic(topics::kFieldApprovalService), transport::Qos::service_reply());
    transport::SubscriberOptions<msg::FieldApproval> ao;
    ao.on_message = [this](const msg::FieldApproval& m) {
      {
        // As transport::ServiceServer: a request id is carried out once per client.
        std::lock_guard lock(mutex_);
        auto& last = approval_seen_[m.correlation.client_id];
        if (m.correlation.request_id <= last) return;
        last = m.correlation.request_id;
      }
      msg::FieldApprovalReply r = on_approval(m);
      r.correlation = m.correlation;
      if (!approval_pub_->publish(r)) io::log_warn("could not publish a field approval reply");
    };
    ao.on_rejected = [this](const std::string& p) {
      on_rejected(transport::request_topic(topics::kFieldApprovalService), p);
    };
    approval_sub_ = participant.create_subscriber<msg::FieldApproval>(
        transport::request_topic(topics::kFieldApprovalService), transport::Qos::service_request(),
        ao);
  }
  if (params_.input == PlannerInput::kBelief) {
    transport::SubscriberOptions<msg::SparseBelief> bo;
    bo.on_message = [this](const msg::SparseBelief& m) { on_belief(m); };
    bo.on_rejected = [this](const std::string& p) { on_rejected(topics::kBelief, p); };
    belief_sub_ =
        participant.create_subscriber<msg::SparseBelief>(topics::kBelief, topics::pose_qos(), bo);
  } else {
    transport::SubscriberOptions<msg::PoseStamped> po;
    po.on_message = [this](const msg::PoseStamped& m) { on_pose(m); };
    po.on_rejected = [this](const std::string& p) { on_rejected(topics::kPose, p); };
    pose_sub_ =
        participant.create_subscriber<msg::PoseStamped>(topics::kPose, topics::pose_qos(), po);
  }
}

PlannerNode::~PlannerNode() {
  approval_sub_.reset();
  status_sub_.reset();
  pose_sub_.reset();
  belief_sub_.reset();
  field_sub_.reset();
}

PlannerNodeStats PlannerNode::stats() const {
  std::lock_guard lock(mutex_);
  PlannerNodeStats s = stats_;
  s.planner = planner_.counters();
  s.field_version = planner_.field_version();
  s.limits = planner_.vehicle_limits();
  if (const auto& e = planner_.last_expert_command()) {
    s.expert_in_laps = e->in_laps;
    s.expert_done = e->done;
  }
  if (recorder_) s.demo_rows = recorder_->rows();
  return s;
}

void PlannerNode::on_rejected(const std::string& topic, const std::string& problem) {
  std::lock_guard lock(mutex_);
  if (topic == topics::kPolicyField) {
    ++stats_.fields_received;
    ++stats_.fields_rejected;
  } else if (topic == topics::kVehicleStatus ||
             topic == transport::request_topic(topics::kFieldApprovalService)) {
    // not an input: only the problem is kept and logged
  } else {
    ++stats_.inputs_received;
    ++stats_.inputs_rejected;
  }
  stats_.last_problem = topic + ": " + problem;
  if (rejected_log_.count()) {
    io::log_warn("rejected a message on ", topic, " (", rejected_log_.occurrences(),
                 " so far): ", problem);
  }
}

void PlannerNode::on_field(const msg::PolicyField& m, bool from_cache) {
  PendingField p;
  try {
    p.decoded = msg_codec::decode_policy_field(m);
  } catch (const std::exception& e) {
    if (from_cache) throw;
    on_rejected(topics::kPolicyField, e.what());
    return;
  }
  p.message = m;  // a multi-megabyte copy: outside the lock the commands take
  bool installed = false;
  {
    std::lock_guard lock(mutex_);
    if (!from_cache) ++stats_.fields_received;
    const FieldCheck c = check_field(p.decoded, params_.field_check, planner_.vehicle_limits());
    if (!c.ok()) {
      if (from_cache) throw std::runtime_error(check_refusal(m.version, c));
      record_check_failure_locked(m.version, c);
      return;
    }
    const FieldUpdate u = params_.field_update;
    if (from_cache || u == FieldUpdate::kImmediate ||
        (u == FieldUpdate::kSafeMoment && safe_moment_locked())) {
      installed = install_locked(p, from_cache);
      if (!installed && from_cache) throw std::runtime_error(stats_.last_problem);
    } else {
      if (pending_) {
        ++stats_.fields_superseded;
        io::log_info("pending policy field version ", pending_->message.version,
                     " superseded by version ", m.version, " before it flew");
      }
      pending_ = std::move(p);
      ++stats_.fields_pending;
      stats_.pending_version = m.version;
      io::log_info("policy field version ", m.version, " checked and held pending (", to_string(u),
                   "): ",
                   u == FieldUpdate::kOperator
                       ? "waiting for an operator (dvpf_field_approve --version " +
                             std::to_string(m.version) + ")"
                       : std::string("waiting for a safe moment (no field flying, or the vehicle "
                                     "idle, armed, in hold or landed)"),
                   "; provenance: ", msg_codec::describe(m.provenance));
      return;
    }
  }
  if (installed && !from_cache) save_cache(m);
}

bool PlannerNode::safe_moment_locked() const {
  return !planner_.has_policy_field() ||
         (last_vehicle_mode_ && safe_mode_for_update(*last_vehicle_mode_));
}

std::string PlannerNode::check_refusal(std::uint64_t version, const FieldCheck& c) {
  return "policy field version " + std::to_string(version) + " refused by the field check '" +
         c.check + "': " + c.reason;
}

void PlannerNode::record_check_failure_locked(std::uint64_t version, const FieldCheck& c) {
  ++stats_.fields_rejected;
  ++stats_.fields_check_failed;
  stats_.last_field_check = c.check + ": " + c.reason;
  stats_.last_problem = check_refusal(version, c);
  io::log_warn(stats_.last_problem, "; version ", planner_.field_version(),
               planner_.has_policy_field() ? " keeps flying" : " (none) stays");
}

bool PlannerNode::install_locked(const PendingField& p, bool from_cache) {
  const msg::PolicyField& m = p.message;
  // Again at install time: a pending field waited, the vehicle's limits may have changed.
  if (const FieldCheck c = check_field(p.decoded, params_.field_check, planner_.vehicle_limits());
      !c.ok()) {
    record_check_failure_locked(m.version, c);
    return false;
  }
  try {
    planner_.set_policy_field(p.decoded);
  } catch (const std::exception& e) {
    ++stats_.fields_rejected;
    stats_.last_problem =
        "policy field version " + std::to_string(m.version) + " refused: " + e.what();
    io::log_warn("rejected policy field version ", m.version, ": ", e.what());
    return false;
  }
  if (from_cache) ++stats_.fields_from_cache;
  ++stats_.fields_installed;
  stats_.field_provenance = m.provenance;
  io::log_info("policy field version ", m.version, " in use (", m.values_per_cell,
               " values per cell, ", m.values.size(), " values)",
               from_cache ? ", from the field cache " + params_.field_cache.string() +
                                " until the learner publishes one"
                          : std::string(),
               "; provenance: ", msg_codec::describe(m.provenance));
  return true;
}

// Outside mutex_: a field is rare, the commands must not wait for the disk.
void PlannerNode::save_cache(const msg::PolicyField& m) {
  if (params_.field_cache.empty()) return;
  try {
    // A fresh drone's state folder may not exist yet.
    if (params_.field_cache.has_parent_path()) {
      std::filesystem::create_directories(params_.field_cache.parent_path());
    }
    save_field_cache(params_.field_cache, m);
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    ++stats_.field_cache_failures;
    stats_.last_problem = std::string("field cache: ") + e.what();
    io::log_error("could not save the field cache: ", e.what());
  }
}

msg::FieldApprovalReply PlannerNode::on_approval(const msg::FieldApproval& a) {
  msg::FieldApprovalReply r;
  r.correlation = a.correlation;
  r.header.stamp_ns = a.header.stamp_ns;
  r.header.frame_id = params_.common.frame_id;
  const std::string who = a.operator_name.empty() ? "an operator" : a.operator_name;
  std::optional<msg::PolicyField> to_save;
  {
    std::lock_guard lock(mutex_);
    const std::uint64_t flying = planner_.field_version();
    const std::uint64_t pending = pending_ ? pending_->message.version : 0;
    const auto refuse = [&](const std::string& why) {
      ++stats_.approvals_refused;
      r.accepted = false;
      r.message = why;
      io::log_warn("field approval from ", who, " for version ", a.version, " refused: ", why);
    };
    if (params_.field_update != FieldUpdate::kOperator) {
      refuse(std::string("field_update is ") + to_string(params_.field_update) +
             ": no field waits for an operator");
    } else if (!pending_) {
      refuse("no policy field is pending (flying: version " + std::to_string(flying) + ")");
    } else if (a.version != pending) {
      refuse("version " + std::to_string(a.version) + " is not the pending field (pending: " +
             std::to_string(pending) + ", flying: " + std::to_string(flying) + ")");
    } else if (!a.approve) {
      ++stats_.approvals_accepted;
      ++stats_.fields_discarded;
      pending_.reset();
      r.accepted = true;
      r.message = "version " + std::to_string(a.version) + " discarded; version " +
                  std::to_string(flying) + " keeps flying";
      io::log_warn("policy field version ", a.version, " discarded by ", who);
    } else {
      PendingField p = std::move(*pending_);
      pending_.reset();
      if (install_locked(p, false)) {
        ++stats_.approvals_accepted;
        r.accepted = true;
        r.message = "version " + std::to_string(a.version) + " approved by " + who + ": in use";
        io::log_warn("policy field version ", a.version, " approved by ", who, ": in use");
        to_save = std::move(p.message);
      } else {
        refuse("the planner refused version " + std::to_string(a.version) + ": " +
               stats_.last_problem);
      }
    }
    stats_.pending_version = pending_ ? pending_->message.version : 0;
    r.flying_version = planner_.field_version();
    r.pending_version = stats_.pending_version;
  }
  if (to_save) save_cache(*to_save);
  return r;
}

void PlannerNode::on_status(const msg::VehicleStatus& m) {
  std::optional<msg::PolicyField> to_save;
  {
    std::lock_guard lock(mutex_);
    last_vehicle_mode_ = m.mode;
    if (pending_ && params_.field_update == FieldUpdate::kSafeMoment && safe_moment_locked()) {
      PendingField p = std::move(*pending_);
      pending_.reset();
      stats_.pending_version = 0;
      io::log_info("safe moment (vehicle mode ", static_cast<int>(m.mode),
                   "): installing the pending policy field version ", p.message.version);
      if (install_locked(p, false)) to_save = std::move(p.message);
    }
  }
  if (to_save) save_cache(*to_save);
  if (!params_.limits_from_vehicle) return;
  core::VehicleLimits l;
  l.max_speed_xy_mps = m.max_speed_xy_mps;
  l.max_speed_z_mps = m.max_speed_z_mps;
  l.max_yaw_rate_radps = m.max_yaw_rate_radps;
  l.max_accel_mps2 = m.max_accel_mps2;
  if (!l.any()) return;  // a vehicle that advertises none: keep the configured ones
  std::lock_guard lock(mutex_);
  if (l == planner_.vehicle_limits()) return;
  try {
    planner_.set_vehicle_limits(l);
  } catch (const std::exception& e) {  // validated by the transport already; belt and braces
    stats_.last_problem = std::string("vehicle limits: ") + e.what();
    return;
  }
  ++stats_.limit_updates;
  io::log_info("vehicle limits from ", topics::kVehicleStatus, ": xy ", l.max_speed_xy_mps,
               " m/s, z ", l.max_speed_z_mps, " m/s, yaw rate ", l.max_yaw_rate_radps,
               " rad/s, acceleration ", l.max_accel_mps2,
               " m/s^2 (0: none); commands are shaped to them");
}

bool PlannerNode::throttled(std::int64_t t_ns) {
  if (last_command_ns_ && t_ns > *last_command_ns_ && t_ns - *last_command_ns_ < min_period_ns_) {
    ++stats_.inputs_throttled;
    return true;
  }
  return false;
}

void PlannerNode::on_belief(const msg::SparseBelief& m) {
  std::optional<core::Velocity4> v;
  {
    std::lock_guard lock(mutex_);
    ++stats_.inputs_received;
    if (throttled(m.header.stamp_ns)) return;
    v = planner_.decide_belief(m.header.stamp_ns, m);
    const core::State4 mean(m.mean_x_m, m.mean_y_m, m.mean_z_m, m.mean_yaw_rad);
    record_decision(m.header.stamp_ns, mean, v);
  }
  if (v) publish_command(m.header.stamp_ns, *v);
}

void PlannerNode::on_pose(const msg::PoseStamped& m) {
  std::optional<core::Velocity4> v;
  {
    std::lock_guard lock(mutex_);
    ++stats_.inputs_received;
    if (throttled(m.header.stamp_ns)) return;
    const core::State4 s = msg_codec::to_state(m);
    v = planner_.decide_state(m.header.stamp_ns, s);
    record_decision(m.header.stamp_ns, s, v);
  }
  if (v) publish_command(m.header.stamp_ns, *v);
}

// Outside mutex_: the command carries the stamp of the input it was computed from.
void PlannerNode::publish_command(std::int64_t stamp_ns, const core::Velocity4& v) {
  msg::VelocityCommand cmd;
  cmd.header.stamp_ns = stamp_ns;
  cmd.header.frame_id = params_.common.frame_id;
  cmd.vx_mps = v[0];
  cmd.vy_mps = v[1];
  cmd.vz_mps = v[2];
  cmd.yaw_rate_radps = v[3];
  const bool ok = command_pub_->publish(cmd);
  std::lock_guard lock(mutex_);
  ++(ok ? stats_.commands_published : stats_.publish_failures);
}

// Under mutex_: bookkeeping of one decision (rate limit, demonstration row).
void PlannerNode::record_decision(std::int64_t t_ns, const core::State4& observed,
                                  const std::optional<core::Velocity4>& command) {
  if (!command) return;
  last_command_ns_ = t_ns;
  if (recorder_ && !(planner_.last_expert_command() && planner_.last_expert_command()->done)) {
    recorder_->add(t_ns, observed, *command);
  }
}

}  // namespace dvpf::planner
