#include "dvpf/sim/quadrotor_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"

namespace dvpf::sim {
namespace {

constexpr double kFloorContactTolerance_m = 1e-6;
using Vec17 = Eigen::Matrix<double, 17, 1>;

void require_positive(const char* field, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    std::ostringstream os;
    os << "QuadrotorParams: " << field << " must be positive and finite, got " << value;
    throw SimError(os.str());
  }
}

void require_non_negative(const char* field, double value) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream os;
    os << "QuadrotorParams: " << field << " must be non-negative and finite, got " << value;
    throw SimError(os.str());
  }
}

Vec17 pack(const RigidBodyState& s) {
  Vec17 x;
  x.segment<3>(0) = s.p_W_m;
  x.segment<3>(3) = s.v_W_mps;
  x(6) = s.q_WB.w();
  x(7) = s.q_WB.x();
  x(8) = s.q_WB.y();
  x(9) = s.q_WB.z();
  x.segment<3>(10) = s.w_B_radps;
  x.segment<4>(13) = s.motor_speed_radps;
  return x;
}

void unpack(const Vec17& x, RigidBodyState& s) {
  s.p_W_m = x.segment<3>(0);
  s.v_W_mps = x.segment<3>(3);
  s.q_WB = Eigen::Quaterniond(x(6), x(7), x(8), x(9)).normalized();
  s.w_B_radps = x.segment<3>(10);
  s.motor_speed_radps = x.segment<4>(13);
}

// Rotor positions in the body frame and spin signs.
constexpr std::array<double, 4> kSpin{1.0, -1.0, 1.0, -1.0};

}  // namespace

void QuadrotorParams::validate() const {
  require_positive("mass_kg", mass_kg);
  require_positive("inertia_diag_kgm2.x", inertia_diag_kgm2.x());
  require_positive("inertia_diag_kgm2.y", inertia_diag_kgm2.y());
  require_positive("inertia_diag_kgm2.z", inertia_diag_kgm2.z());
  require_positive("arm_length_m", arm_length_m);
  require_positive("thrust_coeff", thrust_coeff);
  require_non_negative("drag_torque_coeff", drag_torque_coeff);
  require_positive("motor_time_constant_s", motor_time_constant_s);
  require_non_negative("motor_speed_min_radps", motor_speed_min_radps);
  require_positive("motor_speed_max_radps", motor_speed_max_radps);
  require_non_negative("linear_drag_Ns_per_m", linear_drag_Ns_per_m);
  require_non_negative("quadratic_drag_Ns2_per_m2", quadratic_drag_Ns2_per_m2);
  require_non_negative("angular_drag_Nms", angular_drag_Nms);
  require_positive("gravity_mps2", gravity_mps2);
  require_positive("body_radius_m", body_radius_m);
  if (motor_speed_min_radps >= motor_speed_max_radps) {
    throw SimError("QuadrotorParams: motor_speed_min_radps must be below motor_speed_max_radps");
  }
  if (4.0 * thrust_coeff * motor_speed_max_radps * motor_speed_max_radps <=
      1.2 * mass_kg * gravity_mps2) {
    throw SimError("QuadrotorParams: the rotors cannot lift 1.2x the weight (thrust_coeff * " +
                   std::to_string(motor_speed_max_radps) + "^2 too small)");
  }
}

double QuadrotorParams::hover_motor_speed_radps() const {
  return std::sqrt(mass_kg * gravity_mps2 / (4.0 * thrust_coeff));
}

double RigidBodyState::yaw_rad() const {
  const Eigen::Vector3d x_W = q_WB * Eigen::Vector3d::UnitX();
  return wrap_angle(std::atan2(x_W.y(), x_W.x()));
}

Mixer::Mixer(const QuadrotorParams& params)
    : kf_(params.thrust_coeff),
      f_min_N_(params.thrust_coeff * params.motor_speed_min_radps * params.motor_speed_min_radps),
      f_max_N_(params.thrust_coeff * params.motor_speed_max_radps * params.motor_speed_max_radps) {
  const double ratio = params.drag_torque_coeff / params.thrust_coeff;
  for (int i = 0; i < 4; ++i) {
    const double angle = kPi / 4.0 + kPi / 2.0 * i;
    const double x = params.arm_length_m * std::cos(angle);
    const double y = params.arm_length_m * std::sin(angle);
    allocation_(0, i) = 1.0;
    allocation_(1, i) = y;
    allocation_(2, i) = -x;
    allocation_(3, i) = -kSpin[static_cast<std::size_t>(i)] * ratio;
  }
  inverse_ = allocation_.inverse();
}

Eigen::Vector4d Mixer::rotor_thrusts_N(double thrust_N, const Eigen::Vector3d& torque_B_Nm) const {
  const Eigen::Vector4d f0 =
      inverse_ * Eigen::Vector4d(thrust_N, torque_B_Nm.x(), torque_B_Nm.y(), 0.0);
  const Eigen::Vector4d f_yaw = inverse_.col(3) * torque_B_Nm.z();
  // Largest share of the yaw torque that keeps every rotor feasible (yaw yields first).
  double scale = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (f_yaw(i) > 0.0 && f0(i) + f_yaw(i) > f_max_N_) {
      scale = std::min(scale, std::max(0.0, (f_max_N_ - f0(i)) / f_yaw(i)));
    } else if (f_yaw(i) < 0.0 && f0(i) + f_yaw(i) < f_min_N_) {
      scale = std::min(scale, std::max(0.0, (f_min_N_ - f0(i)) / f_yaw(i)));
    }
  }
  const Eigen::Vector4d f = f0 + scale * f_yaw;
  return f.cwiseMax(f_min_N_).cwiseMin(f_max_N_);
}

MotorCommand Mixer::motor_speeds(const Eigen::Vector4d& rotor_thrusts_N) const {
  return (rotor_thrusts_N.cwiseMax(0.0) / kf_).cwiseSqrt();
}

Eigen::Vector4d Mixer::wrench(const Eigen::Vector4d& rotor_thrusts_N) const {
  return allocation_ * rotor_thrusts_N;
}

QuadrotorModel::QuadrotorModel(const QuadrotorParams& params)
    : params_(params), mixer_((params.validate(), params)) {
  inertia_ = params_.inertia_diag_kgm2;
  inertia_inv_ = inertia_.cwiseInverse();
}

Vec17 QuadrotorModel::derivative(const Vec17& x, const MotorCommand& cmd,
                                 const Eigen::Vector3d& wind_W_mps) const {
  const Eigen::Vector3d v = x.segment<3>(3);
  const Eigen::Quaterniond q(x(6), x(7), x(8), x(9));
  const Eigen::Vector3d w = x.segment<3>(10);
  const Eigen::Vector4d motors = x.segment<4>(13);

  const Eigen::Vector4d thrusts = params_.thrust_coeff * motors.cwiseAbs2();
  const Eigen::Vector4d wrench = mixer_.wrench(thrusts);

  const Eigen::Vector3d v_air = v - wind_W_mps;
  const Eigen::Vector3d drag = -params_.linear_drag_Ns_per_m * v_air -
                               params_.quadratic_drag_Ns2_per_m2 * v_air.norm() * v_air;
  const Eigen::Vector3d thrust_W = q.normalized() * Eigen::Vector3d(0.0, 0.0, wrench(0));
  const Eigen::Vector3d accel =
      (thrust_W + drag) / params_.mass_kg - Eigen::Vector3d(0.0, 0.0, params_.gravity_mps2);

  const Eigen::Quaterniond w_quat(0.0, w.x(), w.y(), w.z());
  const Eigen::Quaterniond q_dot_half = q * w_quat;

  const Eigen::Vector3d torque = wrench.tail<3>() - params_.angular_drag_Nms * w;
  const Eigen::Vector3d jw = inertia_.cwiseProduct(w);
  const Eigen::Vector3d w_dot = inertia_inv_.cwiseProduct(torque - w.cross(jw));

  const Eigen::Vector4d cmd_clamped =
      cmd.cwiseMax(params_.motor_speed_min_radps).cwiseMin(params_.motor_speed_max_radps);
  const Eigen::Vector4d motor_dot = (cmd_clamped - motors) / params_.motor_time_constant_s;

  Vec17 dx;
  dx.segment<3>(0) = v;
  dx.segment<3>(3) = accel;
  dx(6) = 0.5 * q_dot_half.w();
  dx(7) = 0.5 * q_dot_half.x();
  dx(8) = 0.5 * q_dot_half.y();
  dx(9) = 0.5 * q_dot_half.z();
  dx.segment<3>(10) = w_dot;
  dx.segment<4>(13) = motor_dot;
  return dx;
}

void QuadrotorModel::step(RigidBodyState& state, const MotorCommand& cmd,
                          const Eigen::Vector3d& wind_W_mps, double dt_s) const {
  if (!std::isfinite(dt_s) || dt_s <= 0.0) {
    throw SimError("QuadrotorModel::step: dt_s must be positive and finite, got " +
                   std::to_string(dt_s));
  }
  const Vec17 x0 = pack(state);
  const Vec17 k1 = derivative(x0, cmd, wind_W_mps);
  const Vec17 k2 = derivative(x0 + 0.5 * dt_s * k1, cmd, wind_W_mps);
  const Vec17 k3 = derivative(x0 + 0.5 * dt_s * k2, cmd, wind_W_mps);
  const Vec17 k4 = derivative(x0 + dt_s * k3, cmd, wind_W_mps);
  unpack(x0 + dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4), state);

  // Floor contact: no penetration; resting when the thrust cannot lift the vehicle.
  if (state.p_W_m.z() <= kFloorContactTolerance_m) {
    state.p_W_m.z() = 0.0;
    const Eigen::Vector3d up_B = state.q_WB * Eigen::Vector3d::UnitZ();
    const double lift_N = thrust_N(state) * up_B.z();
    const double weight_N = params_.mass_kg * params_.gravity_mps2;
    if (state.v_W_mps.z() < 0.0) state.v_W_mps.z() = 0.0;
    if (lift_N <= weight_N) {
      // Resting: friction stops sliding, the legs level the body, keep the heading.
      const double yaw = state.yaw_rad();
      state.v_W_mps.setZero();
      state.w_B_radps.setZero();
      state.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
    }
  }
}

bool QuadrotorModel::on_floor(const RigidBodyState& state) {
  return state.p_W_m.z() <= kFloorContactTolerance_m;
}

double QuadrotorModel::thrust_N(const RigidBodyState& state) const {
  return params_.thrust_coeff * state.motor_speed_radps.squaredNorm();
}

RigidBodyState QuadrotorModel::resting_state(const Eigen::Vector3d& p_W_m, double yaw_rad) {
  RigidBodyState s;
  s.p_W_m = Eigen::Vector3d(p_W_m.x(), p_W_m.y(), 0.0);
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  return s;
}

RigidBodyState QuadrotorModel::hovering_state(const Eigen::Vector3d& p_W_m, double yaw_rad) const {
  RigidBodyState s;
  s.p_W_m = p_W_m;
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  s.motor_speed_radps.setConstant(params_.hover_motor_speed_radps());
  return s;
}

}  // namespace dvpf::sim
