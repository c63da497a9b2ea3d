// Integration test of the dvpf_vehicle_link executable over real DDS on loopback: the node
// runs as a subprocess (Cyclone DDS) on a leased domain id of its own; this process subscribes to
// its pose and status and sends velocity commands, with Cyclone DDS and with Fast DDS
// (cross-vendor). Every wait is a condition with a timeout; the node's log is printed when a test
// fails.
#include <fcntl.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/testing/node_process.hpp"
#include "dvpf/testing/temp_dir.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf {
namespace {

using namespace std::chrono_literals;
using testing::Clock;
using testing::NodeProcess;
using testing::wait_until;

struct PoseLog {
  std::mutex mutex;
  std::vector<msg::PoseStamped> poses;
  std::vector<double> age_ms;  ///< receipt wall time - stamp (stamp = sample's simulated wall time)
  std::size_t size() {
    std::lock_guard lock(mutex);
    return poses.size();
  }
  msg::PoseStamped last() {
    std::lock_guard lock(mutex);
    return poses.empty() ? msg::PoseStamped{} : poses.back();
  }
  // Poses stamped in [from_ns, to_ns) (wall clock, ns since the epoch) that have arrived.
  std::size_t count_stamped_between(std::int64_t from_ns, std::int64_t to_ns) {
    std::lock_guard lock(mutex);
    return static_cast<std::size_t>(std::count_if(poses.begin(), poses.end(), [&](const auto& p) {
      return p.header.stamp_ns >= from_ns && p.header.stamp_ns < to_ns;
    }));
  }
};

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

struct CountLog {
  std::mutex mutex;
  std::size_t count = 0;
  std::size_t last_size = 0;
  std::uint64_t last_counter = 0;
  std::string last_name;
};

struct StatusLog {
  std::mutex mutex;
  msg::VehicleStatus last;
  std::size_t count = 0;
  msg::VehicleStatus get() {
    std::lock_guard lock(mutex);
    return last;
  }
};

class VehicleLinkIntegrationTest : public ::testing::TestWithParam<transport::Vendor> {
 protected:
  void SetUp() override {
    domain_ = lease_.id();
    dir_ = tmp_.path();
    const auto params = dir_ / "params.yaml";
    std::ofstream(params) << "mocap: {dropout_probability: 0.0}\n"
                             "failsafe: {hold_after_s: 0.5, land_after_s: 3.0}\n"
                             "limits: {max_speed_xy_mps: 2.0, max_speed_z_mps: 1.0}\n"
                             "heartbeat_hz: 2\nrates: {status_hz: 20, camera_hz: 2}\n"
                             "camera: {width_px: 160, height_px: 120}\n";
    node_ = std::make_unique<NodeProcess>(
        "vehicle_link",
        std::vector<std::string>{DVPF_VEHICLE_LINK_EXE, "--dds", "cyclonedds", "--domain-id",
                                 std::to_string(domain_), "--params", params.string()},
        dir_ / "node.log");

    participant_ = transport::make_participant(
        transport::ParticipantOptions{GetParam(), domain_, "vehicle_link_it"});
    pose_sub_ = participant_->create_subscriber<msg::PoseStamped>(
        topics::kPose, topics::pose_qos(),
        {[this](const msg::PoseStamped& m) {
           std::lock_guard lock(poses_.mutex);
           poses_.poses.push_back(m);
           poses_.age_ms.push_back(1e-6 * static_cast<double>(wall_ns() - m.header.stamp_ns));
         },
         true,
         {}});
    status_sub_ = participant_->create_subscriber<msg::VehicleStatus>(
        topics::kVehicleStatus, topics::status_qos(),
        {[this](const msg::VehicleStatus& m) {
           std::lock_guard lock(status_.mutex);
           status_.last = m;
           ++status_.count;
         },
         true,
         {}});
    cloud_sub_ =
        participant_->create_subscriber<msg::PointCloud>(topics::kCameraCloud, topics::cloud_qos(),
                                                         {[this](const msg::PointCloud& m) {
                                                            std::lock_guard lock(clouds_.mutex);
                                                            ++clouds_.count;
                                                            clouds_.last_size = m.xyz_m.size() / 3;
                                                          },
                                                          true,
                                                          {}});
    heartbeat_sub_ =
        participant_->create_subscriber<msg::Heartbeat>(topics::kHeartbeat, topics::heartbeat_qos(),
                                                        {[this](const msg::Heartbeat& m) {
                                                           std::lock_guard lock(heartbeats_.mutex);
                                                           ++heartbeats_.count;
                                                           heartbeats_.last_counter = m.counter;
                                                           heartbeats_.last_name = m.node_name;
                                                         },
                                                         true,
                                                         {}});
    cmd_pub_ = participant_->create_publisher<msg::VelocityCommand>(topics::kVelocityCommand,
                                                                    topics::command_qos());
  }

  void TearDown() override {
    sending_ = false;
    if (sender_.joinable()) sender_.join();
    const int status = node_->stop(10s);
    EXPECT_EQ(status, 0) << "the node did not exit cleanly on SIGINT";
    {
      std::istringstream lines(node_->log());
      for (std::string line; std::getline(lines, line);) {
        if (line.find("command arrival -> backend") != std::string::npos ||
            line.find("real-time factor") != std::string::npos) {
          std::cout << "[measured] node: " << line << "\n";
        }
      }
    }
    if (HasFailure()) std::cerr << "---- node log ----\n" << node_->log() << "------------\n";
    cmd_pub_.reset();
    pose_sub_.reset();
    status_sub_.reset();
    cloud_sub_.reset();
    heartbeat_sub_.reset();
    participant_.reset();
  }

  void start_sending(double vx, double vy) {
    sending_ = true;
    sender_ = std::thread([this, vx, vy] {
      auto next = Clock::now();
      while (sending_) {
        msg::VelocityCommand c;
        c.header.stamp_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                std::chrono::system_clock::now().time_since_epoch())
                                .count();
        c.vx_mps = vx;
        c.vy_mps = vy;
        cmd_pub_->publish(c);
        next += 20ms;  // 50 Hz
        std::this_thread::sleep_until(next);
      }
    });
  }
  Clock::time_point stop_sending() {
    sending_ = false;
    if (sender_.joinable()) sender_.join();
    return Clock::now();
  }

  void wait_for_node() {
    ASSERT_TRUE(pose_sub_->wait_for_publishers(1, 30s)) << "no pose publisher matched";
    ASSERT_TRUE(cmd_pub_->wait_for_subscribers(1, 30s)) << "no command subscriber matched";
    ASSERT_TRUE(wait_until([&] { return poses_.size() >= 10; }, 10s)) << "no poses arrive";
  }

  transport::DomainLease lease_;  // this test's own domain id on this host (first in, last out)
  int domain_ = 0;
  dvpf::testing::TempDir tmp_{"dvpf_vl_it"};  // kept when the test fails
  std::filesystem::path dir_;
  std::unique_ptr<NodeProcess> node_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Subscriber<msg::PoseStamped>> pose_sub_;
  std::unique_ptr<transport::Subscriber<msg::PointCloud>> cloud_sub_;
  std::unique_ptr<transport::Subscriber<msg::Heartbeat>> heartbeat_sub_;
  CountLog clouds_;
  CountLog heartbeats_;
  std::unique_ptr<transport::Subscriber<msg::VehicleStatus>> status_sub_;
  std::unique_ptr<transport::Publisher<msg::VelocityCommand>> cmd_pub_;
  PoseLog poses_;
  StatusLog status_;
  std::atomic<bool> sending_{false};
  std::thread sender_;
};

// Tests that poses arrive at 100 Hz, commands move the vehicle, the failsafe holds then
// lands when they stop, and a NaN command is counted and survived.
TEST_P(VehicleLinkIntegrationTest, PoseRateCommandsFailsafeAndBadCommands) {
  wait_for_node();

  // 1. Pose rate over a 2 s window of wall time: the poses the node stamped in it (a pose's
  // stamp is its sample's wall time, also after a stall of the node) that reached this
  // process. Counting by stamp rather than by arrival keeps the bursts in which a descheduled
  // node or test catches up on a loaded machine from moving poses across the window's edges;
  // a node that skips samples, or a transport that loses them, still fails the bounds.
  const std::int64_t w0_ns = wall_ns();
  const std::int64_t w1_ns = w0_ns + 2'000'000'000;
  const std::size_t in_window_at_end = [&] {
    // Stamps up to w1 are all published once a pose stamped after w1 + 100 ms arrived.
    EXPECT_TRUE(
        wait_until([&] { return poses_.last().header.stamp_ns > w1_ns + 100'000'000; }, 30s));
    return poses_.count_stamped_between(w0_ns, w1_ns);
  }();
  const double rate_hz = static_cast<double>(in_window_at_end) / 2.0;
  std::cout << "[measured] pose rate " << rate_hz << " Hz (" << transport::to_string(GetParam())
            << " subscriber)\n";
  // 100 Hz nominal (best effort: a lost sample is possible, not 10 % of them).
  EXPECT_GT(rate_hz, 90.0);
  EXPECT_LT(rate_hz, 110.0);

  // 2. Commands move the vehicle.
  const double x0 = poses_.last().x_m;
  start_sending(0.5, 0.0);
  EXPECT_TRUE(wait_until([&] { return poses_.last().x_m > x0 + 0.5; }, 5s))
      << "x stayed at " << poses_.last().x_m << " from " << x0;
  EXPECT_TRUE(wait_until(
      [&] { return status_.get().mode == static_cast<std::uint8_t>(msg::VehicleMode::kFlying); },
      2s));

  // 3. Stop: hold after 0.5 s, land after 3 s, landed.
  const auto t_stop = stop_sending();
  ASSERT_TRUE(wait_until(
      [&] {
        const auto s = status_.get();
        return s.failsafe_active && s.mode == static_cast<std::uint8_t>(msg::VehicleMode::kHold);
      },
      3s))
      << "no failsafe hold; last status: " << status_.get().message;
  const double hold_after_s = std::chrono::duration<double>(Clock::now() - t_stop).count();
  std::cout << "[measured] hold seen " << hold_after_s << " s after the last command\n";
  EXPECT_GT(hold_after_s, 0.4);
  EXPECT_LT(hold_after_s, 1.5);
  ASSERT_TRUE(wait_until(
      [&] { return status_.get().mode == static_cast<std::uint8_t>(msg::VehicleMode::kLanding); },
      5s));
  const double land_after_s = std::chrono::duration<double>(Clock::now() - t_stop).count();
  std::cout << "[measured] landing seen " << land_after_s << " s after the last command\n";
  EXPECT_GT(land_after_s, 2.9);
  EXPECT_LT(land_after_s, 4.0);
  EXPECT_TRUE(wait_until(
      [&] { return status_.get().mode == static_cast<std::uint8_t>(msg::VehicleMode::kLanded); },
      10s));
  EXPECT_LT(poses_.last().z_m, 0.2);

  // 4. A NaN command is counted and survived.
  const std::uint32_t rejected_before = status_.get().rejected_commands;
  msg::VelocityCommand bad;
  bad.vx_mps = std::numeric_limits<double>::quiet_NaN();
  cmd_pub_->publish(bad);
  EXPECT_TRUE(
      wait_until([&] { return status_.get().rejected_commands >= rejected_before + 1; }, 5s));
  const std::size_t n = poses_.size();
  EXPECT_TRUE(wait_until([&] { return poses_.size() >= n + 50; }, 5s)) << "poses stopped";
  EXPECT_TRUE(node_->alive());

  // 5. Heartbeats, camera clouds (about 230 kB each), pose age at receipt.
  {
    std::lock_guard lock(heartbeats_.mutex);
    EXPECT_GE(heartbeats_.count, 5U);
    EXPECT_EQ(heartbeats_.last_name, "vehicle_link");
    EXPECT_GE(heartbeats_.last_counter, heartbeats_.count);
  }
  {
    std::lock_guard lock(clouds_.mutex);
    std::cout << "[measured] " << clouds_.count << " camera clouds of " << clouds_.last_size
              << " points\n";
    EXPECT_GE(clouds_.count, 5U);
    EXPECT_GT(clouds_.last_size, 1000U);
  }
  {
    std::lock_guard lock(poses_.mutex);
    std::vector<double> age = poses_.age_ms;
    std::sort(age.begin(), age.end());
    ASSERT_FALSE(age.empty());
    const double median = age[age.size() / 2];
    const double p99 = age[std::min(age.size() - 1, age.size() * 99 / 100)];
    std::cout << "[measured] pose age at receipt (stamp to callback): median " << median
              << " ms, p99 " << p99 << " ms over " << age.size() << " poses\n";
    EXPECT_LT(median, 20.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Vendors, VehicleLinkIntegrationTest,
                         ::testing::Values(transport::Vendor::kCycloneDds,
                                           transport::Vendor::kFastDds),
                         [](const ::testing::TestParamInfo<transport::Vendor>& p) {
                           return std::string(transport::to_string(p.param));
                         });

}  // namespace
}  // namespace dvpf
