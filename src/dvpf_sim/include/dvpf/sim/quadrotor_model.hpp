// 6-DoF rigid-body quadrotor: four rotors with first-order motor lag, drag, RK4 integration
// and floor contact.
#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace dvpf::sim {

/// Physical parameters. Frames: W is the world frame (z up), B the body frame (x forward,
/// z up through the rotor discs). Rotors form an "X": rotor i sits at angle 45 + 90 i degrees
/// from body x at `arm_length_m`, spinning with sign (+1, -1, +1, -1) (+1: counter-clockwise
/// seen from above, giving a clockwise reaction torque -km w^2 about body z).
struct QuadrotorParams {
  double mass_kg = 1.0;
  Eigen::Vector3d inertia_diag_kgm2{0.0082, 0.0082, 0.0149};
  double arm_length_m = 0.17;
  /// Rotor thrust f = kf * w^2 [N / (rad/s)^2].
  double thrust_coeff = 8.5e-6;
  /// Rotor drag torque tau = km * w^2 [N m / (rad/s)^2].
  double drag_torque_coeff = 1.36e-7;
  /// First-order lag from commanded to actual rotor speed.
  double motor_time_constant_s = 0.02;
  double motor_speed_min_radps = 0.0;
  double motor_speed_max_radps = 1000.0;
  /// Aerodynamic drag on the air-relative velocity: F = -c1 v - c2 |v| v.
  double linear_drag_Ns_per_m = 0.25;
  double quadratic_drag_Ns2_per_m2 = 0.05;
  /// Rotational damping torque = -c w_B.
  double angular_drag_Nms = 0.002;
  double gravity_mps2 = 9.81;
  /// Radius of the sphere that bounds the vehicle, used for collision checks and rendering.
  double body_radius_m = 0.15;

  /// Throws SimError naming the field when a value is non-finite or out of range.
  void validate() const;
  /// Rotor speed at which the four rotors together carry the weight.
  double hover_motor_speed_radps() const;
};

/// The full continuous state. `q_WB` rotates body vectors into the world frame.
struct RigidBodyState {
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero();
  Eigen::Vector4d motor_speed_radps = Eigen::Vector4d::Zero();

  /// Heading: the angle of body x projected on the world xy plane, in [-pi, pi).
  double yaw_rad() const;
};

/// Rotor speed commands for the four rotors [rad/s].
using MotorCommand = Eigen::Vector4d;

/// Wrench-to-rotor mixing for the X layout of QuadrotorParams.
class Mixer {
 public:
  explicit Mixer(const QuadrotorParams& params);
  /// Rotor thrusts [N] (each clipped to the feasible range) for a total thrust [N] and body
  /// torque [N m]. When the request saturates, the yaw torque is dropped first.
  Eigen::Vector4d rotor_thrusts_N(double thrust_N, const Eigen::Vector3d& torque_B_Nm) const;
  /// Rotor speed commands for rotor thrusts.
  MotorCommand motor_speeds(const Eigen::Vector4d& rotor_thrusts_N) const;
  /// Total thrust and body torque [T, tau_x, tau_y, tau_z] of four rotor thrusts.
  Eigen::Vector4d wrench(const Eigen::Vector4d& rotor_thrusts_N) const;
  double max_rotor_thrust_N() const { return f_max_N_; }

 private:
  Eigen::Matrix4d allocation_;  // wrench = allocation_ * rotor thrusts
  Eigen::Matrix4d inverse_;
  double kf_;
  double f_min_N_;
  double f_max_N_;
};

/// Rigid-body dynamics with RK4 integration and a floor at z = 0 (the vehicle's lowest point
/// is at p_W_m.z). On the floor the vehicle rests (no sinking, no sliding, level) until the
/// thrust exceeds its weight. Pure: no clock, no randomness; everything comes in as arguments.
class QuadrotorModel {
 public:
  explicit QuadrotorModel(const QuadrotorParams& params);

  const QuadrotorParams& params() const { return params_; }

  /// Time derivative of the state (as a 17-vector: p, v, q(w,x,y,z), w, motors) for rotor
  /// commands `cmd` and the wind velocity `wind_W_mps` at the vehicle.
  Eigen::Matrix<double, 17, 1> derivative(const Eigen::Matrix<double, 17, 1>& x,
                                          const MotorCommand& cmd,
                                          const Eigen::Vector3d& wind_W_mps) const;

  /// Advances `state` by `dt_s` with one RK4 step (commands and wind held constant), then
  /// applies floor contact. Preconditions: dt_s > 0 and finite; throws SimError otherwise.
  void step(RigidBodyState& state, const MotorCommand& cmd, const Eigen::Vector3d& wind_W_mps,
            double dt_s) const;

  /// True when the vehicle touches the floor (z <= contact tolerance).
  static bool on_floor(const RigidBodyState& state);

  /// Total thrust [N] produced by the actual rotor speeds of `state`.
  double thrust_N(const RigidBodyState& state) const;

  /// A state resting on the floor at (x, y) with heading `yaw_rad`, motors stopped.
  static RigidBodyState resting_state(const Eigen::Vector3d& p_W_m, double yaw_rad);
  /// A state hovering at `p_W_m` with heading `yaw_rad`, motors at hover speed.
  RigidBodyState hovering_state(const Eigen::Vector3d& p_W_m, double yaw_rad) const;

 private:
  QuadrotorParams params_;
  Mixer mixer_;
  Eigen::Vector3d inertia_;
  Eigen::Vector3d inertia_inv_;
};

}  // namespace dvpf::sim
