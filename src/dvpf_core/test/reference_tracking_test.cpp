#include "dvpf/core/reference_tracking.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "dvpf/core/angle.hpp"

namespace dvpf::core {
namespace {

// Tests the law term by term: lead velocity plus gain times the position error, the yaw
// feed-forward plus gain times the wrapped yaw error.
TEST(ReferenceTracking, LeadPlusGainTimesError) {
  TrackingReference r;
  r.p_W_m = Eigen::Vector3d(1.0, 2.0, 0.5);
  r.lead_v_W_mps = Eigen::Vector3d(0.2, -0.1, 0.0);
  r.yaw_rad = 0.3;
  r.yaw_rate_ff_radps = 0.5;
  TrackingGains g;
  g.position_gain_1ps = 1.5;
  g.yaw_gain_1ps = 2.0;
  g.max_speed_mps = 10.0;
  const TrackingCommand c = track_reference(r, Eigen::Vector3d(0.9, 2.0, 0.6), 0.1, g);
  EXPECT_NEAR(c.v_W_mps.x(), 0.2 + 1.5 * 0.1, 1e-12);
  EXPECT_NEAR(c.v_W_mps.y(), -0.1, 1e-12);
  EXPECT_NEAR(c.v_W_mps.z(), 1.5 * -0.1, 1e-12);
  EXPECT_NEAR(c.yaw_rate_radps, 0.5 + 2.0 * 0.2, 1e-12);
}

// Tests that the yaw error is wrapped: a reference just past +pi seen from just below -pi is
// a small positive error, not almost 2 pi.
TEST(ReferenceTracking, YawErrorIsWrapped) {
  TrackingReference r;
  r.yaw_rad = kPi - 0.05;
  TrackingGains g;
  g.yaw_gain_1ps = 1.0;
  const TrackingCommand c = track_reference(r, Eigen::Vector3d::Zero(), -kPi + 0.05, g);
  EXPECT_NEAR(c.yaw_rate_radps, -0.1, 1e-12);
}

// Tests the clamps: the speed is scaled down keeping the direction, the yaw rate clamped.
TEST(ReferenceTracking, ClampsSpeedAndYawRate) {
  TrackingReference r;
  r.p_W_m = Eigen::Vector3d(3.0, 4.0, 0.0);
  r.yaw_rad = 1.0;
  TrackingGains g;
  g.position_gain_1ps = 1.0;
  g.max_speed_mps = 2.0;
  g.yaw_gain_1ps = 5.0;
  g.max_yaw_rate_radps = 1.0;
  const TrackingCommand c = track_reference(r, Eigen::Vector3d::Zero(), 0.0, g);
  EXPECT_NEAR(c.v_W_mps.norm(), 2.0, 1e-12);
  EXPECT_NEAR(c.v_W_mps.x() / c.v_W_mps.y(), 0.75, 1e-12);
  EXPECT_DOUBLE_EQ(c.yaw_rate_radps, 1.0);
  r.yaw_rad = -1.0;
  EXPECT_DOUBLE_EQ(track_reference(r, Eigen::Vector3d::Zero(), 0.0, g).yaw_rate_radps, -1.0);
  // The default yaw clamp is none.
  g.max_yaw_rate_radps = TrackingGains{}.max_yaw_rate_radps;
  EXPECT_NEAR(track_reference(r, Eigen::Vector3d::Zero(), 0.0, g).yaw_rate_radps, -5.0, 1e-12);
}

// Tests the look-ahead clamp at the end of the reference and the feed-forward's fixed step.
TEST(ReferenceTracking, LeadTimeAndFeedForward) {
  EXPECT_DOUBLE_EQ(lead_time_s(1.0, 0.2, 5.0), 1.2);
  EXPECT_DOUBLE_EQ(lead_time_s(4.9, 0.2, 5.0), 5.0);
  EXPECT_DOUBLE_EQ(lead_time_s(6.0, 0.2, 5.0), 5.0);
  EXPECT_DOUBLE_EQ(kYawFeedForwardStep_s, 0.01);
  EXPECT_NEAR(yaw_feed_forward(1.0, 1.0 + 0.8 * kYawFeedForwardStep_s), 0.8, 1e-12);
}

}  // namespace
}  // namespace dvpf::core
