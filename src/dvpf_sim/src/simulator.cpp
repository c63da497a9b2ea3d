#include "dvpf/sim/simulator.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"
#include "random.hpp"

namespace dvpf::sim {

Simulator::Simulator(SimulatorConfig config)
    : config_(std::move(config)),
      model_(config_.vehicle),
      controller_(config_.vehicle, config_.controller),
      wind_(config_.world.fans, detail::mix_seed(config_.seed, 1)),
      noise_(config_.control_noise, detail::mix_seed(config_.seed, 2)),
      response_(config_.response_error),
      mocap_(config_.mocap, detail::mix_seed(config_.seed, 3)),
      min_clearance_m_(std::numeric_limits<double>::infinity()) {
  config_.world.validate();
  if (config_.physics_step_ns <= 0 || config_.physics_step_ns > 2'000'000) {
    throw SimError("SimulatorConfig: physics_step_ns must be in (0, 2e6] (>= 500 Hz), got " +
                   std::to_string(config_.physics_step_ns));
  }
  if (!config_.initial_p_W_m.allFinite() || !std::isfinite(config_.initial_yaw_rad)) {
    throw SimError("SimulatorConfig: initial_p_W_m / initial_yaw_rad must be finite");
  }
  if (config_.mocap_queue_capacity == 0) {
    throw SimError("SimulatorConfig: mocap_queue_capacity must be positive");
  }
  if (config_.start_hovering) {
    state_ = model_.hovering_state(config_.initial_p_W_m, config_.initial_yaw_rad);
    controller_.set_mode(FlightMode::kHold, state_);
  } else {
    state_ = QuadrotorModel::resting_state(config_.initial_p_W_m, config_.initial_yaw_rad);
  }
  if (auto s = mocap_.sample(state_)) {
    latest_mocap_ = *s;
    mocap_queue_.push_back(*s);
  }
}

void Simulator::set_velocity_command(const VelocityCommand& command) {
  controller_.set_velocity_command(command);
  last_command_ns_ = t_ns_;
}

void Simulator::set_position_reference(const PositionReference& reference) {
  controller_.set_position_reference(reference);
}

void Simulator::set_mode(FlightMode mode) {
  controller_.set_mode(mode, state_);
  last_command_ns_ = t_ns_;
}

void Simulator::step(std::int64_t dt_ns) {
  if (dt_ns <= 0) {
    throw SimError("Simulator::step: dt_ns must be positive, got " + std::to_string(dt_ns));
  }
  const std::int64_t target = t_ns_ + dt_ns;
  while (physics_t_ns_ + config_.physics_step_ns <= target) physics_step();
  t_ns_ = target;
}

void Simulator::physics_step() {
  const double h = to_seconds(config_.physics_step_ns);
  Eigen::Vector3d offset = noise_.advance(h);
  // The command-path error enters as an offset of the tracked set point (kVelocity only).
  if (controller_.mode() == FlightMode::kVelocity && !config_.response_error.is_identity()) {
    const Eigen::Vector3d& c = controller_.velocity_command().v_W_mps;
    offset += response_.apply(c, h) - c;
  } else {
    response_.reset();
  }
  wind_.advance(h);
  const double since_command_s = to_seconds(physics_t_ns_ - last_command_ns_);
  const MotorCommand cmd = controller_.update(state_, h, offset, since_command_s);
  model_.step(state_, cmd, wind_.velocity_W_mps(state_.p_W_m), h);
  physics_t_ns_ += config_.physics_step_ns;

  const double radius = config_.vehicle.body_radius_m;
  min_clearance_m_ =
      std::min(min_clearance_m_, config_.world.obstacle_distance_m(state_.p_W_m) - radius);
  if (config_.world.in_collision(state_.p_W_m, radius)) collided_ = true;

  while (mocap_.next_sample_ns() <= physics_t_ns_) {
    if (auto s = mocap_.sample(state_)) {
      latest_mocap_ = *s;
      if (mocap_queue_.size() >= config_.mocap_queue_capacity) mocap_queue_.pop_front();
      mocap_queue_.push_back(*s);
    }
  }
}

VehicleStatus Simulator::status() const {
  VehicleStatus s;
  s.t_ns = t_ns_;
  s.mode = controller_.mode();
  s.armed = controller_.armed();
  s.landed = QuadrotorModel::on_floor(state_);
  s.collided = collided_;
  return s;
}

std::vector<MocapSample> Simulator::take_mocap_samples() {
  std::vector<MocapSample> out(mocap_queue_.begin(), mocap_queue_.end());
  mocap_queue_.clear();
  return out;
}

}  // namespace dvpf::sim
