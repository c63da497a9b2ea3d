// Tests of VehicleLinkNode on the in-process transport, stepped by hand (no wall clock).
#include "dvpf/vehicle_link/vehicle_link_node.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/transport/inprocess.hpp"
#include "dvpf/transport/service.hpp"
#include "dvpf/transport/topics.hpp"
#include "dvpf/vehicle_link/sim_backend.hpp"

namespace dvpf::vehicle_link {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kStep = 2 * kMs;

int next_domain() {
  static std::atomic<int> d{150};
  return d++;
}

class VehicleLinkNodeTest : public ::testing::Test {
 protected:
  VehicleLinkNodeTest() : participant_(transport::make_inprocess_participant(next_domain())) {
    params_.mocap.dropout_probability = 0.0;
  }

  void make_node() {
    SimBackendConfig c;
    c.simulator.start_hovering = params_.start == StartMode::kHovering;
    c.simulator.controller.max_speed_z_mps = params_.watchdog.max_speed_z_mps;
    c.simulator.initial_p_W_m = Eigen::Vector3d(0.0, 0.0, 1.0);
    c.simulator.mocap = params_.mocap;
    if (params_.camera_rate_hz > 0.0) c.camera = params_.camera;
    poses_ = participant_->create_subscriber<msg::PoseStamped>(
        topics::kPose, topics::pose_qos(),
        {[this](const msg::PoseStamped& m) { pose_log_.push_back(m); }, true, {}});
    statuses_ = participant_->create_subscriber<msg::VehicleStatus>(
        topics::kVehicleStatus, topics::status_qos(),
        {[this](const msg::VehicleStatus& m) { status_log_.push_back(m); }, true, {}});
    heartbeats_ = participant_->create_subscriber<msg::Heartbeat>(
        topics::kHeartbeat, topics::heartbeat_qos(),
        {[this](const msg::Heartbeat& m) { heartbeat_log_.push_back(m); }, true, {}});
    clouds_ = participant_->create_subscriber<msg::PointCloud>(
        topics::kCameraCloud, topics::cloud_qos(),
        {[this](const msg::PointCloud& m) { cloud_log_.push_back(m); }, true, {}});
    commands_ = participant_->create_publisher<msg::VelocityCommand>(topics::kVelocityCommand,
                                                                     topics::command_qos());
    node_ =
        std::make_unique<VehicleLinkNode>(params_, std::make_unique<SimBackend>(c), *participant_);
  }

  // Runs for `ms` of simulated time; sends `cmd` every 20 ms when given.
  void run_ms(std::int64_t ms, const msg::VelocityCommand* cmd = nullptr) {
    for (std::int64_t t = 0; t < ms * kMs; t += kStep) {
      if (cmd != nullptr && (t % (20 * kMs)) == 0) commands_->publish(*cmd);
      node_->advance(kStep);
    }
  }

  // Sends an operator request (stamped age_ns ago) over the service and returns the answer
  // (the node serves it in one step; in-process, the reply is delivered at once).
  msg::OperatorReply ask(msg::OperatorCommand c, double h = 0.0, std::int64_t age_ns = 0) {
    if (!operator_) {
      operator_ =
          std::make_unique<transport::ServiceClient<msg::OperatorRequest, msg::OperatorReply>>(
              *participant_, topics::kOperatorService, "test/1/operator");
    }
    msg::OperatorRequest rq;
    rq.header.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count() -
                         age_ns;
    rq.command = static_cast<std::uint8_t>(c);
    rq.height_m = h;
    rq.operator_name = "test";
    const std::uint64_t id = operator_->send(rq);
    node_->advance(kStep);
    auto r = operator_->wait_reply(id, std::chrono::milliseconds(500));  // already delivered
    EXPECT_TRUE(r.has_value());
    return r.value_or(msg::OperatorReply{});
  }

  static msg::VelocityCommand command(double vx, double vy = 0.0, double vz = 0.0) {
    msg::VelocityCommand c;
    c.vx_mps = vx;
    c.vy_mps = vy;
    c.vz_mps = vz;
    return c;
  }

  VehicleLinkParams params_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Subscriber<msg::PoseStamped>> poses_;
  std::unique_ptr<transport::Subscriber<msg::VehicleStatus>> statuses_;
  std::unique_ptr<transport::Subscriber<msg::Heartbeat>> heartbeats_;
  std::unique_ptr<transport::Subscriber<msg::PointCloud>> clouds_;
  std::unique_ptr<transport::Publisher<msg::VelocityCommand>> commands_;
  std::vector<msg::PoseStamped> pose_log_;
  std::vector<msg::VehicleStatus> status_log_;
  std::vector<msg::Heartbeat> heartbeat_log_;
  std::vector<msg::PointCloud> cloud_log_;
  std::unique_ptr<VehicleLinkNode> node_;
  std::unique_ptr<transport::ServiceClient<msg::OperatorRequest, msg::OperatorReply>> operator_;
};

// Tests that poses come at 100 Hz, status at 10 Hz and heartbeats at 1 Hz of simulated time.
TEST_F(VehicleLinkNodeTest, PublishesPoseStatusAndHeartbeatAtTheirRates) {
  make_node();
  run_ms(2000);
  EXPECT_NEAR(static_cast<double>(pose_log_.size()), 200.0, 2.0);
  EXPECT_NEAR(static_cast<double>(status_log_.size()), 20.0, 1.0);
  EXPECT_NEAR(static_cast<double>(heartbeat_log_.size()), 2.0, 1.0);
  EXPECT_TRUE(cloud_log_.empty());  // camera off by default
  ASSERT_FALSE(pose_log_.empty());
  EXPECT_EQ(pose_log_.back().header.frame_id, "world");
  EXPECT_NEAR(pose_log_.back().z_m, 1.0, 0.05);
  EXPECT_EQ(heartbeat_log_.back().node_name, "vehicle_link");
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kHold));
  EXPECT_FALSE(status_log_.back().failsafe_active);
  EXPECT_EQ(node_->stats().failsafe, FailsafeState::kWaiting);
}

// Tests that commands move the vehicle, and that stopping them holds, then lands.
TEST_F(VehicleLinkNodeTest, TracksCommandsThenHoldsThenLandsWhenTheyStop) {
  make_node();
  const msg::VelocityCommand fwd = command(0.5);
  run_ms(2000, &fwd);
  ASSERT_FALSE(pose_log_.empty());
  EXPECT_GT(pose_log_.back().x_m, 0.6);
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kFlying));
  EXPECT_EQ(node_->stats().failsafe, FailsafeState::kTracking);
  EXPECT_GE(node_->stats().command_apply_samples, 99U);  // every accepted command is timed

  status_log_.clear();
  run_ms(600);  // > 0.5 s without commands
  EXPECT_EQ(node_->stats().failsafe, FailsafeState::kHold);
  ASSERT_FALSE(status_log_.empty());
  EXPECT_TRUE(status_log_.back().failsafe_active);
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kHold));
  EXPECT_GT(status_log_.back().last_command_age_s, 0.5);
  const double x_hold = pose_log_.back().x_m;
  run_ms(1000);
  EXPECT_NEAR(pose_log_.back().x_m, x_hold, 0.3);  // stopped, not drifting on

  run_ms(1600);  // past 3 s since the last command
  EXPECT_EQ(node_->stats().failsafe, FailsafeState::kLanding);
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kLanding));
  run_ms(5000);
  EXPECT_EQ(node_->stats().failsafe, FailsafeState::kLanded);
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kLanded));
  EXPECT_FALSE(status_log_.back().armed);
  EXPECT_LT(pose_log_.back().z_m, 0.2);
}

// Tests the re-launch rule (failsafe.relaunch: operator, the default): after a failsafe
// landing, fresh planner commands do not launch the vehicle (counted as ignored); the operator
// takes off and resumes, and then the planner's commands fly it again.
TEST_F(VehicleLinkNodeTest, AfterAFailsafeLandingOnlyTheOperatorRelaunches) {
  make_node();
  const msg::VelocityCommand fwd = command(0.5);
  run_ms(1000, &fwd);
  run_ms(9000);  // hold, land, touch down
  ASSERT_EQ(node_->stats().failsafe, FailsafeState::kLanded);
  const std::uint64_t ignored_before = node_->stats().commands_ignored;
  const msg::VelocityCommand climb = command(0.3, 0.0, 0.5);
  run_ms(3000, &climb);  // a link that came back: fresh commands, 50 per second
  EXPECT_EQ(node_->stats().failsafe, FailsafeState::kLanded);
  EXPECT_LT(pose_log_.back().z_m, 0.2) << "a fresh command re-launched the vehicle";
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kLanded));
  EXPECT_GE(node_->stats().commands_ignored - ignored_before, 140U);

  msg::OperatorReply r = ask(msg::OperatorCommand::kResume);
  EXPECT_FALSE(r.accepted) << "resume from the ground: " << r.message;
  r = ask(msg::OperatorCommand::kTakeOff, 1.0);
  ASSERT_TRUE(r.accepted) << r.message;
  run_ms(5000, &climb);  // the operator flies; the planner's commands are overridden
  EXPECT_NEAR(pose_log_.back().z_m, 1.0, 0.1);
  EXPECT_EQ(node_->stats().operator_mode, OperatorMode::kHold);
  r = ask(msg::OperatorCommand::kResume);
  ASSERT_TRUE(r.accepted) << r.message;
  const double x0 = pose_log_.back().x_m;
  run_ms(1000, &fwd);
  EXPECT_EQ(node_->stats().failsafe, FailsafeState::kTracking);
  EXPECT_GT(pose_log_.back().x_m - x0, 0.3) << "the planner does not fly after the resume";
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kFlying));
}

// Tests the old rule (failsafe.relaunch: command): the next valid command after a failsafe
// landing flies the vehicle again (unattended simulations).
TEST_F(VehicleLinkNodeTest, RelaunchOnCommandFliesTheNextCommandAfterALanding) {
  params_.watchdog.relaunch = Relaunch::kCommand;
  make_node();
  const msg::VelocityCommand fwd = command(0.5);
  run_ms(1000, &fwd);
  run_ms(9000);
  ASSERT_EQ(node_->stats().failsafe, FailsafeState::kLanded);
  const msg::VelocityCommand climb = command(0.0, 0.0, 0.5);
  run_ms(2000, &climb);
  EXPECT_EQ(node_->stats().failsafe, FailsafeState::kTracking);
  EXPECT_GT(pose_log_.back().z_m, 0.5);
}

// Tests that the status advertises the limits, that commands over a limit (within 2x) are
// saturated, counted and flown at the limit, and that the failsafe stays off meanwhile.
TEST_F(VehicleLinkNodeTest, AdvertisesLimitsAndSaturatesOverLimitCommands) {
  params_.watchdog.max_speed_xy_mps = 1.0;
  // 3 s at 1 m/s along y leaves the default fence (|y| <= 2.5 m); the fence has its own test.
  params_.geofence.max_m[1] = 10.0;
  make_node();
  msg::VelocityCommand eager = command(0.0, 1.8);  // 1.8x the horizontal limit
  eager.yaw_rate_radps = 3.0;                      // 1.5x the yaw-rate limit
  run_ms(3000, &eager);
  const NodeStats s = node_->stats();
  EXPECT_EQ(s.commands_rejected, 0U);
  EXPECT_EQ(s.commands_saturated, s.commands_accepted);
  EXPECT_GE(s.commands_saturated, 149U);
  EXPECT_EQ(s.failsafe_events, 0U);
  EXPECT_EQ(s.failsafe, FailsafeState::kTracking);
  ASSERT_FALSE(status_log_.empty());
  const msg::VehicleStatus& st = status_log_.back();
  EXPECT_GE(st.saturated_commands, 140U);
  EXPECT_DOUBLE_EQ(st.max_speed_xy_mps, 1.0);
  EXPECT_DOUBLE_EQ(st.max_speed_z_mps, params_.watchdog.max_speed_z_mps);
  EXPECT_DOUBLE_EQ(st.max_yaw_rate_radps, 2.0);
  EXPECT_DOUBLE_EQ(st.saturation_bound, 2.0);
  EXPECT_DOUBLE_EQ(st.max_accel_mps2, 0.0);
  EXPECT_FALSE(st.failsafe_active);
  // Flown at the limit (1 m/s), not at the commanded 1.8 m/s: over the last second.
  ASSERT_GT(pose_log_.size(), 100U);
  const auto& a = pose_log_[pose_log_.size() - 101];
  const auto& b = pose_log_.back();
  const double v =
      (b.y_m - a.y_m) / (static_cast<double>(b.header.stamp_ns - a.header.stamp_ns) * 1e-9);
  EXPECT_NEAR(v, 1.0, 0.15);
}

// Tests the geofence in the loop: commanded up at 1 m/s for 4 s from 1 m, the simulated vehicle
// climbs to the 1.5 m ceiling and holds there (a hovering vehicle fails the climb, one without
// the fence would be at about 5 m); the fence is counted and reported in the status and the
// heartbeat, and the command stream keeps the failsafe off.
TEST_F(VehicleLinkNodeTest, GeofenceHoldsTheVehicleAtTheFence) {
  params_.geofence.max_m[2] = 1.5;
  make_node();
  const msg::VelocityCommand up = command(0.0, 0.0, 1.0);
  run_ms(4000, &up);
  ASSERT_GT(pose_log_.size(), 300U);
  double top = 0.0;
  for (const msg::PoseStamped& p : pose_log_) top = std::max(top, p.z_m);
  std::cout << "[measured] geofence ceiling 1.5 m: highest pose " << top << " m, last "
            << pose_log_.back().z_m << " m\n";
  EXPECT_GT(pose_log_.back().z_m, 1.4);
  EXPECT_LE(top, 1.5 + params_.geofence.breach_tolerance_m);
  const NodeStats s = node_->stats();
  EXPECT_EQ(s.geofence_events, 1U);  // one approach, held since
  EXPECT_GT(s.geofence_limited_steps, 500U);
  EXPECT_EQ(s.geofence_breaches, 0U);
  EXPECT_EQ(s.failsafe_events, 0U);
  EXPECT_EQ(s.commands_rejected, 0U);
  ASSERT_FALSE(status_log_.empty());
  EXPECT_NE(status_log_.back().message.find("AT GEOFENCE, geofence events 1 (breaches 0)"),
            std::string::npos)
      << status_log_.back().message;
  ASSERT_FALSE(heartbeat_log_.empty());
  EXPECT_NE(heartbeat_log_.back().detail.find("geofence events 1 (breaches 0)"), std::string::npos)
      << heartbeat_log_.back().detail;
}

// Tests the operator commands over the service on a simulated vehicle that starts on the
// floor: take off to 1.2 m and hold there while the planner's commands are ignored, resume
// (the planner flies again), a stale request refused, an emergency stop (motors off: the
// vehicle falls; latched, a planner command does not lift it), disarm, arm, take off, land.
TEST_F(VehicleLinkNodeTest, OperatorTakesOffHoldsResumesStopsAndLands) {
  params_.start = StartMode::kGround;
  make_node();
  const auto mode = [&] { return node_->stats().operator_mode; };
  run_ms(1000);
  ASSERT_LT(pose_log_.back().z_m, 0.2);

  msg::OperatorReply r = ask(msg::OperatorCommand::kTakeOff, 1.2);
  ASSERT_TRUE(r.accepted) << r.message;
  run_ms(6000);
  std::cout << "[measured] take-off to 1.2 m: z " << pose_log_.back().z_m << " m after 6 s\n";
  EXPECT_NEAR(pose_log_.back().z_m, 1.2, 0.1);
  EXPECT_EQ(mode(), OperatorMode::kHold);
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kHold));
  EXPECT_NE(status_log_.back().message.find("OPERATOR hold"), std::string::npos)
      << status_log_.back().message;

  // Held: the planner's commands do not fly, and their absence is no failsafe either.
  const double x0 = pose_log_.back().x_m;
  const msg::VelocityCommand fwd = command(0.5);
  run_ms(1000, &fwd);
  EXPECT_NEAR(pose_log_.back().x_m, x0, 0.05);
  EXPECT_GE(node_->stats().commands_overridden, 45U);
  EXPECT_EQ(node_->stats().commands_accepted, 0U);
  run_ms(4000);  // longer than land_after_s without commands: still holding
  EXPECT_EQ(mode(), OperatorMode::kHold);
  EXPECT_EQ(node_->stats().failsafe_events, 0U);

  r = ask(msg::OperatorCommand::kResume);
  ASSERT_TRUE(r.accepted) << r.message;
  run_ms(1000, &fwd);
  EXPECT_GT(pose_log_.back().x_m, x0 + 0.25);
  EXPECT_GT(node_->stats().commands_accepted, 40U);

  // A stale request (from before the link started) is refused and counted.
  r = ask(msg::OperatorCommand::kHold, 0.0, 10'000'000'000);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.message.find("stale"), std::string::npos) << r.message;
  EXPECT_EQ(node_->stats().operator_stale, 1U);
  EXPECT_EQ(mode(), OperatorMode::kAuto);

  r = ask(msg::OperatorCommand::kEmergencyStop);
  ASSERT_TRUE(r.accepted);
  EXPECT_EQ(r.mode, static_cast<std::uint8_t>(msg::VehicleMode::kError));
  const msg::VelocityCommand up = command(0.0, 0.0, 0.5);
  run_ms(3000, &up);  // falls; the planner cannot lift it
  EXPECT_LT(pose_log_.back().z_m, 0.2);
  EXPECT_FALSE(status_log_.back().armed);
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kError));
  EXPECT_FALSE(ask(msg::OperatorCommand::kResume).accepted);
  EXPECT_FALSE(ask(msg::OperatorCommand::kArm).accepted);  // disarm first
  EXPECT_TRUE(ask(msg::OperatorCommand::kDisarm).accepted);
  EXPECT_TRUE(ask(msg::OperatorCommand::kArm).accepted);
  EXPECT_EQ(mode(), OperatorMode::kArmed);
  run_ms(1000, &up);  // armed on the ground: still the operator's
  EXPECT_LT(pose_log_.back().z_m, 0.2);
  r = ask(msg::OperatorCommand::kTakeOff, 0.8);
  ASSERT_TRUE(r.accepted) << r.message;
  run_ms(5000);
  EXPECT_NEAR(pose_log_.back().z_m, 0.8, 0.1);
  EXPECT_TRUE(ask(msg::OperatorCommand::kLand).accepted);
  run_ms(6000);
  EXPECT_LT(pose_log_.back().z_m, 0.2);
  EXPECT_EQ(mode(), OperatorMode::kDisarmed);
  const NodeStats s = node_->stats();
  EXPECT_EQ(s.emergency_stops, 1U);
  EXPECT_EQ(s.backend_errors, 0U);
  std::cout << "[measured] operator requests accepted " << s.operator_accepted << ", refused "
            << s.operator_refused << " (stale " << s.operator_stale << "), planner commands "
            << "overridden " << s.commands_overridden << "\n";
}

// Tests the stale-command rule: a command stamped more than failsafe.max_command_age_s
// (0.5 s) before the latest pose (one delivered late, e.g. after a link cut) or after it is
// refused and counted (in the status's rejected count too) and does not fly; one stamped with
// a recent pose flies; an unstamped one is not checked.
TEST_F(VehicleLinkNodeTest, StaleAndFutureCommandsAreRefused) {
  make_node();
  run_ms(2000);  // pose stamps from 2 s: a stamp 1 s older is not 0 (unstamped, unchecked)
  ASSERT_FALSE(pose_log_.empty());
  const double y0 = pose_log_.back().y_m;
  const auto stamped = [&](double vy, std::int64_t offset_ns) {
    msg::VelocityCommand c = command(0.0, vy);
    c.header.stamp_ns = pose_log_.back().header.stamp_ns + offset_ns;
    return c;
  };
  for (int i = 0; i < 50; ++i) {  // 1 s of commands, each from a pose 1 s old
    commands_->publish(stamped(0.5, -1'000'000'000));
    run_ms(20);
  }
  EXPECT_NEAR(pose_log_.back().y_m, y0, 0.03) << "a stale command flew";
  EXPECT_EQ(node_->stats().commands_stale, 50U);
  EXPECT_EQ(node_->stats().commands_accepted, 0U);
  for (int i = 0; i < 10; ++i) {  // from the future (clock skew)
    commands_->publish(stamped(0.5, 2'000'000'000));
    run_ms(20);
  }
  EXPECT_EQ(node_->stats().commands_stale, 60U);
  EXPECT_NEAR(pose_log_.back().y_m, y0, 0.03);
  EXPECT_EQ(node_->stats().failsafe, FailsafeState::kWaiting);  // no command ever counted
  run_ms(200);                                                  // the next 10 Hz status
  ASSERT_FALSE(status_log_.empty());
  EXPECT_GE(status_log_.back().rejected_commands, 60U);
  EXPECT_NE(status_log_.back().message.find("stale commands 60"), std::string::npos)
      << status_log_.back().message;
  for (int i = 0; i < 50; ++i) {  // fresh: from the latest pose
    commands_->publish(stamped(0.5, 0));
    run_ms(20);
  }
  EXPECT_GT(pose_log_.back().y_m, y0 + 0.25);
  EXPECT_EQ(node_->stats().commands_stale, 60U);
  EXPECT_EQ(node_->stats().commands_accepted, 50U);
}

// Tests that NaN and out-of-limit commands are counted, reported in the status, and survived.
TEST_F(VehicleLinkNodeTest, CountsAndSurvivesBadCommands) {
  make_node();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  commands_->publish(command(nan));
  commands_->publish(command(0.0, 0.0, 50.0));
  commands_->publish(command(std::numeric_limits<double>::infinity()));
  run_ms(500);
  const NodeStats s = node_->stats();
  EXPECT_EQ(s.commands_received, 3U);
  EXPECT_EQ(s.commands_rejected, 3U);
  EXPECT_EQ(s.commands_accepted, 0U);
  EXPECT_EQ(s.backend_errors, 0U);
  ASSERT_FALSE(status_log_.empty());
  EXPECT_EQ(status_log_.back().rejected_commands, 3U);
  EXPECT_EQ(s.failsafe, FailsafeState::kWaiting);
  // Still alive and flying normally.
  const msg::VelocityCommand good = command(0.0, 0.4);
  const std::size_t before = pose_log_.size();
  run_ms(1000, &good);
  EXPECT_GT(pose_log_.size(), before + 90);
  EXPECT_GT(pose_log_.back().y_m, 0.2);
}

// Tests that the camera publishes finite clouds at its configured rate.
TEST_F(VehicleLinkNodeTest, PublishesCameraCloudsAtTheConfiguredRate) {
  params_.camera_rate_hz = 5.0;
  params_.camera.width_px = 80;
  params_.camera.height_px = 60;
  make_node();
  run_ms(1000);
  EXPECT_NEAR(static_cast<double>(cloud_log_.size()), 5.0, 1.0);
  ASSERT_FALSE(cloud_log_.empty());
  EXPECT_GT(cloud_log_.back().xyz_m.size(), 0U);
  EXPECT_EQ(node_->stats().clouds_published, cloud_log_.size());
}

// Tests that the real-time thread runs the simulation near wall speed while commands arrive
// from another thread, and stops cleanly.
TEST_F(VehicleLinkNodeTest, RealTimeThreadKeepsPaceAndStops) {
  params_.time_scale = 2.0;
  make_node();
  node_->start();
  const auto t0 = std::chrono::steady_clock::now();
  const msg::VelocityCommand fwd = command(0.2);
  while (node_->stats().sim_time_ns < 1'000'000'000 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    commands_->publish(fwd);  // delivered on this thread, concurrently with the vehicle thread
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  node_->stop();
  const NodeStats s = node_->stats();
  EXPECT_GT(s.commands_accepted, 20U);
  EXPECT_EQ(s.command_apply_samples, s.commands_accepted);
  EXPECT_EQ(s.failsafe, FailsafeState::kTracking);
  EXPECT_GE(s.sim_time_ns, 1'000'000'000);
  // Pacing: every nanosecond of wall time becomes time_scale ns of sim time, except the wall
  // time the thread declares lost to stalls (steps longer than 50 ms are cut). This holds on
  // a loaded machine too, where the factor itself depends on what the scheduler gave us.
  const double wall_ns = static_cast<double>(s.steady_elapsed_ns);
  const double sim_ns = s.real_time_factor * wall_ns;
  EXPECT_NEAR(sim_ns, 2.0 * (wall_ns - static_cast<double>(s.steady_dropped_ns)), 10e6)
      << "lagging steps " << s.lagging_steps << ", dropped " << s.steady_dropped_ns * 1e-6 << " ms";
  EXPECT_LT(s.real_time_factor, 2.0 + 0.01);  // never ahead of time_scale x wall
  EXPECT_LT(static_cast<double>(s.steady_dropped_ns), 0.5 * wall_ns)
      << "the vehicle thread lost more than half its wall time to stalls";
  std::cout << "[measured] real-time factor " << s.real_time_factor << " (time scale 2), "
            << s.lagging_steps << " lagging steps, " << s.steady_dropped_ns * 1e-6
            << " ms dropped of " << wall_ns * 1e-6 << " ms\n";
  EXPECT_GT(s.poses_published, 95U);
}

// Tests that a ground start idles on the floor and a climb command lifts off.
TEST_F(VehicleLinkNodeTest, GroundStartIdlesUntilACommandLiftsOff) {
  params_.start = StartMode::kGround;
  make_node();
  run_ms(1000);
  ASSERT_FALSE(status_log_.empty());
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kIdle));
  EXPECT_FALSE(status_log_.back().armed);
  EXPECT_LT(pose_log_.back().z_m, 0.2);
  const msg::VelocityCommand up = command(0.0, 0.0, 0.5);
  run_ms(2000, &up);
  EXPECT_TRUE(status_log_.back().armed);
  EXPECT_GT(pose_log_.back().z_m, 0.5);
}

// Tests that a takeoff start climbs to the takeoff altitude and reports armed.
TEST_F(VehicleLinkNodeTest, TakeoffStartClimbsAndHolds) {
  params_.start = StartMode::kTakeoff;
  make_node();
  run_ms(200);
  ASSERT_FALSE(status_log_.empty());
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kArmed));
  run_ms(5000);
  EXPECT_EQ(status_log_.back().mode, static_cast<std::uint8_t>(msg::VehicleMode::kHold));
  EXPECT_NEAR(pose_log_.back().z_m, 1.0, 0.15);
}

// Tests that stamps are backend time plus the given offset when stepped by hand.
TEST_F(VehicleLinkNodeTest, StampsAreBackendTimePlusTheOffset) {
  make_node();
  run_ms(100);
  ASSERT_FALSE(pose_log_.empty());
  EXPECT_EQ(pose_log_.front().header.stamp_ns % (10 * kMs), 0);  // 100 Hz slots from t = 0
  EXPECT_LE(pose_log_.back().header.stamp_ns, 100 * kMs);
  EXPECT_EQ(status_log_.back().header.stamp_ns % kStep, 0);
}

// Tests that in real time the camera renders and publishes on its own thread.
TEST_F(VehicleLinkNodeTest, RealTimeCameraRunsOnItsOwnThread) {
  params_.camera_rate_hz = 10.0;
  params_.camera.width_px = 80;
  params_.camera.height_px = 60;
  make_node();
  node_->start();
  const auto t0 = std::chrono::steady_clock::now();
  while (node_->stats().clouds_published < 3 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  node_->stop();  // joins both threads: the logs below are no longer written
  const NodeStats s = node_->stats();
  EXPECT_GE(s.clouds_published, 3U);
  EXPECT_EQ(cloud_log_.size(), s.clouds_published);
  EXPECT_EQ(s.backend_errors, 0U);
  ASSERT_FALSE(cloud_log_.empty());
  EXPECT_GT(cloud_log_.back().xyz_m.size(), 0U);
  EXPECT_GT(s.max_cloud_render_ms, 0.0);
}

// A backend that records calls and fails on request (the interface is narrow enough to fake).
class FakeBackend final : public VehicleBackend {
 public:
  struct Log {
    std::vector<BackendMode> modes;
    std::vector<Command> commands;
    bool fail_step = false;
  };
  explicit FakeBackend(Log* log) : log_(log) {}
  void set_mode(BackendMode m) override {
    log_->modes.push_back(m);
    mode_ = m;
  }
  void set_velocity_command(const Command& c) override { log_->commands.push_back(c); }
  void step(std::int64_t dt_ns) override {
    t_ns_ += dt_ns;
    if (log_->fail_step) throw std::runtime_error("link lost");
  }
  std::int64_t sim_time_ns() const override { return t_ns_; }
  std::vector<PoseSample> take_pose_samples() override { return {}; }
  BackendStatus status() const override {
    BackendStatus s;
    s.t_sim_ns = t_ns_;
    s.mode = mode_;
    s.armed = true;
    s.landed = false;
    return s;
  }
  CameraJob camera_job() override { return {}; }

 private:
  Log* log_;
  std::int64_t t_ns_ = 0;
  BackendMode mode_ = BackendMode::kHold;
};

// Tests that set points reach the backend once per change, and that a failing backend is
// counted and reported as an error in the heartbeat without stopping the node.
TEST_F(VehicleLinkNodeTest, DrivesTheBackendAndSurvivesItsFailures) {
  FakeBackend::Log log;
  auto sub = participant_->create_subscriber<msg::Heartbeat>(
      topics::kHeartbeat, topics::heartbeat_qos(),
      {[this](const msg::Heartbeat& m) { heartbeat_log_.push_back(m); }, true, {}});
  commands_ = participant_->create_publisher<msg::VelocityCommand>(topics::kVelocityCommand,
                                                                   topics::command_qos());
  node_ = std::make_unique<VehicleLinkNode>(params_, std::make_unique<FakeBackend>(&log),
                                            *participant_);
  const msg::VelocityCommand fwd = command(0.3);
  run_ms(1000, &fwd);
  run_ms(4000);
  EXPECT_EQ(log.modes, (std::vector<BackendMode>{BackendMode::kVelocity, BackendMode::kHold,
                                                 BackendMode::kLand}));
  EXPECT_GE(log.commands.size(), 400U);  // every step while tracking
  EXPECT_EQ(log.commands.front(), (Command{0.3, 0.0, 0.0, 0.0}));
  ASSERT_FALSE(heartbeat_log_.empty());
  EXPECT_EQ(heartbeat_log_.back().health, static_cast<std::uint8_t>(msg::Health::kWarn));

  log.fail_step = true;
  run_ms(2000);
  EXPECT_EQ(node_->stats().backend_errors, 1000U);  // one per 2 ms step
  EXPECT_EQ(heartbeat_log_.back().health, static_cast<std::uint8_t>(msg::Health::kError));
  log.fail_step = false;
  run_ms(2000);
  EXPECT_EQ(node_->stats().backend_errors, 1000U);
  EXPECT_EQ(heartbeat_log_.back().health, static_cast<std::uint8_t>(msg::Health::kWarn));
}

}  // namespace
}  // namespace dvpf::vehicle_link
