#include "dvpf/planner/circle_expert.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dvpf/core/reference_tracking.hpp"
#include "dvpf/sim/circle_expert.hpp"

namespace dvpf::planner {

struct CircleExpert::Impl {
  sim::CircleExpertParams params;
  sim::CircleTrajectory trajectory;
  double t_start_s = 0.0;  // trajectory time of the expert's start
  double t_end_s = 0.0;    // trajectory time where the expert stops
  Impl(const sim::CircleExpertParams& p, double yaw0) : params(p), trajectory(p, yaw0) {}
};

CircleExpert::CircleExpert(const CircleExpertOptions& o, double initial_yaw_rad) {
  sim::CircleExpertParams p;
  p.plane = o.vertical ? sim::CirclePlane::kVertical : sim::CirclePlane::kHorizontal;
  p.center_W_m = Eigen::Vector3d(o.center_m[0], o.center_m[1], o.center_m[2]);
  p.radius_m = o.radius_m;
  p.speed_mps = o.speed_mps;
  p.laps = o.laps;
  p.clockwise = o.clockwise;
  p.yaw_mode = o.tangent_yaw ? sim::YawMode::kTangent : sim::YawMode::kFixed;
  p.fixed_yaw_rad = o.fixed_yaw_rad;
  p.climb_speed_mps = o.climb_speed_mps;
  p.position_gain_1ps = o.position_gain_1ps;
  p.lookahead_s = o.lookahead_s;
  p.yaw_gain_1ps = o.yaw_gain_1ps;
  p.max_command_speed_mps = o.max_speed_mps;
  if (!(std::isfinite(o.max_speed_mps) && o.max_speed_mps > 0.0)) {
    throw std::invalid_argument("expert.max_speed_mps must be > 0");
  }
  try {
    impl_ = std::make_unique<Impl>(p, initial_yaw_rad);
  } catch (const std::exception& e) {
    throw std::invalid_argument(e.what());
  }
  const sim::CircleTrajectory& tr = impl_->trajectory;
  constexpr double kScan_s = 0.001;
  const double cz = p.center_W_m.z();
  impl_->t_end_s = tr.duration_s();
  if (o.skip_takeoff) {
    // The end of the climb: the first time the reference reaches the centre.
    double t = 0.0;
    while (t < tr.duration_s() && (tr.at(t).p_W_m - p.center_W_m).norm() > 1e-9) t += kScan_s;
    impl_->t_start_s = t;
  }
  if (!o.land_at_end) {
    // The start of the descent: the last time the reference is at the centre.
    double t = tr.duration_s();
    while (t > impl_->t_start_s && tr.at(t).p_W_m.z() < cz - 1e-9) t -= kScan_s;
    impl_->t_end_s = t;
  }
}

CircleExpert::~CircleExpert() = default;
CircleExpert::CircleExpert(CircleExpert&&) noexcept = default;
CircleExpert& CircleExpert::operator=(CircleExpert&&) noexcept = default;

double CircleExpert::duration_s() const { return impl_->t_end_s - impl_->t_start_s; }

double CircleExpert::distance_to_circle_m(const std::array<double, 3>& p) const {
  return impl_->trajectory.distance_to_circle_m(Eigen::Vector3d(p[0], p[1], p[2]));
}

ExpertCommand CircleExpert::command(double t_s, const std::array<double, 4>& obs) const {
  const sim::CircleExpertParams& p = impl_->params;
  const sim::CircleTrajectory& tr = impl_->trajectory;
  ExpertCommand c;
  const double t = impl_->t_start_s + std::max(0.0, t_s);
  const bool hold = t >= impl_->t_end_s;
  const double tr_t = std::min(t, impl_->t_end_s);
  const sim::CircleReference ref = tr.at(tr_t);
  c.reference_m = {ref.p_W_m.x(), ref.p_W_m.y(), ref.p_W_m.z()};
  c.in_laps = ref.in_laps;
  const Eigen::Vector3d p_obs(obs[0], obs[1], obs[2]);
  core::TrackingReference tracked;
  tracked.p_W_m = ref.p_W_m;
  tracked.yaw_rad = ref.yaw_rad;
  if (!hold) {  // holding at the end: position and yaw only, no lead, no feed-forward
    tracked.lead_v_W_mps = tr.at(core::lead_time_s(tr_t, p.lookahead_s, impl_->t_end_s)).v_W_mps;
    tracked.yaw_rate_ff_radps =
        core::yaw_feed_forward(ref.yaw_rad, tr.at(tr_t + core::kYawFeedForwardStep_s).yaw_rad);
  }
  core::TrackingGains gains;
  gains.position_gain_1ps = p.position_gain_1ps;
  gains.yaw_gain_1ps = p.yaw_gain_1ps;
  gains.max_speed_mps = p.max_command_speed_mps;
  const core::TrackingCommand law = core::track_reference(tracked, p_obs, obs[3], gains);
  c.velocity = {law.v_W_mps.x(), law.v_W_mps.y(), law.v_W_mps.z(), law.yaw_rate_radps};
  c.done = hold;
  if (ref.done && p_obs.z() < 0.05) {
    c.velocity = {0.0, 0.0, 0.0, 0.0};
    c.done = true;
  }
  return c;
}

}  // namespace dvpf::planner
