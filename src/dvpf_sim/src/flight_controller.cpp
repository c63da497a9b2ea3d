#include "dvpf/sim/flight_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"

namespace dvpf::sim {
namespace {

void require_finite(std::string_view who, const char* field, double value) {
  if (!std::isfinite(value)) {
    std::ostringstream os;
    os << who << ": " << field << " is " << value << " (must be finite)";
    throw SimError(os.str());
  }
}

void require_positive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream os;
    os << "ControllerParams: " << field << " must be positive and finite, got " << value;
    throw SimError(os.str());
  }
}

Eigen::Vector3d vee(const Eigen::Matrix3d& m) {
  return Eigen::Vector3d(m(2, 1) - m(1, 2), m(0, 2) - m(2, 0), m(1, 0) - m(0, 1)) * 0.5;
}

Eigen::Vector2d limit_norm(const Eigen::Vector2d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector2d(v * (max_norm / n)) : v;
}

constexpr double kTouchdownConfirm_s = 0.2;

}  // namespace

std::string_view to_string(FlightMode mode) {
  switch (mode) {
    case FlightMode::kIdle:
      return "idle";
    case FlightMode::kTakeoff:
      return "takeoff";
    case FlightMode::kHold:
      return "hold";
    case FlightMode::kLand:
      return "land";
    case FlightMode::kVelocity:
      return "velocity";
    case FlightMode::kPositionReference:
      return "position_reference";
  }
  return "unknown";
}

void VelocityCommand::validate(std::string_view who) const {
  require_finite(who, "vx_W_mps", v_W_mps.x());
  require_finite(who, "vy_W_mps", v_W_mps.y());
  require_finite(who, "vz_W_mps", v_W_mps.z());
  require_finite(who, "yaw_rate_radps", yaw_rate_radps);
}

void PositionReference::validate(std::string_view who) const {
  const char* p_names[] = {"x_W_m", "y_W_m", "z_W_m"};
  const char* v_names[] = {"vx_W_mps", "vy_W_mps", "vz_W_mps"};
  const char* a_names[] = {"ax_W_mps2", "ay_W_mps2", "az_W_mps2"};
  for (int i = 0; i < 3; ++i) {
    require_finite(who, p_names[i], p_W_m(i));
    require_finite(who, v_names[i], v_W_mps(i));
    require_finite(who, a_names[i], a_W_mps2(i));
  }
  require_finite(who, "yaw_rad", yaw_rad);
  require_finite(who, "yaw_rate_radps", yaw_rate_radps);
}

void ControllerParams::validate() const {
  require_positive("position_gain_xy_1ps", position_gain_xy_1ps);
  require_positive("position_gain_z_1ps", position_gain_z_1ps);
  require_positive("velocity_gain_xy_1ps", velocity_gain_xy_1ps);
  require_positive("velocity_gain_z_1ps", velocity_gain_z_1ps);
  if (!std::isfinite(velocity_integral_gain_1ps2) || velocity_integral_gain_1ps2 < 0.0) {
    throw SimError("ControllerParams: velocity_integral_gain_1ps2 must be >= 0");
  }
  require_positive("velocity_integral_limit_mps2", velocity_integral_limit_mps2);
  require_positive("attitude_gain_1ps", attitude_gain_1ps);
  require_positive("yaw_gain_1ps", yaw_gain_1ps);
  require_positive("rate_gain_1ps", rate_gain_1ps);
  require_positive("yaw_rate_gain_1ps", yaw_rate_gain_1ps);
  require_positive("max_tilt_rad", max_tilt_rad);
  if (max_tilt_rad >= 1.4) throw SimError("ControllerParams: max_tilt_rad must be below 1.4");
  require_positive("max_rate_radps", max_rate_radps);
  require_positive("max_yaw_rate_radps", max_yaw_rate_radps);
  require_positive("max_speed_xy_mps", max_speed_xy_mps);
  require_positive("max_speed_z_mps", max_speed_z_mps);
  require_positive("max_thrust_fraction", max_thrust_fraction);
  if (max_thrust_fraction > 1.0) throw SimError("ControllerParams: max_thrust_fraction > 1");
  require_positive("idle_speed_fraction", idle_speed_fraction);
  require_positive("takeoff_altitude_m", takeoff_altitude_m);
  require_positive("takeoff_speed_mps", takeoff_speed_mps);
  require_positive("land_speed_mps", land_speed_mps);
  if (!std::isfinite(command_timeout_s) || command_timeout_s < 0.0) {
    throw SimError("ControllerParams: command_timeout_s must be >= 0");
  }
}

FlightController::FlightController(const QuadrotorParams& vehicle, const ControllerParams& params)
    : vehicle_(vehicle), params_(params), mixer_((vehicle.validate(), vehicle)) {
  params_.validate();
}

void FlightController::set_mode(FlightMode mode, const RigidBodyState& state) {
  const bool was_armed = armed();
  hold_p_W_m_ = state.p_W_m;
  hold_yaw_rad_ = state.yaw_rad();
  if (!was_armed) {
    yaw_sp_rad_ = hold_yaw_rad_;
    v_integral_.setZero();
  }
  if (mode == FlightMode::kTakeoff) {
    hold_p_W_m_.z() = params_.takeoff_altitude_m;
  }
  if (mode == FlightMode::kVelocity) {
    command_ = VelocityCommand{};
    yaw_sp_rad_ = hold_yaw_rad_;
  }
  touchdown_s_ = 0.0;
  mode_ = mode;
}

void FlightController::set_velocity_command(const VelocityCommand& command) {
  command.validate("FlightController::set_velocity_command");
  command_ = command;
}

void FlightController::set_position_reference(const PositionReference& reference) {
  reference.validate("FlightController::set_position_reference");
  reference_ = reference;
}

Eigen::Vector3d FlightController::position_loop(const Eigen::Vector3d& p_ref,
                                                const Eigen::Vector3d& v_ff,
                                                const Eigen::Vector3d& p) const {
  const Eigen::Vector3d e = p_ref - p;
  return v_ff + Eigen::Vector3d(params_.position_gain_xy_1ps * e.x(),
                                params_.position_gain_xy_1ps * e.y(),
                                params_.position_gain_z_1ps * e.z());
}

MotorCommand FlightController::update(const RigidBodyState& state, double dt_s,
                                      const Eigen::Vector3d& velocity_noise_W_mps,
                                      double since_command_s) {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    throw SimError("FlightController::update: dt_s must be positive and finite, got " +
                   std::to_string(dt_s));
  }
  const bool floor = QuadrotorModel::on_floor(state);
  const MotorCommand idle =
      MotorCommand::Constant(params_.idle_speed_fraction * vehicle_.hover_motor_speed_radps());

  if (mode_ == FlightMode::kVelocity && params_.command_timeout_s > 0.0 &&
      since_command_s > params_.command_timeout_s) {
    set_mode(FlightMode::kHold, state);
  }

  switch (mode_) {
    case FlightMode::kIdle:
      v_sp_.setZero();
      v_integral_.setZero();
      return MotorCommand::Zero();
    case FlightMode::kTakeoff: {
      Eigen::Vector3d p_ref = hold_p_W_m_;
      // Ramp the altitude reference at takeoff speed.
      const double dz = hold_p_W_m_.z() - state.p_W_m.z();
      const double vz = std::clamp(params_.position_gain_z_1ps * dz, -params_.takeoff_speed_mps,
                                   params_.takeoff_speed_mps);
      v_sp_ = position_loop(p_ref, Eigen::Vector3d::Zero(), state.p_W_m);
      v_sp_.z() = vz;
      if (std::abs(dz) < 0.03) {
        const Eigen::Vector3d target = hold_p_W_m_;
        set_mode(FlightMode::kHold, state);
        hold_p_W_m_ = target;  // hold the takeoff target, not where the switch happened
      }
      return track(state, v_sp_, Eigen::Vector3d::Zero(), hold_yaw_rad_, 0.0, dt_s);
    }
    case FlightMode::kHold:
      v_sp_ = position_loop(hold_p_W_m_, Eigen::Vector3d::Zero(), state.p_W_m);
      if (floor && hold_p_W_m_.z() <= 0.0) return idle;
      return track(state, v_sp_, Eigen::Vector3d::Zero(), hold_yaw_rad_, 0.0, dt_s);
    case FlightMode::kLand: {
      Eigen::Vector3d p_ref = hold_p_W_m_;
      p_ref.z() = state.p_W_m.z();
      v_sp_ = position_loop(p_ref, Eigen::Vector3d::Zero(), state.p_W_m);
      v_sp_.z() = -params_.land_speed_mps;
      if (floor) {
        touchdown_s_ += dt_s;
        if (touchdown_s_ >= kTouchdownConfirm_s) {
          set_mode(FlightMode::kIdle, state);
          return MotorCommand::Zero();
        }
        v_integral_.setZero();
        return idle;
      }
      touchdown_s_ = 0.0;
      return track(state, v_sp_, Eigen::Vector3d::Zero(), hold_yaw_rad_, 0.0, dt_s);
    }
    case FlightMode::kVelocity: {
      v_sp_ = command_.v_W_mps + velocity_noise_W_mps;
      if (floor && command_.v_W_mps.z() <= 0.05) {
        // Armed on the floor: spin at idle until asked to climb.
        v_integral_.setZero();
        yaw_sp_rad_ = state.yaw_rad();
        v_sp_.setZero();
        return idle;
      }
      yaw_sp_rad_ = wrap_angle(yaw_sp_rad_ + command_.yaw_rate_radps * dt_s);
      // Keep the heading set point near the heading (no yaw wind-up).
      const double yaw_err = wrap_angle(yaw_sp_rad_ - state.yaw_rad());
      yaw_sp_rad_ = wrap_angle(state.yaw_rad() + std::clamp(yaw_err, -0.5, 0.5));
      return track(state, v_sp_, Eigen::Vector3d::Zero(), yaw_sp_rad_, command_.yaw_rate_radps,
                   dt_s);
    }
    case FlightMode::kPositionReference:
      v_sp_ =
          position_loop(reference_.p_W_m, reference_.v_W_mps, state.p_W_m) + velocity_noise_W_mps;
      return track(state, v_sp_, reference_.a_W_mps2, reference_.yaw_rad, reference_.yaw_rate_radps,
                   dt_s);
  }
  return MotorCommand::Zero();
}

MotorCommand FlightController::track(const RigidBodyState& state, const Eigen::Vector3d& v_sp_in,
                                     const Eigen::Vector3d& a_ff, double yaw_sp, double yaw_rate_ff,
                                     double dt_s) {
  const double m = vehicle_.mass_kg;
  const double g = vehicle_.gravity_mps2;

  // Velocity loop (PI with drag feed-forward).
  Eigen::Vector3d v_sp = v_sp_in;
  v_sp.head<2>() = limit_norm(v_sp.head<2>(), params_.max_speed_xy_mps);
  v_sp.z() = std::clamp(v_sp.z(), -params_.max_speed_z_mps, params_.max_speed_z_mps);
  v_sp_ = v_sp;
  const Eigen::Vector3d e_v = v_sp - state.v_W_mps;
  // Conditional integration (anti-windup): large transient errors do not charge the integrator.
  v_integral_ += params_.velocity_integral_gain_1ps2 * e_v.cwiseMax(-0.2).cwiseMin(0.2) * dt_s;
  v_integral_ = v_integral_.cwiseMax(-params_.velocity_integral_limit_mps2)
                    .cwiseMin(params_.velocity_integral_limit_mps2);
  const Eigen::Vector3d drag_ff = (vehicle_.linear_drag_Ns_per_m * v_sp +
                                   vehicle_.quadratic_drag_Ns2_per_m2 * v_sp.norm() * v_sp) /
                                  m;
  Eigen::Vector3d a_sp = a_ff + drag_ff + v_integral_ +
                         Eigen::Vector3d(params_.velocity_gain_xy_1ps * e_v.x(),
                                         params_.velocity_gain_xy_1ps * e_v.y(),
                                         params_.velocity_gain_z_1ps * e_v.z());

  // Desired force with tilt and thrust limits.
  const double f_max = params_.max_thrust_fraction * 4.0 * mixer_.max_rotor_thrust_N();
  Eigen::Vector3d force = m * (a_sp + Eigen::Vector3d(0.0, 0.0, g));
  force.z() = std::clamp(force.z(), 0.2 * m * g, f_max);
  const double max_xy = force.z() * std::tan(params_.max_tilt_rad);
  force.head<2>() = limit_norm(force.head<2>(), max_xy);
  const Eigen::Vector3d b3_d = force.normalized();

  // Attitude set point from thrust direction and heading.
  const Eigen::Vector3d heading(std::cos(yaw_sp), std::sin(yaw_sp), 0.0);
  Eigen::Vector3d b2_d = b3_d.cross(heading);
  if (b2_d.norm() < 1e-6) b2_d = Eigen::Vector3d::UnitY();
  b2_d.normalize();
  const Eigen::Vector3d b1_d = b2_d.cross(b3_d);
  Eigen::Matrix3d R_d;
  R_d.col(0) = b1_d;
  R_d.col(1) = b2_d;
  R_d.col(2) = b3_d;
  const Eigen::Matrix3d R = state.q_WB.toRotationMatrix();

  const Eigen::Vector3d e_R = vee(R_d.transpose() * R - R.transpose() * R_d);
  Eigen::Vector3d w_sp(-params_.attitude_gain_1ps * e_R.x(), -params_.attitude_gain_1ps * e_R.y(),
                       -params_.yaw_gain_1ps * e_R.z());
  w_sp += R.transpose() * Eigen::Vector3d(0.0, 0.0, yaw_rate_ff);
  w_sp.x() = std::clamp(w_sp.x(), -params_.max_rate_radps, params_.max_rate_radps);
  w_sp.y() = std::clamp(w_sp.y(), -params_.max_rate_radps, params_.max_rate_radps);
  w_sp.z() = std::clamp(w_sp.z(), -params_.max_yaw_rate_radps, params_.max_yaw_rate_radps);

  // Body-rate loop.
  const Eigen::Vector3d& w = state.w_B_radps;
  const Eigen::Vector3d J = vehicle_.inertia_diag_kgm2;
  const Eigen::Vector3d e_w = w_sp - w;
  const Eigen::Vector3d ang_acc(params_.rate_gain_1ps * e_w.x(), params_.rate_gain_1ps * e_w.y(),
                                params_.yaw_rate_gain_1ps * e_w.z());
  const Eigen::Vector3d torque =
      J.cwiseProduct(ang_acc) + w.cross(J.cwiseProduct(w)) + vehicle_.angular_drag_Nms * w;

  const double thrust = std::clamp(force.dot(R.col(2)), 0.0, f_max);
  return mixer_.motor_speeds(mixer_.rotor_thrusts_N(thrust, torque));
}

}  // namespace dvpf::sim
