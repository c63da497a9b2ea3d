#include "dvpf/sim/circle_expert.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dvpf/core/reference_tracking.hpp"
#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"

namespace dvpf::sim {
namespace {

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}
double smoothstep_dot(double u) { return (u <= 0.0 || u >= 1.0) ? 0.0 : 6.0 * u * (1.0 - u); }
// Integral of smoothstep from 0 to u.
double smoothstep_int(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u - 0.5 * u * u * u * u;
}

constexpr double kHover_s = 1.0;
constexpr double kLandedHold_s = 0.6;

}  // namespace

void CircleExpertParams::validate() const {
  auto need = [](bool ok, const char* field, double v) {
    if (!ok) {
      throw SimError(std::string("CircleExpertParams: field '") + field +
                     "' is invalid: " + std::to_string(v));
    }
  };
  need(center_W_m.allFinite(), "center_W_m", center_W_m.sum());
  need(std::isfinite(radius_m) && radius_m > 0.05, "radius_m", radius_m);
  need(std::isfinite(speed_mps) && speed_mps > 0.05, "speed_mps", speed_mps);
  need(laps >= 1 && laps <= 1000, "laps", laps);
  need(std::isfinite(rate_hz) && rate_hz >= 1.0 && rate_hz <= 1000.0, "rate_hz", rate_hz);
  need(std::isfinite(climb_speed_mps) && climb_speed_mps > 0.0, "climb_speed_mps", climb_speed_mps);
  need(std::isfinite(position_gain_1ps) && position_gain_1ps > 0.0, "position_gain_1ps",
       position_gain_1ps);
  need(std::isfinite(lookahead_s) && lookahead_s >= 0.0 && lookahead_s < 2.0, "lookahead_s",
       lookahead_s);
  need(std::isfinite(yaw_gain_1ps) && yaw_gain_1ps >= 0.0, "yaw_gain_1ps", yaw_gain_1ps);
  need(std::isfinite(yaw_offset_rad) && std::isfinite(fixed_yaw_rad) &&
           std::isfinite(plane_heading_rad),
       "yaw_offset_rad/fixed_yaw_rad/plane_heading_rad", yaw_offset_rad);
  const double lowest =
      plane == CirclePlane::kVertical ? center_W_m.z() - radius_m : center_W_m.z();
  need(lowest > 0.2, "center_W_m.z (circle must stay 0.2 m above the floor)", lowest);
  need(!land_on_circle || plane == CirclePlane::kHorizontal,
       "land_on_circle (horizontal circles only)", land_on_circle ? 1.0 : 0.0);
}

CircleTrajectory::CircleTrajectory(const CircleExpertParams& params, double initial_yaw_rad)
    : p_(params) {
  p_.validate();
  if (p_.plane == CirclePlane::kHorizontal) {
    axis_a_ = Eigen::Vector3d::UnitX();
    axis_b_ = Eigen::Vector3d::UnitY();
  } else {
    axis_a_ = Eigen::Vector3d(std::cos(p_.plane_heading_rad), std::sin(p_.plane_heading_rad), 0.0);
    axis_b_ = Eigen::Vector3d::UnitZ();
  }
  omega_ = (p_.clockwise ? -1.0 : 1.0) * p_.speed_mps / p_.radius_m;
  // Smoothstep climb peaks at 1.5x its mean speed.
  t_climb_ = std::max(1.0, 1.5 * p_.center_W_m.z() / p_.climb_speed_mps);
  t_spiral_ = std::max(3.0, 2.0 * kPi * p_.radius_m / p_.speed_mps);
  t_laps_ = p_.laps * 2.0 * kPi / std::abs(omega_);
  t_out_start_ = t_climb_ + kHover_s;
  t_laps_start_ = t_out_start_ + t_spiral_;
  t_in_start_ = t_laps_start_ + t_laps_;
  t_hover_end_ = t_in_start_ + (p_.land_on_circle ? 0.0 : t_spiral_) + kHover_s;
  t_end_ = t_hover_end_ + t_climb_;
  // Start yaw within pi of the first tangent so the blend turns the short way.
  const double tangent0 = (p_.yaw_mode == YawMode::kTangent && p_.plane == CirclePlane::kHorizontal)
                              ? (p_.clockwise ? -0.5 * kPi : 0.5 * kPi) + p_.yaw_offset_rad
                              : p_.fixed_yaw_rad;
  yaw0_ = tangent0 + wrap_angle(initial_yaw_rad - tangent0);
}

Eigen::Vector3d CircleTrajectory::point(double radius, double theta) const {
  return radius * (std::cos(theta) * axis_a_ + std::sin(theta) * axis_b_);
}

CircleReference CircleTrajectory::at(double t) const {
  CircleReference ref{};
  const Eigen::Vector3d& c = p_.center_W_m;
  const Eigen::Vector3d floor_c(c.x(), c.y(), 0.0);
  const bool tangent = p_.yaw_mode == YawMode::kTangent && p_.plane == CirclePlane::kHorizontal;
  const double dir_yaw = (p_.clockwise ? -0.5 * kPi : 0.5 * kPi) + p_.yaw_offset_rad;
  const double yaw_target_base = tangent ? dir_yaw : p_.fixed_yaw_rad;
  const double theta_out_end = omega_ * t_spiral_ * smoothstep_int(1.0);
  const double theta_laps_end = theta_out_end + omega_ * t_laps_;

  double radius = 0.0, radius_dot = 0.0, theta = 0.0, theta_dot = 0.0;
  Eigen::Vector3d base = c;
  Eigen::Vector3d base_dot = Eigen::Vector3d::Zero();
  double yaw = yaw0_;
  if (t < t_out_start_) {
    const double u = t / t_climb_;
    base = floor_c + Eigen::Vector3d(0, 0, c.z() * smoothstep(u));
    base_dot = Eigen::Vector3d(0, 0, c.z() * smoothstep_dot(u) / t_climb_);
    // Fixed yaw turns during the climb; tangent yaw during the spiral.
    yaw = tangent ? yaw0_ : yaw0_ + smoothstep(u) * (p_.fixed_yaw_rad - yaw0_);
  } else if (t < t_laps_start_) {
    const double u = (t - t_out_start_) / t_spiral_;
    radius = p_.radius_m * smoothstep(u);
    radius_dot = p_.radius_m * smoothstep_dot(u) / t_spiral_;
    theta = omega_ * t_spiral_ * smoothstep_int(u);
    theta_dot = omega_ * smoothstep(u);
    yaw = tangent ? yaw0_ + smoothstep(u) * (theta + yaw_target_base - yaw0_) : p_.fixed_yaw_rad;
  } else if (t < t_in_start_) {
    radius = p_.radius_m;
    theta = theta_out_end + omega_ * (t - t_laps_start_);
    theta_dot = omega_;
    yaw = tangent ? theta + yaw_target_base : p_.fixed_yaw_rad;
    ref.in_laps = true;
  } else if (t < t_hover_end_ && p_.land_on_circle) {
    radius = p_.radius_m;
    theta = theta_laps_end;
    yaw = tangent ? theta + yaw_target_base : p_.fixed_yaw_rad;
  } else if (t < t_hover_end_) {
    const double u = std::min(1.0, (t - t_in_start_) / t_spiral_);
    radius = p_.radius_m * (1.0 - smoothstep(u));
    radius_dot = -p_.radius_m * smoothstep_dot(u) / t_spiral_;
    theta = theta_laps_end + omega_ * t_spiral_ * (u - smoothstep_int(u));
    theta_dot = omega_ * (1.0 - smoothstep(u));
    yaw = tangent ? theta + yaw_target_base : p_.fixed_yaw_rad;
  } else {
    const double u = std::min(1.0, (t - t_hover_end_) / t_climb_);
    // Aim 5 cm below the floor so the vehicle settles firmly.
    const double z = (c.z() + 0.05) * (1.0 - smoothstep(u)) - 0.05;
    base = floor_c + Eigen::Vector3d(0, 0, z);
    base_dot = Eigen::Vector3d(0, 0, -(c.z() + 0.05) * smoothstep_dot(u) / t_climb_);
    const double theta_final =
        p_.land_on_circle ? theta_laps_end
                          : theta_laps_end + omega_ * t_spiral_ * (1.0 - smoothstep_int(1.0));
    if (p_.land_on_circle) {
      radius = p_.radius_m;
      theta = theta_final;
    }
    yaw = tangent ? theta_final + yaw_target_base : p_.fixed_yaw_rad;
    ref.done = t >= t_end_;
  }
  const Eigen::Vector3d radial(std::cos(theta) * axis_a_ + std::sin(theta) * axis_b_);
  const Eigen::Vector3d along(-std::sin(theta) * axis_a_ + std::cos(theta) * axis_b_);
  ref.p_W_m = base + radius * radial;
  ref.v_W_mps = base_dot + radius_dot * radial + radius * theta_dot * along;
  ref.yaw_rad = yaw;
  return ref;
}

double CircleTrajectory::distance_to_circle_m(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d d = p - p_.center_W_m;
  const Eigen::Vector3d normal = axis_a_.cross(axis_b_);
  const double off_plane = d.dot(normal);
  const double in_plane = (d - off_plane * normal).norm();
  return std::hypot(in_plane - p_.radius_m, off_plane);
}

Demonstration fly_circle(Simulator& sim, const CircleExpertParams& params,
                         const std::atomic<bool>* stop) {
  const CircleTrajectory traj(params, sim.true_state().yaw_rad());
  Demonstration demo;
  demo.rate_hz = params.rate_hz;
  const std::int64_t dt_ns = to_nanos(1.0 / params.rate_hz);
  const double dt_s = to_seconds(dt_ns);
  const std::int64_t t0_ns = sim.time_ns();
  sim.set_mode(FlightMode::kVelocity);

  double err_sum = 0.0, ref_err_sum = 0.0;
  std::size_t err_n = 0, ref_n = 0;
  double landed_s = 0.0;
  Eigen::Vector3d p_obs = sim.true_state().p_W_m;
  double yaw_obs = sim.true_state().yaw_rad();
  bool have_obs = false;
  const auto max_steps = static_cast<std::size_t>((traj.duration_s() + 10.0) * params.rate_hz);
  core::TrackingGains gains;
  gains.position_gain_1ps = params.position_gain_1ps;
  gains.yaw_gain_1ps = params.yaw_gain_1ps;
  gains.max_speed_mps = params.max_command_speed_mps;
  for (std::size_t k = 0; k < max_steps; ++k) {
    if (stop && stop->load()) break;
    const double t = to_seconds(sim.time_ns() - t0_ns);
    // Observe: the newest mocap sample (dropouts keep the previous one).
    bool fresh = false;
    for (const MocapSample& s : sim.take_mocap_samples()) {
      p_obs = s.p_W_m;
      yaw_obs = s.yaw_rad;
      fresh = true;
      have_obs = true;
    }
    const CircleReference ref = traj.at(t);
    core::TrackingReference tracked;
    tracked.p_W_m = ref.p_W_m;
    tracked.lead_v_W_mps =
        traj.at(core::lead_time_s(t, params.lookahead_s, traj.duration_s())).v_W_mps;
    tracked.yaw_rad = ref.yaw_rad;
    tracked.yaw_rate_ff_radps =
        core::yaw_feed_forward(ref.yaw_rad, traj.at(t + core::kYawFeedForwardStep_s).yaw_rad);
    const core::TrackingCommand law = core::track_reference(tracked, p_obs, yaw_obs, gains);
    VelocityCommand cmd;
    cmd.v_W_mps = law.v_W_mps;
    cmd.yaw_rate_radps = law.yaw_rate_radps;
    if (ref.done && sim.status().landed) {
      cmd = VelocityCommand{};
    }
    sim.set_velocity_command(cmd);
    if (fresh && have_obs) {
      demo.samples.push_back(DemoSample{t, p_obs, yaw_obs, cmd});
    }
    const Eigen::Vector3d p_true = sim.true_state().p_W_m;
    if (ref.in_laps) {
      const double e = traj.distance_to_circle_m(p_true);
      err_sum += e;
      ++err_n;
      demo.max_tracking_error_m = std::max(demo.max_tracking_error_m, e);
    }
    ref_err_sum += (ref.p_W_m - p_true).norm();
    ++ref_n;
    sim.step(dt_ns);
    if (ref.done && sim.status().landed) {
      landed_s += dt_s;
      if (landed_s >= kLandedHold_s) {
        sim.set_mode(FlightMode::kLand);
        sim.step(to_nanos(0.3));
        demo.completed = true;
        break;
      }
    }
  }
  demo.mean_tracking_error_m = err_n ? err_sum / static_cast<double>(err_n) : 0.0;
  demo.mean_reference_error_m = ref_n ? ref_err_sum / static_cast<double>(ref_n) : 0.0;
  demo.collided = sim.status().collided;
  demo.min_clearance_m = sim.min_clearance_m();
  return demo;
}

}  // namespace dvpf::sim
