// The reference-tracking law of every DVPF expert (dvpf_sim's circle and goal experts, the
// planner's expert mode): a velocity command that leads the reference and corrects the
// observed position error, clamped to a speed, and a yaw rate that feeds the reference's yaw
// rate forward and corrects the observed (wrapped) yaw error, clamped to a yaw rate.
//
//   v        = v_ref(min(t + lookahead, t_end)) + position_gain * (p_ref(t) - p_obs),
//              scaled down to max_speed when longer
//   yaw_rate = clamp(yaw_rate_ff + yaw_gain * wrap(yaw_ref(t) - yaw_obs), +-max_yaw_rate)
//   yaw_rate_ff = (yaw_ref(t + kYawFeedForwardStep_s) - yaw_ref(t)) / kYawFeedForwardStep_s
//
// The feed-forward is a property of the reference (its yaw rate), not of the caller's loop
// rate: one fixed forward-difference step for every caller.
#pragma once

#include <algorithm>
#include <limits>

#include <Eigen/Core>

namespace dvpf::core {

/// The step of the yaw feed-forward's forward difference.
inline constexpr double kYawFeedForwardStep_s = 0.01;

struct TrackingGains {
  double position_gain_1ps = 1.5;
  double yaw_gain_1ps = 2.0;
  /// Commanded speeds above this are scaled down to it (direction kept).
  double max_speed_mps = 2.0;
  /// Commanded yaw rates are clamped to +-this (infinite: no clamp).
  double max_yaw_rate_radps = std::numeric_limits<double>::infinity();
};

/// What the law needs of the reference at control time t.
struct TrackingReference {
  Eigen::Vector3d p_W_m = Eigen::Vector3d::Zero();  ///< reference position at t
  /// Reference velocity at the look-ahead time (lead_time_s).
  Eigen::Vector3d lead_v_W_mps = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;            ///< reference yaw at t
  double yaw_rate_ff_radps = 0.0;  ///< feed-forward yaw rate (yaw_feed_forward)
};

struct TrackingCommand {
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();
  double yaw_rate_radps = 0.0;
};

/// The look-ahead time: t + lookahead, never past the end of the reference.
inline double lead_time_s(double t_s, double lookahead_s, double end_s) {
  return std::min(t_s + lookahead_s, end_s);
}

/// The feed-forward yaw rate from the reference yaw at t and at t + kYawFeedForwardStep_s
/// (both unwrapped).
inline double yaw_feed_forward(double yaw_at_t_rad, double yaw_after_step_rad) {
  return (yaw_after_step_rad - yaw_at_t_rad) / kYawFeedForwardStep_s;
}

/// The law above for the observed position and yaw.
TrackingCommand track_reference(const TrackingReference& reference,
                                const Eigen::Vector3d& observed_p_W_m, double observed_yaw_rad,
                                const TrackingGains& gains);

}  // namespace dvpf::core
