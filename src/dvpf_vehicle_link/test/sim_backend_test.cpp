// Tests of SimBackend: the simulator behind the VehicleBackend interface.
#include "dvpf/vehicle_link/sim_backend.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace dvpf::vehicle_link {
namespace {

constexpr std::int64_t kSecond = 1'000'000'000;

SimBackendConfig hovering_at(double x, double y, double z) {
  SimBackendConfig c;
  c.simulator.initial_p_W_m = Eigen::Vector3d(x, y, z);
  c.simulator.start_hovering = true;
  c.simulator.mocap.dropout_probability = 0.0;
  c.simulator.seed = 7;
  return c;
}

// Tests that a hovering start delivers 100 Hz pose samples near the start pose.
TEST(SimBackendTest, HoveringStartDeliversPoseSamplesAtTheMocapRate) {
  SimBackend b(hovering_at(0.5, -0.5, 1.0));
  EXPECT_EQ(b.status().mode, BackendMode::kHold);
  EXPECT_FALSE(b.status().landed);
  b.step(kSecond);
  const auto samples = b.take_pose_samples();
  EXPECT_NEAR(static_cast<double>(samples.size()), 100.0, 1.0);
  ASSERT_FALSE(samples.empty());
  const PoseSample& s = samples.back();
  EXPECT_NEAR(s.x_m, 0.5, 0.05);
  EXPECT_NEAR(s.y_m, -0.5, 0.05);
  EXPECT_NEAR(s.z_m, 1.0, 0.05);
  EXPECT_NEAR(s.roll_rad, 0.0, 0.05);
  EXPECT_NEAR(s.pitch_rad, 0.0, 0.05);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    EXPECT_GT(samples[i].t_sim_ns, samples[i - 1].t_sim_ns);
    EXPECT_EQ(samples[i].sequence, samples[i - 1].sequence + 1);  // no dropouts configured
  }
  EXPECT_TRUE(b.take_pose_samples().empty());
}

// Tests that velocity mode tracks a command and land mode comes down and disarms.
TEST(SimBackendTest, TracksVelocityCommandsAndLands) {
  SimBackend b(hovering_at(0.0, 0.0, 1.0));
  b.set_mode(BackendMode::kVelocity);
  b.set_velocity_command({0.5, 0.0, 0.0, 0.0});
  b.step(2 * kSecond);
  EXPECT_EQ(b.status().mode, BackendMode::kVelocity);
  const double x = b.simulator().true_state().p_W_m.x();
  EXPECT_GT(x, 0.6);
  EXPECT_LT(x, 1.1);
  b.set_mode(BackendMode::kLand);
  b.step(6 * kSecond);
  EXPECT_TRUE(b.status().landed);
  EXPECT_FALSE(b.status().armed);
  EXPECT_EQ(b.status().mode, BackendMode::kIdle);
}

// Tests that the simulator's own command timeout is off (the node's watchdog decides).
TEST(SimBackendTest, KeepsTheLastCommandWithoutATimeout) {
  SimBackend b(hovering_at(0.0, 0.0, 1.0));
  b.set_mode(BackendMode::kVelocity);
  b.set_velocity_command({0.0, 0.3, 0.0, 0.0});
  b.step(3 * kSecond);
  EXPECT_EQ(b.status().mode, BackendMode::kVelocity);
  EXPECT_GT(b.simulator().true_state().p_W_m.y(), 0.6);
}

// Tests that a non-finite command throws and leaves the previous one in place.
TEST(SimBackendTest, RefusesNonFiniteCommands) {
  SimBackend b(hovering_at(0.0, 0.0, 1.0));
  b.set_mode(BackendMode::kVelocity);
  b.set_velocity_command({0.4, 0.0, 0.0, 0.0});
  EXPECT_THROW(b.set_velocity_command({std::nan(""), 0.0, 0.0, 0.0}), std::invalid_argument);
  b.step(kSecond);
  EXPECT_GT(b.simulator().true_state().p_W_m.x(), 0.2);
}

// Tests that the camera renders a finite coloured cloud, and that no camera means false.
TEST(SimBackendTest, RendersFiniteCameraClouds) {
  SimBackend none(hovering_at(0.0, 0.0, 1.0));
  EXPECT_FALSE(none.camera_job());

  SimBackendConfig c = hovering_at(0.0, 0.0, 1.0);
  c.camera = sim::RgbdCameraParams{};
  c.camera->express_in_world = true;
  SimBackend b(c);
  const VehicleBackend::CameraJob job = b.camera_job();
  ASSERT_TRUE(job);
  b.step(kSecond);  // the job renders the moment it was made, whatever the backend does since
  CloudFrame f;
  job(f);
  EXPECT_EQ(f.t_sim_ns, 0);
  EXPECT_EQ(f.frame_id, "world");
  ASSERT_GT(f.xyz_m.size(), 300U);
  EXPECT_EQ(f.xyz_m.size() % 3, 0U);
  EXPECT_EQ(f.rgb.size(), f.xyz_m.size());
  for (float v : f.xyz_m) ASSERT_TRUE(std::isfinite(v));
}

}  // namespace
}  // namespace dvpf::vehicle_link
