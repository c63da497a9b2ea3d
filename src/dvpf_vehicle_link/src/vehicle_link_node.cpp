#include "dvpf/vehicle_link/vehicle_link_node.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "dvpf/core/duration.hpp"
#include "dvpf/io/log.hpp"
#include "dvpf/node/log_throttle.hpp"
#include "dvpf/transport/topics.hpp"
#include "dvpf/vehicle_link/realtime_pacer.hpp"
#include "dvpf/vehicle_link/status_mode.hpp"

namespace dvpf::vehicle_link {
namespace {

using node::steady_now_ns;
using node::system_now_ns;

constexpr std::int64_t kMaxStepWallNs = 50'000'000;  // 50 ms of steady time per step at most

// A period of sim time (0: off).
std::int64_t period_sim_ns(double rate_hz) {
  return rate_hz > 0.0 ? core::to_nanos(1.0 / rate_hz) : 0;
}

// The gate's parameters, its take-off height kept under the geofence's ceiling (a take-off
// the fence stops short of its height would never end).
OperatorParams gate_params(const VehicleLinkParams& p) {
  OperatorParams o = p.operator_commands;
  if (p.geofence.enabled) {
    o.max_height_m = std::min(o.max_height_m, p.geofence.max_m[2] - 2.0 * o.takeoff_tolerance_m);
  }
  if (!(o.max_height_m > 0.0)) o.max_height_m = o.takeoff_tolerance_m;  // a fence at the floor
  return o;
}

std::string describe(const Command& c) {
  std::ostringstream o;
  o << "(vx " << c.vx_mps << ", vy " << c.vy_mps << ", vz " << c.vz_mps << ", yaw rate "
    << c.yaw_rate_radps << ")";
  return o.str();
}

// Lines that can repeat at the loop rate: logged in full, then every n-th (the counters are
// the watchdog's, the geofence's and the node's).
constexpr node::LogThrottle kRejectionLog(10, 100);  // rejected and stale commands
constexpr node::LogThrottle kSaturationLog(5, 1000);
constexpr node::LogThrottle kFenceEventLog(10, 100);
constexpr node::LogThrottle kBackendErrorLog(10, 1000);  // a backend failing every step

}  // namespace

VehicleLinkNode::VehicleLinkNode(const VehicleLinkParams& params,
                                 std::unique_ptr<VehicleBackend> backend,
                                 transport::Participant& participant,
                                 std::int64_t stamp_minus_sim_ns)
    : params_(params),
      backend_(std::move(backend)),
      stamp_minus_sim_ns_(stamp_minus_sim_ns),
      watchdog_(params.watchdog),
      geofence_(params.geofence),
      gate_(gate_params(params)),
      started_system_ns_(system_now_ns()),
      position_m_{std::nan(""), std::nan(""), std::nan("")},
      heartbeat_(participant, params.common.node_name, node::HeartbeatPublisher::Driven{}) {
  params_.validate();
  pose_pub_ = participant.create_publisher<msg::PoseStamped>(topics::kPose, topics::pose_qos());
  status_pub_ = participant.create_publisher<msg::VehicleStatus>(topics::kVehicleStatus,
                                                                 topics::status_qos());
  if (params_.camera_rate_hz > 0.0) {
    cloud_pub_ =
        participant.create_publisher<msg::PointCloud>(topics::kCameraCloud, topics::cloud_qos());
  }
  transport::SubscriberOptions<msg::VelocityCommand> options;
  // The watchdog checks and counts every command itself (NaN included), so the transport's
  // validation is off here: a bad command must reach it to be counted in the status.
  options.validate = false;
  options.on_message = [this](const msg::VelocityCommand& m) { on_command(m); };
  command_sub_ = participant.create_subscriber<msg::VelocityCommand>(
      topics::kVelocityCommand, topics::command_qos(), std::move(options));
  operator_ = std::make_unique<transport::ServiceServer<msg::OperatorRequest, msg::OperatorReply>>(
      participant, topics::kOperatorService);

  switch (params_.start) {
    case StartMode::kHovering:
      break;  // the backend starts airborne in hold
    case StartMode::kTakeoff:
      backend_->set_mode(BackendMode::kTakeoff);
      break;
    case StartMode::kGround:
      break;
  }
  io::log_info("vehicle link '", params_.common.node_name, "' on ", participant.vendor(),
               " domain ", participant.domain_id(), ": pose on ", topics::kPose, ", commands on ",
               topics::kVelocityCommand, ", failsafe hold after ", params_.watchdog.hold_after_s,
               " s, land after ", params_.watchdog.land_after_s, " s; limits (advertised in ",
               topics::kVehicleStatus, ") xy ", params_.watchdog.max_speed_xy_mps, " m/s, z ",
               params_.watchdog.max_speed_z_mps, " m/s, yaw rate ",
               params_.watchdog.max_yaw_rate_radps, " rad/s, saturated up to ",
               params_.watchdog.saturation_bound, "x, rejected beyond");
  if (params_.geofence.enabled) {
    io::log_info("geofence ", params_.geofence.describe(), ": the outward velocity is at most ",
                 "the distance to the fence / the approach time");
  } else {
    io::log_warn("geofence disabled: the vehicle flies wherever it is commanded");
  }
}

VehicleLinkNode::~VehicleLinkNode() {
  stop();
  // Unsubscribe before the members the callback touches go away.
  command_sub_.reset();
  operator_.reset();
}

OperatorView VehicleLinkNode::operator_view() const {
  OperatorView v;
  v.landed = backend_->status().landed;
  v.have_position = std::isfinite(position_m_[2]);
  v.z_m = v.have_position ? position_m_[2] : 0.0;
  v.failsafe_landed = watchdog_.awaiting_operator();
  return v;
}

bool VehicleLinkNode::serve_operator() {
  bool any = false;
  while (auto rq = operator_->wait_request(transport::Duration::zero())) {
    const std::string who = rq->operator_name.empty() ? "an operator" : rq->operator_name;
    const std::string what(to_string(static_cast<msg::OperatorCommand>(rq->command)));
    // Requests are stamped with the system clock by their client.
    const std::int64_t now_system_ns = system_now_ns();
    const std::int64_t stamp_system_ns = rq->header.stamp_ns;
    const auto max_age_ns = core::to_nanos(gate_.params().max_request_age_s);
    OperatorDecision d;
    if (stamp_system_ns < started_system_ns_ || now_system_ns - stamp_system_ns > max_age_ns ||
        stamp_system_ns - now_system_ns > max_age_ns) {
      ++operator_stale_;
      std::ostringstream o;
      o << "stale request (stamped " << 1e-9 * static_cast<double>(now_system_ns - stamp_system_ns)
        << " s ago"
        << (stamp_system_ns < started_system_ns_ ? ", before this vehicle link started" : "")
        << "; at most " << gate_.params().max_request_age_s << " s): refused";
      d = {false, o.str()};
    } else {
      d = gate_.request(rq->command, rq->height_m, operator_view());
    }
    if (d.accepted) {
      any = true;
      io::log_warn("operator command '", what, "' from ", who, ": ", d.message);
    } else {
      io::log_warn("operator command '", what, "' from ", who, " refused: ", d.message);
    }
    msg::OperatorReply reply;
    reply.header.stamp_ns = now_system_ns;
    reply.header.frame_id = params_.common.frame_id;
    reply.accepted = d.accepted;
    reply.message = d.message;
    reply.mode = static_cast<std::uint8_t>(make_status().mode);
    operator_->reply(*rq, std::move(reply));
  }
  return any;
}

void VehicleLinkNode::on_command(const msg::VelocityCommand& m) {
  {
    std::lock_guard lock(inbox_mutex_);
    ++received_;
    if (inbox_.size() >= kInboxCapacity) {
      inbox_.pop_front();
      ++dropped_;
    }
    inbox_.push_back(
        {{m.vx_mps, m.vy_mps, m.vz_mps, m.yaw_rate_radps}, m.header.stamp_ns, steady_now_ns()});
  }
  // Wake the vehicle thread: the command is applied now, not at the next loop period.
  {
    std::lock_guard lock(run_mutex_);
    command_pending_ = true;
  }
  run_cv_.notify_one();
}

void VehicleLinkNode::backend_error(const char* what, const char* detail) {
  std::uint64_t n = 0;
  {
    std::lock_guard lock(stats_mutex_);
    n = ++stats_.backend_errors;
  }
  // A backend that fails every step would flood the log at the loop rate.
  if (kBackendErrorLog.logged(n)) {
    io::log_error(what, detail, " (", n, " backend errors so far", kBackendErrorLog.switch_note(n),
                  ")");
  }
}

Command VehicleLinkNode::fenced(const Command& c) {
  // On the floor the vehicle cannot leave the box (it sits on the floor's face, mocap noise
  // puts it a fraction of a millimetre below): the fence acts once it is airborne.
  if (backend_->status().landed) return c;
  const std::uint64_t events = geofence_.events();
  const std::uint64_t breaches = geofence_.breaches();
  const Command out = geofence_.apply(c, position_m_);
  if (geofence_.events() != events) {
    const std::uint64_t n = geofence_.events();
    if (kFenceEventLog.logged(n)) {
      io::log_warn("geofence: command ", describe(c), " limited to ", describe(out), " at (",
                   position_m_[0], ", ", position_m_[1], ", ", position_m_[2], ") m (", n,
                   " fence events so far", kFenceEventLog.switch_note(n), ")");
    }
  }
  if (geofence_.breaches() != breaches) {
    io::log_warn("geofence: the vehicle is beyond the fence at (", position_m_[0], ", ",
                 position_m_[1], ", ", position_m_[2], ") m; commanding it back (",
                 geofence_.breaches(), " breaches so far)");
  }
  return out;
}

void VehicleLinkNode::apply(const Setpoint& sp) {
  try {
    switch (sp.kind) {
      case Setpoint::Kind::kNone:
        break;
      case Setpoint::Kind::kVelocity:
        if (applied_ != Setpoint::Kind::kVelocity) backend_->set_mode(BackendMode::kVelocity);
        backend_->set_velocity_command(fenced(sp.velocity));
        break;
      case Setpoint::Kind::kHold:
        if (applied_ != Setpoint::Kind::kHold) backend_->set_mode(BackendMode::kHold);
        break;
      case Setpoint::Kind::kLand:
        if (applied_ != Setpoint::Kind::kLand) backend_->set_mode(BackendMode::kLand);
        break;
      case Setpoint::Kind::kMotorsOff:
        if (applied_ != Setpoint::Kind::kMotorsOff) backend_->set_mode(BackendMode::kIdle);
        break;
    }
    applied_ = sp.kind;
  } catch (const std::exception& e) {
    backend_error("backend refused the set point: ", e.what());
  }
}

void VehicleLinkNode::advance(std::int64_t dt_sim_ns) {
  // 1. Commands -> watchdog (at the current backend time).
  std::deque<Queued> commands;
  std::uint64_t received = 0;
  std::uint64_t dropped = 0;
  {
    std::lock_guard lock(inbox_mutex_);
    commands.swap(inbox_);
    received = received_;
    dropped = dropped_;
  }
  const std::int64_t now_sim_ns = backend_->sim_time_ns();
  // 0. Operator requests first: while the operator is in control (and for the commands that
  // arrived before a resume) the planner's commands do not reach the watchdog.
  const OperatorMode mode_before = gate_.mode();
  const bool operator_changed = serve_operator();
  if (gate_.take_resumed()) {
    watchdog_.restart();
    commands_overridden_ += commands.size();
    commands.clear();
  } else if (gate_.overriding()) {
    commands_overridden_ += commands.size();
    commands.clear();
  }
  // Arrival (steady clock) of each accepted command; the inbox holds at most kInboxCapacity.
  std::array<std::int64_t, kInboxCapacity> accepted_received_steady_ns{};
  std::size_t accepted = 0;
  const auto max_age_ns = core::to_nanos(params_.max_command_age_s);
  for (const Queued& q : commands) {
    const Command& c = q.command;
    // Stale (or future) stamps: a command is flown only near the pose it was made from.
    if (max_age_ns > 0 && q.stamp_ns != 0 && last_pose_stamp_ns_ != 0 &&
        (last_pose_stamp_ns_ - q.stamp_ns > max_age_ns ||
         q.stamp_ns - last_pose_stamp_ns_ > max_age_ns)) {
      const std::uint64_t n = ++commands_stale_;
      if (kRejectionLog.logged(n)) {
        io::log_warn("refused a stale velocity command ", describe(c), ": stamped ",
                     1e-9 * static_cast<double>(last_pose_stamp_ns_ - q.stamp_ns),
                     " s before the latest pose (at most ", params_.max_command_age_s, " s; ", n,
                     " stale so far", kRejectionLog.switch_note(n), ")");
      }
      continue;
    }
    const CommandVerdict v = watchdog_.on_command(c, now_sim_ns);
    if (is_accepted(v)) {
      if (accepted < kInboxCapacity) accepted_received_steady_ns[accepted++] = q.received_steady_ns;
      if (v == CommandVerdict::kSaturated) {
        const std::uint64_t n = watchdog_.saturated_commands();
        if (kSaturationLog.logged(n)) {
          io::log_warn("saturated velocity command ", describe(c), " to ",
                       describe(CommandWatchdog::saturate(c, params_.watchdog)), " (", n,
                       " saturated so far", kSaturationLog.switch_note(n), ")");
        }
      }
    } else {
      const std::uint64_t n = watchdog_.rejected_commands();
      if (kRejectionLog.logged(n)) {
        io::log_warn("rejected velocity command ", describe(c), ": ", to_string(v), " (", n,
                     " rejected so far", kRejectionLog.switch_note(n), ")");
      }
    }
  }

  // 2. Failsafe state machine -> backend.
  const BackendStatus before = backend_->status();
  const std::optional<Setpoint> op = gate_.setpoint(operator_view());
  const Setpoint sp = op ? *op : watchdog_.update(now_sim_ns, before.landed);
  if (gate_.mode() != mode_before) {
    io::log_info("operator mode: ", to_string(mode_before), " -> ", to_string(gate_.mode()));
  }
  const bool watchdog_changed = watchdog_.transitions() != last_transitions_;
  const bool changed = watchdog_changed || gate_.mode() != mode_before || operator_changed;
  if (changed) {
    last_transitions_ = watchdog_.transitions();
    const FailsafeState s = watchdog_.state();
    if (watchdog_.awaiting_operator()) {
      if (watchdog_changed) {
        io::log_warn(
            "failsafe: landed; the planner's commands are ignored until the operator "
            "takes off and resumes (failsafe.relaunch: operator)");
      }
    } else if (watchdog_.failsafe_active()) {
      io::log_warn("failsafe: ", to_string(s), " (no valid command for ",
                   watchdog_.command_age_s(now_sim_ns), " s)");
    } else {
      io::log_info("command watchdog: ", to_string(s));
    }
  }
  apply(sp);
  if (accepted > 0) {
    const std::int64_t applied_steady_ns = steady_now_ns();
    std::lock_guard lock(stats_mutex_);
    for (std::size_t i = 0; i < accepted; ++i) {
      apply_latency_.add(applied_steady_ns - accepted_received_steady_ns[i]);
    }
  }

  // 3. Step the backend.
  if (dt_sim_ns > 0) {
    try {
      backend_->step(dt_sim_ns);
    } catch (const std::exception& e) {
      backend_error("backend step failed: ", e.what());
    }
  }

  // 4. Publications.
  publish_poses();
  const std::int64_t t_sim_ns = backend_->sim_time_ns();
  if (changed || (period_sim_ns(params_.status_rate_hz) > 0 && t_sim_ns >= next_status_sim_ns_)) {
    publish_status();
  }
  if (period_sim_ns(params_.common.heartbeat_hz) > 0 && t_sim_ns >= next_heartbeat_sim_ns_) {
    publish_heartbeat();
  }
  if (cloud_pub_ && t_sim_ns >= next_cloud_sim_ns_) publish_cloud();

  const std::uint64_t deadlines = command_sub_->stats().deadline_missed;
  std::lock_guard lock(stats_mutex_);
  stats_.command_deadlines_missed = deadlines;
  stats_.commands_received = received;
  stats_.commands_dropped = dropped;
  stats_.commands_accepted = watchdog_.accepted_commands();
  stats_.commands_rejected = watchdog_.rejected_commands();
  stats_.commands_saturated = watchdog_.saturated_commands();
  stats_.failsafe_events = watchdog_.failsafe_events();
  stats_.commands_ignored = watchdog_.ignored_commands();
  stats_.geofence_limited_steps = geofence_.limited_steps();
  stats_.geofence_events = geofence_.events();
  stats_.geofence_breaches = geofence_.breaches();
  stats_.operator_accepted = gate_.accepted();
  stats_.operator_refused = gate_.refused() + operator_stale_;
  stats_.operator_stale = operator_stale_;
  stats_.emergency_stops = gate_.emergency_stops();
  stats_.commands_overridden = commands_overridden_;
  stats_.commands_stale = commands_stale_;
  stats_.operator_mode = gate_.mode();
  stats_.sim_time_ns = t_sim_ns;
  stats_.failsafe = watchdog_.state();
}

void VehicleLinkNode::publish_poses() {
  std::uint64_t ok = 0;
  std::uint64_t failed = 0;
  for (const PoseSample& s : backend_->take_pose_samples()) {
    msg::PoseStamped m;
    m.header.stamp_ns = stamp_of_sim(s.t_sim_ns);
    m.header.frame_id = params_.common.frame_id;
    m.x_m = s.x_m;
    m.y_m = s.y_m;
    m.z_m = s.z_m;
    m.roll_rad = s.roll_rad;
    m.pitch_rad = s.pitch_rad;
    m.yaw_rad = s.yaw_rad;
    (pose_pub_->publish(m) ? ok : failed) += 1;
    position_m_ = {s.x_m, s.y_m, s.z_m};
    last_pose_stamp_ns_ = m.header.stamp_ns;
  }
  std::lock_guard lock(stats_mutex_);
  stats_.poses_published += ok;
  stats_.publish_failures += failed;
}

msg::VehicleStatus VehicleLinkNode::make_status() const {
  const BackendStatus b = backend_->status();
  msg::VehicleStatus m;
  m.header.stamp_ns = stamp_of_sim(b.t_sim_ns);
  m.header.frame_id = params_.common.frame_id;
  m.armed = b.armed;
  m.battery_fraction = std::clamp(b.battery_fraction, 0.0, 1.0);
  m.last_command_age_s = watchdog_.command_age_s(b.t_sim_ns);
  m.rejected_commands = static_cast<std::uint32_t>(
      std::min<std::uint64_t>(watchdog_.rejected_commands() + commands_stale_, UINT32_MAX));
  m.saturated_commands = static_cast<std::uint32_t>(
      std::min<std::uint64_t>(watchdog_.saturated_commands(), UINT32_MAX));
  const WatchdogParams& lim = watchdog_.params();
  m.max_speed_xy_mps = lim.max_speed_xy_mps;
  m.max_speed_z_mps = lim.max_speed_z_mps;
  m.max_yaw_rate_radps = lim.max_yaw_rate_radps;
  m.max_accel_mps2 = 0.0;  // the link does not limit acceleration (the controller does)
  m.saturation_bound = lim.saturation_bound;
  ModeInputs mode_in;
  mode_in.collided = b.collided;
  mode_in.landed = b.landed;
  mode_in.backend = b.mode;
  mode_in.failsafe = watchdog_.state();
  mode_in.failsafe_active = watchdog_.failsafe_active();
  mode_in.operator_overriding = gate_.overriding();
  mode_in.operator_mode = gate_.vehicle_mode();
  const ReportedMode mode = reported_mode(mode_in);
  m.mode = static_cast<std::uint8_t>(mode.mode);
  m.failsafe_active = mode.failsafe_active;
  std::ostringstream text;
  if (gate_.overriding()) {
    text << "OPERATOR " << to_string(gate_.mode());
    if (gate_.mode() == OperatorMode::kTakeOff) text << " to " << gate_.takeoff_height_m() << " m";
    text << ", ";
  }
  text << "failsafe " << to_string(watchdog_.state()) << ", backend " << to_string(b.mode);
  if (b.collided) text << ", COLLIDED";
  if (commands_stale_ > 0) text << ", stale commands " << commands_stale_;
  if (geofence_.limiting()) text << ", AT GEOFENCE";
  if (geofence_.events() > 0) {
    text << ", geofence events " << geofence_.events() << " (breaches " << geofence_.breaches()
         << ")";
  }
  m.message = text.str();
  return m;
}

void VehicleLinkNode::publish_status() {
  const bool ok = status_pub_->publish(make_status());
  next_status_sim_ns_ = backend_->sim_time_ns() + period_sim_ns(params_.status_rate_hz);
  std::lock_guard lock(stats_mutex_);
  (ok ? stats_.statuses_published : stats_.publish_failures) += 1;
}

void VehicleLinkNode::publish_heartbeat() {
  const BackendStatus b = backend_->status();
  const std::uint64_t rejected = watchdog_.rejected_commands();
  const NodeStats s = stats();
  std::ostringstream detail;
  if (gate_.overriding()) detail << "operator " << to_string(gate_.mode()) << ", ";
  detail << "failsafe " << to_string(watchdog_.state()) << ", poses " << s.poses_published
         << ", commands " << s.commands_accepted << " accepted (" << s.commands_saturated
         << " saturated) / " << rejected << " rejected, geofence events " << s.geofence_events
         << " (breaches " << s.geofence_breaches << "), rtf " << s.real_time_factor;
  HealthInputs in;
  in.collided = b.collided;
  in.emergency_stop = gate_.mode() == OperatorMode::kEmergencyStop;
  in.failsafe_active = watchdog_.failsafe_active();
  in.backend_errors = s.backend_errors;
  in.rejected_commands = rejected;
  in.lagging_steps = s.lagging_steps;
  const bool ok = heartbeat_.beat(stamp_of_sim(b.t_sim_ns), health_.beat(in), detail.str());
  next_heartbeat_sim_ns_ = b.t_sim_ns + period_sim_ns(params_.common.heartbeat_hz);
  std::lock_guard lock(stats_mutex_);
  (ok ? stats_.heartbeats_published : stats_.publish_failures) += 1;
}

void VehicleLinkNode::publish_cloud() {
  next_cloud_sim_ns_ = backend_->sim_time_ns() + period_sim_ns(params_.camera_rate_hz);
  CameraWork work;
  try {
    work.job = backend_->camera_job();
  } catch (const std::exception& e) {
    backend_error("camera snapshot failed: ", e.what());
    return;
  }
  if (!work.job) return;
  work.stamp_ns = stamp_of_sim(backend_->sim_time_ns());
  if (!camera_thread_.joinable()) {
    render_and_publish(work);  // stepped by hand (tests): deterministic, inline
    return;
  }
  bool replaced = false;
  {
    std::lock_guard lock(camera_mutex_);
    replaced = camera_work_.has_value();
    camera_work_ = std::move(work);
  }
  camera_cv_.notify_one();
  if (replaced) {
    std::lock_guard lock(stats_mutex_);
    ++stats_.clouds_skipped;
  }
}

void VehicleLinkNode::render_and_publish(CameraWork& work) {
  bool ok = false;
  double render_ms = 0.0;
  double publish_ms = 0.0;
  try {
    const std::int64_t t0_steady_ns = steady_now_ns();
    work.job(camera_frame_);
    const std::int64_t t1_steady_ns = steady_now_ns();
    msg::PointCloud m;
    m.header.stamp_ns = work.stamp_ns;
    m.header.frame_id = camera_frame_.frame_id;
    m.xyz_m = camera_frame_.xyz_m;
    m.rgb = camera_frame_.rgb;
    ok = cloud_pub_->publish(m);
    render_ms = 1e-6 * static_cast<double>(t1_steady_ns - t0_steady_ns);
    publish_ms = 1e-6 * static_cast<double>(steady_now_ns() - t1_steady_ns);
  } catch (const std::exception& e) {
    backend_error("camera render failed: ", e.what());
    return;
  }
  std::lock_guard lock(stats_mutex_);
  (ok ? stats_.clouds_published : stats_.publish_failures) += 1;
  stats_.max_cloud_render_ms = std::max(stats_.max_cloud_render_ms, render_ms);
  stats_.max_cloud_publish_ms = std::max(stats_.max_cloud_publish_ms, publish_ms);
}

void VehicleLinkNode::camera_loop() {
  for (;;) {
    CameraWork work;
    {
      std::unique_lock lock(camera_mutex_);
      camera_cv_.wait(lock, [this] { return camera_stop_ || camera_work_.has_value(); });
      if (camera_stop_) return;
      work = std::move(*camera_work_);
      camera_work_.reset();
    }
    render_and_publish(work);
  }
}

NodeStats VehicleLinkNode::stats() const {
  std::lock_guard lock(stats_mutex_);
  NodeStats s = stats_;
  s.command_apply_samples = apply_latency_.samples();
  s.command_apply_median_us = apply_latency_.quantile_us(0.5);
  s.command_apply_p99_us = apply_latency_.quantile_us(0.99);
  return s;
}

void VehicleLinkNode::start(StampClock stamps) {
  if (thread_.joinable()) return;
  {
    std::lock_guard lock(run_mutex_);
    stop_ = false;
  }
  if (cloud_pub_ && !camera_thread_.joinable()) {
    {
      std::lock_guard lock(camera_mutex_);
      camera_stop_ = false;
    }
    camera_thread_ = std::thread([this] { camera_loop(); });
  }
  thread_ = std::thread([this, stamps] { run(stamps); });
}

void VehicleLinkNode::stop() {
  {
    std::lock_guard lock(run_mutex_);
    stop_ = true;
  }
  run_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  {
    std::lock_guard lock(camera_mutex_);
    camera_stop_ = true;
    camera_work_.reset();
  }
  camera_cv_.notify_all();
  if (camera_thread_.joinable()) camera_thread_.join();
}

void VehicleLinkNode::run(StampClock stamps) {
  const auto period_ns = core::to_nanos(params_.step_period_s);
  const std::int64_t start_sim_ns = backend_->sim_time_ns();
  RealTimePacer pacer(period_ns, params_.time_scale, kMaxStepWallNs, steady_now_ns());
  const bool system_stamps = stamps == StampClock::kSystemAtStart;
  if (system_stamps) {
    // Only this thread reads stamp_minus_sim_ns_ from now on (advance() runs here).
    stamp_minus_sim_ns_ = system_now_ns() - start_sim_ns;
  }
  for (;;) {
    {
      const std::chrono::steady_clock::time_point wake_at{
          std::chrono::nanoseconds(pacer.next_wake_steady_ns())};
      std::unique_lock lock(run_mutex_);
      run_cv_.wait_until(lock, wake_at, [this] { return stop_ || command_pending_; });
      if (stop_) break;
      command_pending_ = false;  // woken early by a command: a short step applies it now
    }
    const PacerStep step = pacer.wake(steady_now_ns());
    // Stamps stay the samples' system time after a stall (the sim clock fell behind by the
    // dropped time): receivers that compare stamps with their clock see no phantom age.
    if (system_stamps) stamp_minus_sim_ns_ += step.dropped_wall_ns;
    const std::int64_t a0_steady_ns = steady_now_ns();
    if (step.dt_sim_ns > 0) advance(step.dt_sim_ns);
    const double step_ms = 1e-6 * static_cast<double>(steady_now_ns() - a0_steady_ns);
    std::lock_guard lock(stats_mutex_);
    stats_.steady_elapsed_ns = step.wall_elapsed_ns;
    stats_.real_time_factor = step.wall_elapsed_ns > 0
                                  ? static_cast<double>(backend_->sim_time_ns() - start_sim_ns) /
                                        static_cast<double>(step.wall_elapsed_ns)
                                  : 0.0;
    stats_.max_step_steady_ms = std::max(stats_.max_step_steady_ms, step_ms);
    if (step.dropped_wall_ns > 0) {
      ++stats_.lagging_steps;
      stats_.steady_dropped_ns += step.dropped_wall_ns;
    }
  }
}

}  // namespace dvpf::vehicle_link
