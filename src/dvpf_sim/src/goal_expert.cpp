#include "dvpf/sim/goal_expert.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "dvpf/core/reference_tracking.hpp"
#include "dvpf/sim/error.hpp"
#include "dvpf/sim/sim_time.hpp"

namespace dvpf::sim {

void GoalExpertParams::validate() const {
  auto need = [](bool ok, const char* field, double v) {
    if (!ok) {
      throw SimError(std::string("GoalExpertParams: field '") + field +
                     "' is invalid: " + std::to_string(v));
    }
  };
  need(std::isfinite(cruise_speed_mps) && cruise_speed_mps > 0.05, "cruise_speed_mps",
       cruise_speed_mps);
  need(std::isfinite(accel_mps2) && accel_mps2 > 0.0, "accel_mps2", accel_mps2);
  need(std::isfinite(rate_hz) && rate_hz >= 1.0 && rate_hz <= 1000.0, "rate_hz", rate_hz);
  need(std::isfinite(position_gain_1ps) && position_gain_1ps > 0.0, "position_gain_1ps",
       position_gain_1ps);
  need(std::isfinite(goal_tolerance_m) && goal_tolerance_m > 0.0, "goal_tolerance_m",
       goal_tolerance_m);
  need(max_steps > 1, "max_steps", max_steps);
}

std::optional<Demonstration> fly_to_goal(Simulator& sim, const GoalExpertParams& params,
                                         const std::atomic<bool>* stop) {
  params.validate();
  if (!sim.world().goal) return std::nullopt;
  const Eigen::Vector3d start = sim.true_state().p_W_m;
  const Eigen::Vector3d goal = sim.world().goal->center_m;
  auto path = plan_path(sim.world(), start, goal, params.planner);
  if (!path) return std::nullopt;
  const PolylineTrajectory traj(*path, params.cruise_speed_mps, params.accel_mps2);

  Demonstration demo;
  demo.rate_hz = params.rate_hz;
  const std::int64_t dt_ns = to_nanos(1.0 / params.rate_hz);
  const double dt_s = to_seconds(dt_ns);
  const std::int64_t t0_ns = sim.time_ns();
  sim.set_mode(FlightMode::kVelocity);

  Eigen::Vector3d p_obs = start;
  double yaw_obs = sim.true_state().yaw_rad();
  double err_sum = 0.0, ref_sum = 0.0;
  std::size_t n = 0;
  double settled_s = -1.0;
  core::TrackingGains gains;
  gains.position_gain_1ps = params.position_gain_1ps;
  gains.yaw_gain_1ps = params.yaw_gain_1ps;
  gains.max_speed_mps = params.max_command_speed_mps;
  gains.max_yaw_rate_radps = params.max_yaw_rate_radps;
  for (int k = 0; k < params.max_steps; ++k) {
    if (stop && stop->load()) break;
    const double t = to_seconds(sim.time_ns() - t0_ns);
    bool fresh = false;
    for (const MocapSample& s : sim.take_mocap_samples()) {
      p_obs = s.p_W_m;
      yaw_obs = s.yaw_rad;
      fresh = true;
    }
    Eigen::Vector3d p_ref, v_ref;
    traj.sample(t, p_ref, v_ref);
    core::TrackingReference tracked;
    tracked.p_W_m = p_ref;
    Eigen::Vector3d p_lead;
    traj.sample(core::lead_time_s(t, params.lookahead_s, traj.duration_s()), p_lead,
                tracked.lead_v_W_mps);
    // Face the direction of travel while moving (no feed-forward); else keep the heading.
    tracked.yaw_rad = v_ref.head<2>().norm() > 0.1 ? std::atan2(v_ref.y(), v_ref.x()) : yaw_obs;
    const core::TrackingCommand law = core::track_reference(tracked, p_obs, yaw_obs, gains);
    VelocityCommand cmd;
    cmd.v_W_mps = law.v_W_mps;
    cmd.yaw_rate_radps = law.yaw_rate_radps;
    sim.set_velocity_command(cmd);
    if (fresh) demo.samples.push_back(DemoSample{t, p_obs, yaw_obs, cmd});

    const Eigen::Vector3d p_true = sim.true_state().p_W_m;
    const double e = (p_ref - p_true).norm();
    err_sum += e;
    ref_sum += e;
    ++n;
    demo.max_tracking_error_m = std::max(demo.max_tracking_error_m, e);
    sim.step(dt_ns);

    if (settled_s < 0.0 && t >= traj.duration_s() &&
        (sim.true_state().p_W_m - goal).norm() < params.goal_tolerance_m) {
      settled_s = 0.0;
      demo.completed = true;
    }
    if (settled_s >= 0.0) {
      settled_s += dt_s;
      if (settled_s >= params.settle_s) break;
    }
  }
  demo.mean_tracking_error_m = n ? err_sum / static_cast<double>(n) : 0.0;
  demo.mean_reference_error_m = n ? ref_sum / static_cast<double>(n) : 0.0;
  demo.collided = sim.status().collided;
  demo.min_clearance_m = sim.min_clearance_m();
  return demo;
}

}  // namespace dvpf::sim
