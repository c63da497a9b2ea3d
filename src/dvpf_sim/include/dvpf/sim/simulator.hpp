// The simulator a vehicle link node holds: vehicle + controller + wind + noise + mocap + world.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "dvpf/sim/control_noise.hpp"
#include "dvpf/sim/flight_controller.hpp"
#include "dvpf/sim/mocap.hpp"
#include "dvpf/sim/quadrotor_model.hpp"
#include "dvpf/sim/response_error.hpp"
#include "dvpf/sim/wind_field.hpp"
#include "dvpf/sim/world.hpp"

namespace dvpf::sim {

struct SimulatorConfig {
  QuadrotorParams vehicle;
  ControllerParams controller;
  MocapParams mocap;
  ControlNoiseParams control_noise;
  /// How the executed velocity differs from velocity commands (kVelocity only); the identity
  /// by default.
  ResponseErrorParams response_error;
  /// The world; its fans make the wind.
  World world;
  /// Fixed physics and control step (RK4). Must divide one second's worth of mocap periods
  /// sensibly; 1 ms (1 kHz) by default, at most 2 ms (>= 500 Hz).
  std::int64_t physics_step_ns = 1'000'000;
  /// Seeds every random process (wind gusts, control noise, mocap noise and dropouts).
  std::uint64_t seed = 0;
  Eigen::Vector3d initial_p_W_m = Eigen::Vector3d::Zero();
  double initial_yaw_rad = 0.0;
  /// Start airborne at initial_p_W_m in kHold (true) or resting on the floor in kIdle (false).
  bool start_hovering = false;
  /// Mocap samples kept until taken; the oldest is dropped when full.
  std::size_t mocap_queue_capacity = 1024;
};

/// What a vehicle reports about itself.
struct VehicleStatus {
  std::int64_t t_ns = 0;
  FlightMode mode = FlightMode::kIdle;
  bool armed = false;
  /// Touching the floor.
  bool landed = true;
  /// Latched once the vehicle's bounding sphere touched an obstacle or left the arena.
  bool collided = false;
};

/// A deterministic quadrotor simulation. Usage by a node (every call on one thread):
///
///   Simulator sim(config);
///   sim.set_mode(FlightMode::kTakeoff);           // or kVelocity and commands
///   loop: sim.set_velocity_command(cmd);          // in kVelocity (NaN throws SimError)
///         sim.step(dt_ns);                        // any dt_ns > 0; runs fixed 1 kHz steps
///         for (auto& s : sim.take_mocap_samples()) publish(s);   // 100 Hz, noisy, gaps
///         publish(sim.status());
///   camera.render(sim.world(), sim.true_state().p_W_m, ...)  (see rgbd_camera.hpp)
///
/// Time is simulation time, advanced only by step(). A given config and call sequence gives
/// bit-identical results.
class Simulator {
 public:
  /// Validates the config (throws SimError naming the bad field).
  explicit Simulator(SimulatorConfig config);

  /// Sets the velocity command tracked in kVelocity (world frame). Throws SimError on NaN or
  /// Inf components, leaving the previous command in place. Resets the command timeout.
  void set_velocity_command(const VelocityCommand& command);
  /// Sets the reference tracked in kPositionReference. Throws SimError on NaN or Inf.
  void set_position_reference(const PositionReference& reference);
  /// Switches the flight mode (see FlightMode). Entering kVelocity zeroes the command.
  void set_mode(FlightMode mode);

  /// Advances simulation time by dt_ns > 0 (throws SimError otherwise), running as many fixed
  /// physics steps as fit; a remainder carries over to the next call.
  void step(std::int64_t dt_ns);

  /// Current simulation time [ns].
  std::int64_t time_ns() const { return t_ns_; }
  /// Ground-truth state at the last physics step.
  const RigidBodyState& true_state() const { return state_; }
  VehicleStatus status() const;
  /// The mocap samples produced since the last call, oldest first (100 Hz, gaps at dropouts).
  std::vector<MocapSample> take_mocap_samples();
  /// The newest delivered mocap sample (kept after take_mocap_samples()).
  const std::optional<MocapSample>& latest_mocap() const { return latest_mocap_; }
  /// The velocity set point the controller tracks (command + control noise in kVelocity).
  const Eigen::Vector3d& velocity_setpoint_W_mps() const {
    return controller_.velocity_setpoint_W_mps();
  }
  /// Wind at the vehicle [m/s, world frame].
  Eigen::Vector3d wind_at_vehicle_W_mps() const { return wind_.velocity_W_mps(state_.p_W_m); }
  /// Smallest obstacle distance minus body radius seen so far (+inf without obstacles).
  double min_clearance_m() const { return min_clearance_m_; }

  const World& world() const { return config_.world; }
  const SimulatorConfig& config() const { return config_; }

 private:
  void physics_step();

  SimulatorConfig config_;
  QuadrotorModel model_;
  FlightController controller_;
  WindField wind_;
  ControlNoise noise_;
  ResponseError response_;
  MocapSensor mocap_;
  RigidBodyState state_;
  std::int64_t t_ns_ = 0;
  std::int64_t physics_t_ns_ = 0;
  std::int64_t last_command_ns_ = 0;
  bool collided_ = false;
  double min_clearance_m_;
  std::deque<MocapSample> mocap_queue_;
  std::optional<MocapSample> latest_mocap_;
};

}  // namespace dvpf::sim
