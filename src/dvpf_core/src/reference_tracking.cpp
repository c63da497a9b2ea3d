#include "dvpf/core/reference_tracking.hpp"

#include "dvpf/core/angle.hpp"

namespace dvpf::core {

TrackingCommand track_reference(const TrackingReference& ref, const Eigen::Vector3d& p_obs,
                                double yaw_obs, const TrackingGains& g) {
  TrackingCommand c;
  c.v_W_mps = ref.lead_v_W_mps + g.position_gain_1ps * (ref.p_W_m - p_obs);
  const double speed = c.v_W_mps.norm();
  if (speed > g.max_speed_mps) c.v_W_mps *= g.max_speed_mps / speed;
  c.yaw_rate_radps =
      std::clamp(ref.yaw_rate_ff_radps + g.yaw_gain_1ps * wrap_angle(ref.yaw_rad - yaw_obs),
                 -g.max_yaw_rate_radps, g.max_yaw_rate_radps);
  return c;
}

}  // namespace dvpf::core
