// Two hosts (network namespaces joined by a veth pair with multicast off): the drone runs the
// vehicle link (simulator) and the planner on board (the circle expert) under dvpf_launch
// with DDS configuration generated from a deployment file; the ground station watches the
// pose and the vehicle status with dvpf_topic, configured from the same file. Only unicast
// discovery can work across this link. Per vendor; each case leases its DDS domain id.
//
// The link-cut drill (issue 14, planner on board): the link is cut for 5 s in mid-flight.
// The ground sees the loss (a gap of about 5 s in the poses it receives) and the recovery;
// the flight is not disturbed (no failsafe event on the drone, the vehicle kept flying the
// circle: it moved during the cut).
//
// The drills of TwoHostDrillTest (issue 14, Cyclone DDS and mixed): 20 link cuts of seeded
// random length with the planner on the ground (failsafe reactions against what the cut
// lengths predict, policy fields published on the ground during each cut reaching the planner
// on board), and dvpf_operator on the ground commanding the vehicle link on the drone.
//
// Needs root for the namespaces; skips with the reason otherwise.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "../common/circle_policy.hpp"
#include "../common/netns.hpp"
#include "dvpf/core/path_metrics.hpp"
#include "dvpf/testing/node_process.hpp"
#include "dvpf/testing/temp_dir.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/factory.hpp"

namespace dvpf {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using testing::NetnsPair;
using testing::NodeProcess;
using testing::wait_until;

struct PoseRow {
  std::int64_t stamp_ns = 0;
  double x = 0.0, y = 0.0, z = 0.0;  ///< z: 0 unless the echo printed it
};

// Rows of `dvpf_topic echo --csv --field header.stamp_ns x_m y_m [z_m]` (header line skipped).
std::vector<PoseRow> pose_rows(const std::string& log) {
  std::vector<PoseRow> rows;
  static const std::regex kRow("^(-?[0-9]+),(-?[0-9.eE+-]+),(-?[0-9.eE+-]+)(?:,(-?[0-9.eE+-]+))?$");
  std::istringstream in(log);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, kRow)) {
      rows.push_back({std::stoll(m[1]), std::stod(m[2]), std::stod(m[3]),
                      m[4].matched ? std::stod(m[4]) : 0.0});
    }
  }
  return rows;
}

/// How often `what` occurs in `text`.
std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/// The drone's vendor and the ground's (mixed: both on the wire across the link).
struct VendorPair {
  transport::Vendor drone;
  transport::Vendor ground;
  const char* name;
};

class TwoHostTest : public ::testing::TestWithParam<VendorPair> {
 protected:
  void SetUp() override {
    vendor_ = transport::to_string(GetParam().drone);
    ground_vendor_ = transport::to_string(GetParam().ground);
    net_ = std::make_unique<NetnsPair>(std::string(GetParam().name).substr(0, 3));
    if (!net_->available()) {
      GTEST_SKIP() << "two-host tests need network namespaces: " << net_->why_not();
    }
    dir_ = tmp_.path();
    std::ofstream(dir_ / "deployment.yaml")
        << "name: two_host_test\nparticipants_per_host: 8\nhosts:\n"
        << "  - {name: drone, address: " << net_->a().address << ", role: drone}\n"
        << "  - {name: ground, address: " << net_->b().address << ", role: ground_station}\n";
    std::ofstream(dir_ / "vehicle_link.yaml")
        << "mocap: {dropout_probability: 0.0}\nheartbeat_hz: 5\nrates: {status_hz: 10}\n"
        << "initial_pose: {x_m: 0.8, y_m: 0.0, z_m: 1.0, yaw_rad: 0.0}\n";  // on the circle
    std::ofstream(dir_ / "planner.yaml")
        << "mode: expert\ninput: pose\nheartbeat_hz: 5.0\n"
        << "expert: {center_m: [0.0, 0.0, 1.0], radius_m: 0.8, speed_mps: 0.35, laps: 20,"
           " land_at_end: false}\n";
    std::ofstream(dir_ / "drone.yaml")
        << "name: drone_test\ndds: " << vendor_ << "\ndomain_id: " << lease_.id()
        << "\nstop_timeout_s: 10\nnodes:\n"
        << "  - {name: vehicle_link, executable: " << DVPF_VEHICLE_LINK_EXE
        << ", params: vehicle_link.yaml}\n"
        << "  - {name: planner, executable: " << DVPF_PLANNER_EXE << ", params: planner.yaml}\n";
    // The ground station's environment, from the same deployment file.
    ground_env_ = dds_env("ground");
    ASSERT_EQ(ground_env_.size(), 3U);
  }

  /// `dvpf_launch --print-dds-env` for the ground host (optionally with an identity of a
  /// keystore) as VAR=value strings; empty when it failed.
  std::vector<std::string> dds_env(const std::string& tag, const fs::path& keystore = {},
                                   const std::string& identity = {},
                                   const std::string& host = "ground") {
    std::vector<std::string> args{DVPF_LAUNCH_EXE,
                                  "--deployment",
                                  (dir_ / "deployment.yaml").string(),
                                  "--host",
                                  host,
                                  "--dds-config-dir",
                                  (dir_ / ("env_" + tag)).string(),
                                  "--print-dds-env"};
    if (!keystore.empty())
      args.insert(args.end(), {"--security", keystore.string(), "--identity", identity});
    NodeProcess cmd("dds_env", args, dir_ / ("env_" + tag + ".txt"));
    EXPECT_EQ(cmd.stop(30s, 0), 0) << cmd.log();
    static const std::regex kExport("^export ([A-Z_]+)='([^']*)'$");
    std::istringstream in(cmd.log());
    std::string line;
    std::smatch m;
    std::vector<std::string> env;
    while (std::getline(in, line)) {
      if (std::regex_match(line, m, kExport)) env.push_back(m[1].str() + "=" + m[2].str());
    }
    return env;
  }
  /// Runs dvpf_keystore to completion; true when it exited 0.
  bool keystore(const std::vector<std::string>& args) {
    std::vector<std::string> argv{
        (fs::path(DVPF_LAUNCH_EXE).parent_path() / "dvpf_keystore").string()};
    argv.insert(argv.end(), args.begin(), args.end());
    NodeProcess k("keystore", argv, dir_ / "keystore.log");
    const int rc = k.stop(60s, 0);
    if (rc != 0) std::cerr << k.log();
    return rc == 0;
  }
  void TearDown() override {
    for (auto it = procs_.rbegin(); it != procs_.rend(); ++it) {
      if ((*it)->alive()) (*it)->stop(15s);
    }
    if (HasFailure()) {
      for (auto& p : procs_) std::cerr << "---- " << p->name() << " ----\n" << p->log() << "\n";
    }
    procs_.clear();
    net_.reset();
    if (HasFailure()) tmp_.keep();  // the logs stay for the reader
  }

  /// dvpf_launch of `launch_file` (in the case's folder) on the drone host, with the
  /// deployment's DDS configuration (and the keystore's identities when given).
  NodeProcess& start_drone(const std::string& launch_file = "drone.yaml",
                           const fs::path& keystore = {}) {
    std::vector<std::string> args{DVPF_LAUNCH_EXE,    (dir_ / launch_file).string(),
                                  "--deployment",     (dir_ / "deployment.yaml").string(),
                                  "--host",           "drone",
                                  "--dds-config-dir", (dir_ / "drone").string()};
    if (!keystore.empty()) args.insert(args.end(), {"--security", keystore.string()});
    procs_.push_back(
        std::make_unique<NodeProcess>("drone", NetnsPair::in(net_->a(), args), dir_ / "drone.log"));
    return *procs_.back();
  }
  /// Runs `exe args...` in the ground namespace with the ground's DDS configuration and vendor
  /// until it exits (at most `timeout`): exit status (-1: did not exit) and output.
  std::pair<int, std::string> run_on_ground(const std::string& name, const std::string& exe,
                                            std::vector<std::string> args,
                                            testing::Clock::duration timeout = 60s) {
    NodeProcess& p = start_ground_tool(name, exe, std::move(args));
    const int status = p.stop(timeout, 0);  // signal 0: wait for the exit
    return {status, p.log()};
  }
  /// `exe args... --dds VENDOR --domain-id DOMAIN` started in host `h`'s namespace with the
  /// environment `env` (a host's DDS configuration), its output in NAME.log.
  NodeProcess& start_in(const NetnsPair::Host& h, const std::vector<std::string>& env,
                        const std::string& vendor, const std::string& domain,
                        const std::string& name, const std::string& exe,
                        std::vector<std::string> args) {
    std::vector<std::string> argv{"/usr/bin/env"};
    argv.insert(argv.end(), env.begin(), env.end());
    argv.push_back(exe);
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--dds", vendor, "--domain-id", domain});
    procs_.push_back(
        std::make_unique<NodeProcess>(name, NetnsPair::in(h, argv), dir_ / (name + ".log")));
    return *procs_.back();
  }
  /// `exe args...` started in the ground namespace (ground DDS configuration and vendor).
  NodeProcess& start_ground_tool(const std::string& name, const std::string& exe,
                                 std::vector<std::string> args) {
    return start_in(net_->b(), ground_env_, ground_vendor_, lease_.id_string(), name, exe,
                    std::move(args));
  }
  /// dvpf_topic on the ground host with the deployment's DDS configuration (or `env`).
  NodeProcess& start_ground_topic(const std::string& name, std::vector<std::string> args,
                                  const std::vector<std::string>* env = nullptr) {
    return start_in(net_->b(), env != nullptr ? *env : ground_env_, ground_vendor_,
                    domain_override_.empty() ? lease_.id_string() : domain_override_, name,
                    DVPF_TOPIC_EXE, std::move(args));
  }

  /// dvpf_launch of `launch_file` on the ground host (the deployment's DDS configuration).
  NodeProcess& start_ground_launch(const fs::path& launch_file) {
    std::vector<std::string> args{DVPF_LAUNCH_EXE,    launch_file.string(),
                                  "--deployment",     (dir_ / "deployment.yaml").string(),
                                  "--host",           "ground",
                                  "--dds-config-dir", (dir_ / "ground").string()};
    procs_.push_back(std::make_unique<NodeProcess>("ground_launch", NetnsPair::in(net_->b(), args),
                                                   dir_ / "ground_launch.log"));
    return *procs_.back();
  }
  /// `exe args...` started in the drone namespace (its DDS configuration from the deployment
  /// file, the drone's vendor), outside its launch file.
  NodeProcess& start_drone_tool(const std::string& name, const std::string& exe,
                                std::vector<std::string> args) {
    if (drone_env_.empty()) drone_env_ = dds_env("drone_tools", {}, {}, "drone");
    return start_in(net_->a(), drone_env_, vendor_, lease_.id_string(), name, exe, std::move(args));
  }
  /// dvpf_topic on the drone host.
  NodeProcess& start_drone_topic(const std::string& name, std::vector<std::string> args) {
    return start_drone_tool(name, DVPF_TOPIC_EXE, std::move(args));
  }

  std::vector<std::string> drone_env_;
  std::string vendor_;         ///< the drone's
  std::string ground_vendor_;  ///< the ground tools'
  transport::DomainLease lease_;
  std::unique_ptr<NetnsPair> net_;
  dvpf::testing::TempDir tmp_{"dvpf_two_host"};  // kept when the test fails
  fs::path dir_;
  std::vector<std::string> ground_env_;
  std::string domain_override_;  ///< a second lease's id (secure cases need an id <= 230)
  std::vector<std::unique_ptr<NodeProcess>> procs_;
};

// Tests that the ground station receives the drone's poses over unicast only, that a 5 s cut
// of the link shows on the ground as a gap of about 5 s and a recovery, and that the flight
// on board is not disturbed: the vehicle moved along the circle during the cut and the
// vehicle link never entered its failsafe.
TEST_P(TwoHostTest, GroundSeesTheDroneAndACutDoesNotDisturbTheFlight) {
  NodeProcess& drone = start_drone();
  // The ground station's monitor (launch/ground_station.yaml): heartbeats and status.
  NodeProcess& monitor = start_ground_topic("ground_monitor", {"monitor", "--table-period-s", "0"});
  NodeProcess& poses = start_ground_topic(
      "ground_pose", {"echo", "dvpf/vehicle/pose", "--type", "dvpf_msgs::PoseStamped", "--csv",
                      "--field", "header.stamp_ns", "x_m", "y_m"});
  // Discovery across the link, by unicast (multicast is off on the veth pair).
  ASSERT_TRUE(wait_until([&] { return pose_rows(poses.log()).size() > 300; }, 60s))
      << "no poses from the drone on the ground host";
  // Flying the circle (on it, moving) before the cut.
  ASSERT_TRUE(wait_until(
      [&] {
        const auto r = pose_rows(poses.log());
        if (r.size() < 400) return false;
        const PoseRow& a = r[r.size() - 100];
        const PoseRow& b = r.back();
        return std::abs(std::hypot(b.x, b.y) - 0.8) < 0.1 && std::hypot(b.x - a.x, b.y - a.y) > 0.2;
      },
      60s))
      << "the drone does not fly the circle";
  ASSERT_TRUE(drone.alive());

  // The drill: cut the link for 5 s.
  const auto before_cut = pose_rows(poses.log()).size();
  ASSERT_TRUE(net_->set_link(false));
  const auto cut_start = testing::Clock::now();
  ASSERT_TRUE(wait_until([&] { return testing::Clock::now() - cut_start >= 5s; }, 10s));
  const auto during_cut = pose_rows(poses.log()).size();
  ASSERT_TRUE(net_->set_link(true));
  // Recovery: poses flow again (DDS rediscovers or resumes on its own).
  ASSERT_TRUE(wait_until([&] { return pose_rows(poses.log()).size() > during_cut + 300; }, 60s))
      << "the ground did not receive poses again after the link came back";
  ASSERT_TRUE(drone.alive()) << "the drone's launcher died";
  // The monitor showed the loss and the recovery of the drone's nodes and of its status.
  for (const char* node : {"vehicle_link", "planner"}) {
    EXPECT_TRUE(wait_until(
        [&] {
          return monitor.log().find(std::string("node ") + node + " back after") !=
                 std::string::npos;
        },
        30s))
        << node << ": " << monitor.log();
    EXPECT_NE(monitor.log().find(std::string("node ") + node + " LOST"), std::string::npos)
        << monitor.log();
  }
  EXPECT_NE(monitor.log().find("vehicle status LOST"), std::string::npos) << monitor.log();
  EXPECT_NE(monitor.log().find("vehicle status back after"), std::string::npos) << monitor.log();
  EXPECT_EQ(monitor.stop(10s), 0) << "the monitor did not exit cleanly";
  EXPECT_NE(monitor.log().find("[monitor] summary"), std::string::npos) << monitor.log();

  // Unicast only: no IPv4 multicast packet left either host (the DDS configuration generated
  // from the deployment file disables it; the link would carry it).
  const long mcast_drone = NetnsPair::out_multicast_packets(drone.pid());
  const long mcast_ground = NetnsPair::out_multicast_packets(poses.pid());
  EXPECT_EQ(mcast_drone, 0) << "multicast packets sent on the drone";
  EXPECT_EQ(mcast_ground, 0) << "multicast packets sent on the ground";

  // The status after the cut, from the ground: not in failsafe.
  NodeProcess& status = start_ground_topic(
      "ground_status", {"echo", "dvpf/vehicle/status", "--type", "dvpf_msgs::VehicleStatus",
                        "--count", "3", "--field", "failsafe_active", "rejected_commands"});
  ASSERT_TRUE(wait_until([&] { return !status.alive(); }, 30s)) << "no vehicle status";
  EXPECT_EQ(status.stop(1s), 0) << status.log();
  EXPECT_EQ(status.log().find("failsafe_active: true"), std::string::npos) << status.log();

  EXPECT_EQ(poses.stop(10s), 0) << "dvpf_topic echo did not exit cleanly";
  EXPECT_EQ(drone.stop(30s), 0) << "the drone's launcher did not stop cleanly";

  // The gap the ground saw: the largest jump between consecutive received pose stamps.
  const std::vector<PoseRow> rows = pose_rows(poses.log());
  std::size_t gap_at = 0;
  std::int64_t gap_ns = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].stamp_ns - rows[i - 1].stamp_ns > gap_ns) {
      gap_ns = rows[i].stamp_ns - rows[i - 1].stamp_ns;
      gap_at = i;
    }
  }
  // Did the vehicle fly on during the cut? On the circle (centre (0, 0), 0.8 m, 0.35 m/s) the
  // angle advances at 0.4375 rad/s; compare the advance across the gap with that (either
  // direction). A vehicle that stopped advances 0, which is at least 1 rad off for any gap
  // in [4, 12] s.
  constexpr double kOmega = 0.35 / 0.8;
  auto wrap = [](double a) { return std::remainder(a, 2.0 * std::numbers::pi); };
  const double advance = wrap(std::atan2(rows[gap_at].y, rows[gap_at].x) -
                              std::atan2(rows[gap_at - 1].y, rows[gap_at - 1].x));
  const double expected = kOmega * static_cast<double>(gap_ns) * 1e-9;
  const double phase_error =
      std::min(std::abs(wrap(advance - expected)), std::abs(wrap(advance + expected)));
  const double r_after = std::hypot(rows[gap_at].x, rows[gap_at].y);
  std::smatch m;
  const std::string drone_log = drone.log();
  std::uint64_t failsafe_events = 99;
  if (std::regex_search(drone_log, m, std::regex("failsafe events ([0-9]+)"))) {
    failsafe_events = std::stoull(m[1]);
  }
  std::cout << "[measured] " << GetParam().name << " two hosts: " << rows.size()
            << " poses on the ground (" << before_cut << " before the cut, "
            << during_cut - before_cut << " while it began), largest gap "
            << static_cast<double>(gap_ns) * 1e-9 << " s, angle advanced " << advance
            << " rad across it (flying on: " << expected << " mod 2 pi; phase error " << phase_error
            << " rad, radius " << r_after << " m); failsafe events on the drone " << failsafe_events
            << "; IPv4 multicast packets sent: drone " << mcast_drone << ", ground " << mcast_ground
            << "\n";
  // The loss shows: a gap of at least 4 s (5 s cut, minus what was in flight), recovered
  // within 7 s of the link's return; poses after it. The vehicle flew on along the circle.
  EXPECT_GT(gap_ns, 4'000'000'000LL);
  EXPECT_LT(gap_ns, 12'000'000'000LL);
  EXPECT_LT(gap_at + 100, rows.size()) << "no recovery after the gap";
  EXPECT_NEAR(r_after, 0.8, 0.25) << "not on the circle after the cut";
  EXPECT_LT(phase_error, 0.5) << "the vehicle did not fly on along the circle during the cut";
  EXPECT_EQ(failsafe_events, 0U) << "the cut of the ground link disturbed the flight";
}

struct StatusRow {
  std::int64_t stamp_ns = 0;
  int mode = 0;
};

// Rows of `dvpf_topic echo --csv --field header.stamp_ns mode` of the vehicle status.
std::vector<StatusRow> status_rows(const std::string& log) {
  std::vector<StatusRow> rows;
  static const std::regex kRow("^(-?[0-9]+),([0-9]+)$");
  std::istringstream in(log);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, kRow)) rows.push_back({std::stoll(m[1]), std::stoi(m[2])});
  }
  return rows;
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Tests the planner-on-the-ground drill (launch/drone_planner_on_ground.yaml's trade-off):
// every command crosses the link, so a 5 s cut makes the vehicle link hold within 0.5 s and
// land 3 s after the last command (its watchdog), seen in the status on the drone; commands
// that arrive late (stamped before the cut) are refused by their stamp
// (failsafe.max_command_age_s) and never fly; the flight stack survives and the ground's
// commands are received again after the link returns, but after the failsafe landing only the
// ground's operator re-launches the vehicle (take-off and resume across the link).
TEST_P(TwoHostTest, PlannerOnTheGroundCutHoldsThenLandsAndStaleCommandsAreRefused) {
  std::ofstream(dir_ / "drone_link_only.yaml")
      << "name: drone_link_only\ndds: " << vendor_ << "\ndomain_id: " << lease_.id()
      << "\nstop_timeout_s: 10\nnodes:\n"
      << "  - {name: vehicle_link, executable: " << DVPF_VEHICLE_LINK_EXE
      << ", params: vehicle_link.yaml}\n";
  std::ofstream(dir_ / "ground_planner.yaml")
      << "name: ground_planner\ndds: " << ground_vendor_ << "\ndomain_id: " << lease_.id()
      << "\nstop_timeout_s: 10\nnodes:\n"
      << "  - {name: planner, executable: " << DVPF_PLANNER_EXE << ", params: planner.yaml}\n";
  NodeProcess& drone = start_drone("drone_link_only.yaml");
  NodeProcess& ground = start_ground_launch(dir_ / "ground_planner.yaml");
  NodeProcess& status = start_drone_topic(
      "drone_status", {"echo", "dvpf/vehicle/status", "--type", "dvpf_msgs::VehicleStatus", "--csv",
                       "--field", "header.stamp_ns", "mode"});
  constexpr int kFlying = 2, kHold = 3, kLanding = 4, kLanded = 5;
  // The ground's planner flies the vehicle (its commands cross the link).
  ASSERT_TRUE(wait_until(
      [&] {
        const auto r = status_rows(status.log());
        return r.size() > 20 && r.back().mode == kFlying;
      },
      60s))
      << "the ground's planner does not fly the drone";
  ASSERT_TRUE(wait_until([&] { return status_rows(status.log()).size() > 50; }, 30s));
  const auto flying = status_rows(status.log());
  ASSERT_EQ(flying.back().mode, kFlying);

  ASSERT_TRUE(net_->set_link(false));
  const std::int64_t cut_ns = wall_ns();
  const auto cut_start = testing::Clock::now();
  ASSERT_TRUE(wait_until([&] { return testing::Clock::now() - cut_start >= 5s; }, 10s));
  ASSERT_TRUE(net_->set_link(true));
  // After the link returns the ground's fresh commands reach the vehicle again, but a failsafe
  // landing waits for the operator (failsafe.relaunch: operator): it stays on the floor for 3 s
  // of them; then the ground's operator takes off and resumes across the link, and the
  // ground's planner flies it again.
  std::int64_t touchdown_ns = -1;
  ASSERT_TRUE(wait_until(
      [&] {
        for (const StatusRow& r : status_rows(status.log())) {
          if (r.stamp_ns > cut_ns && r.mode == kLanded) {
            touchdown_ns = r.stamp_ns;
            return true;
          }
        }
        return false;
      },
      30s))
      << "no touchdown after the cut";
  ASSERT_TRUE(wait_until(
      [&] {
        const auto r = status_rows(status.log());
        return !r.empty() && r.back().stamp_ns > touchdown_ns + 3'000'000'000 &&
               wall_ns() > cut_ns + 8'000'000'000;  // the link has been back for >= 3 s
      },
      30s));
  for (const StatusRow& r : status_rows(status.log())) {
    if (r.stamp_ns >= touchdown_ns) {
      ASSERT_EQ(r.mode, kLanded) << "the vehicle re-launched without the operator";
    }
  }
  const auto ground_operator = [&](const std::string& command, int attempt) {
    const auto [rc, log] =
        run_on_ground("operator_" + command + std::to_string(attempt), DVPF_OPERATOR_EXE,
                      {"--command", command, "--height-m", "1.0", "--timeout-s", "10"}, 30s);
    if (rc != 0) std::cerr << log;
    return rc;
  };
  ASSERT_EQ(ground_operator("takeoff", 0), 0) << "the ground operator's take-off was refused";
  // The take-off climbs to 1 m (at 0.5 m/s) and holds; resume is accepted from the hold.
  int resume_rc = -1;
  for (int attempt = 1; attempt <= 20 && resume_rc != 0; ++attempt) {
    resume_rc = ground_operator("resume", attempt);
    if (resume_rc != 0) {
      const auto t = testing::Clock::now();
      ASSERT_TRUE(wait_until([&] { return testing::Clock::now() - t >= 500ms; }, 2s));
    }
  }
  ASSERT_EQ(resume_rc, 0) << "the ground operator's resume was never accepted";
  ASSERT_TRUE(wait_until(
      [&] {
        const auto r = status_rows(status.log());
        return !r.empty() && r.back().mode == kFlying && r.back().stamp_ns > touchdown_ns;
      },
      30s))
      << "the ground's planner did not fly the vehicle after the operator's resume";
  ASSERT_TRUE(drone.alive());
  ASSERT_TRUE(ground.alive());
  EXPECT_EQ(status.stop(10s), 0);
  EXPECT_EQ(ground.stop(30s), 0);
  EXPECT_EQ(drone.stop(30s), 0);

  // The status after the cut, on the drone: first hold, then landing, from the last command.
  const auto rows = status_rows(status.log());
  std::int64_t hold_ns = -1, landing_ns = -1, landed_ns = -1;
  for (const StatusRow& r : rows) {
    if (r.stamp_ns < cut_ns) continue;
    if (r.mode == kHold && hold_ns < 0) hold_ns = r.stamp_ns;
    if (r.mode == kLanding && landing_ns < 0) landing_ns = r.stamp_ns;
    if (r.mode == kLanded && landed_ns < 0) landed_ns = r.stamp_ns;
  }
  std::smatch m;
  const std::string log = drone.log();
  std::uint64_t stale = 99, failsafe_events = 0;
  if (std::regex_search(log, m, std::regex("([0-9]+) stale /"))) stale = std::stoull(m[1]);
  if (std::regex_search(log, m, std::regex("failsafe events ([0-9]+)"))) {
    failsafe_events = std::stoull(m[1]);
  }
  std::cout << "[measured] " << GetParam().name << " planner on the ground, 5 s cut: hold "
            << 1e-9 * static_cast<double>(hold_ns - cut_ns) << " s after the cut, landing "
            << 1e-9 * static_cast<double>(landing_ns - cut_ns) << " s, landed "
            << (landed_ns < 0 ? -1.0 : 1e-9 * static_cast<double>(landed_ns - cut_ns))
            << " s; failsafe events " << failsafe_events << ", stale commands refused " << stale
            << "\n";
  ASSERT_GT(hold_ns, 0) << "no hold after the cut";
  ASSERT_GT(landing_ns, 0) << "no landing after the cut";
  // The last command came up to one control period (and the link's latency) before the cut;
  // the status is published on every failsafe change.
  EXPECT_LT(hold_ns - cut_ns, 700'000'000);
  EXPECT_GT(landing_ns - hold_ns, 2'300'000'000);
  EXPECT_LT(landing_ns - cut_ns, 3'700'000'000);
  EXPECT_GE(failsafe_events, 1U);
  EXPECT_NE(stale, 99U) << "the vehicle link's exit line has no stale count";
}

// Tests DDS Security across the two hosts (single vendor: secure Cyclone <-> Fast DDS interop
// is unreliable with these versions, DDS_NOTES): with the drone's nodes on their identities,
// a ground tool with an identity of the same CA receives the poses; one without credentials,
// one with a certificate of a rogue CA and one whose permissions file was tampered with
// receive none; a tool whose permissions forbid dvpf/vehicle/cmd_vel cannot publish it.
TEST_P(TwoHostTest, SecurityAdmitsTheDeploymentsIdentitiesOnly) {
  if (GetParam().drone != GetParam().ground) {
    GTEST_SKIP() << "secure deployments are single-vendor (secure Cyclone <-> Fast DDS interop "
                    "is unreliable with these versions, ../shared/notes/DDS_NOTES.md)";
  }
  // Secure deployments use domain ids 0..230 (dvpf_keystore; Cyclone's limit in governance).
  std::vector<std::unique_ptr<transport::DomainLease>> extra;
  int domain = lease_.id();
  while (domain > 230) {
    extra.push_back(std::make_unique<transport::DomainLease>());
    domain = extra.back()->id();
  }
  if (domain != lease_.id()) {
    std::ofstream(dir_ / "drone.yaml")
        << "name: drone_test\ndds: " << vendor_ << "\ndomain_id: " << domain
        << "\nstop_timeout_s: 10\nnodes:\n"
        << "  - {name: vehicle_link, executable: " << DVPF_VEHICLE_LINK_EXE
        << ", params: vehicle_link.yaml}\n"
        << "  - {name: planner, executable: " << DVPF_PLANNER_EXE << ", params: planner.yaml}\n";
    domain_override_ = std::to_string(domain);
  }
  const fs::path keys = dir_ / "keys", rogue = dir_ / "rogue", tampered = dir_ / "tampered";
  ASSERT_TRUE(keystore({"init", keys.string()}));
  ASSERT_TRUE(keystore({"identity", keys.string(), "vehicle_link"}));
  ASSERT_TRUE(keystore({"identity", keys.string(), "planner", "command"}));
  ASSERT_TRUE(keystore({"identity", keys.string(), "ground_tool"}));
  ASSERT_TRUE(keystore({"init", rogue.string()}));
  ASSERT_TRUE(keystore({"identity", rogue.string(), "ground_tool"}));
  fs::copy(keys, tampered, fs::copy_options::recursive);
  {  // grant the tool cmd_vel by editing its signed permissions (the signature breaks)
    const fs::path p = tampered / "ground_tool" / "permissions.p7s";
    std::ifstream in(p);
    std::stringstream text;
    text << in.rdbuf();
    std::string t = std::regex_replace(text.str(), std::regex("<topic>dvpf/heartbeat</topic>"),
                                       "<topic>dvpf/vehicle/cmd_vel</topic>");
    ASSERT_NE(t, text.str());
    std::ofstream(p) << t;
  }
  EXPECT_FALSE(keystore({"check", tampered.string(), "ground_tool"}));
  EXPECT_TRUE(keystore({"check", keys.string(), "ground_tool"}));
  // Asked for security without the files: refused, nothing started.
  {
    NodeProcess refused("refused",
                        {DVPF_LAUNCH_EXE, (dir_ / "drone.yaml").string(), "--deployment",
                         (dir_ / "deployment.yaml").string(), "--host", "drone", "--security",
                         rogue.string(), "--dds-config-dir", (dir_ / "refused").string()},
                        dir_ / "refused.log");
    EXPECT_EQ(refused.stop(30s, 0), 2) << refused.log();
    EXPECT_NE(refused.log().find("identity 'vehicle_link'"), std::string::npos) << refused.log();
  }

  NodeProcess& drone = start_drone("drone.yaml", keys);
  const auto secure_env = dds_env("secure", keys, "ground_tool");
  const auto rogue_env = dds_env("rogue", rogue, "ground_tool");
  const auto tampered_env = dds_env("tampered", tampered, "ground_tool");
  ASSERT_EQ(secure_env.size(), 3U);
  const std::vector<std::string> echo{
      "echo",  "dvpf/vehicle/pose", "--type",          "dvpf_msgs::PoseStamped",
      "--csv", "--field",           "header.stamp_ns", "x_m",
      "y_m"};
  NodeProcess& secure = start_ground_topic("secure_pose", echo, &secure_env);
  NodeProcess& plain = start_ground_topic("plain_pose", echo);
  NodeProcess& rogue_tool = start_ground_topic("rogue_pose", echo, &rogue_env);
  NodeProcess& tampered_tool = start_ground_topic("tampered_pose", echo, &tampered_env);
  ASSERT_TRUE(wait_until([&] { return pose_rows(secure.log()).size() > 300; }, 90s))
      << "the secure ground tool received no poses";
  // The others had as long as the secure tool needed, plus a 10 s observation window.
  const auto window = testing::Clock::now();
  wait_until([&] { return testing::Clock::now() - window > 10s; }, 15s);
  EXPECT_EQ(pose_rows(plain.log()).size(), 0U) << "a participant without credentials got poses";
  EXPECT_EQ(pose_rows(rogue_tool.log()).size(), 0U) << "a rogue-CA participant got poses";
  EXPECT_EQ(pose_rows(tampered_tool.log()).size(), 0U) << "tampered permissions got poses";
  // Only the planner may command: the ground tool's cmd_vel writer is refused.
  NodeProcess& pub = start_ground_topic("secure_pub",
                                        {"pub", "dvpf/vehicle/cmd_vel", "{vx_mps: 0.1}", "--type",
                                         "dvpf_msgs::VelocityCommand", "--wait-s", "1"},
                                        &secure_env);
  ASSERT_TRUE(wait_until([&] { return !pub.alive(); }, 60s));
  EXPECT_NE(pub.stop(1s), 0) << pub.log();
  std::cout << "[measured] " << vendor_ << " secure two hosts: " << pose_rows(secure.log()).size()
            << " poses to the identity of the deployment's CA, " << pose_rows(plain.log()).size()
            << " without credentials, " << pose_rows(rogue_tool.log()).size() << " rogue CA, "
            << pose_rows(tampered_tool.log()).size()
            << " tampered permissions; cmd_vel from a tool without the command role: "
            << pub.log().substr(pub.log().size() > 200 ? pub.log().size() - 200 : 0) << "\n";
  EXPECT_TRUE(drone.alive());
  EXPECT_EQ(drone.stop(30s), 0);
}

#if defined(DVPF_LEARNER_SERVICE_EXE) && defined(DVPF_LEARNER_CLIENT_EXE) && \
    defined(DVPF_BAG_EXE) && defined(DVPF_BELIEF_TRACKER_EXE)
std::vector<core::State4> states_of(const std::vector<PoseRow>& rows, std::size_t from,
                                    std::size_t to) {
  std::vector<core::State4> s;
  for (std::size_t i = from; i < std::min(to, rows.size()); ++i) {
    s.emplace_back(rows[i].x, rows[i].y, rows[i].z, 0.0);
  }
  return s;
}

// Tests the deployment's learning loop across the two hosts (issue 14): the drone flies a
// demonstration (the circle expert on board) while the ground station records what crosses the
// link (dvpf_bag: poses and commands); a learner client on the drone asks the ground's learner
// service to learn the transition model and the reward from that bag, and the link is cut for
// 5 s while the reward job is in flight (the reply arrives after the link is back); the drone,
// started again with the planner in dvpf mode and the belief tracker, takes the new model and
// field (latched) and flies the demonstrated lap again from its beliefs. Then the ground goes
// off the air and the drone loses power (SIGKILL to every process in its namespace); it
// restarts with the ground unreachable: the planner flies the field it kept on disk (its field
// cache), and when the ground is back the tracker receives the learned model again (latched).
TEST_P(TwoHostTest, GroundLearnsFromTheRecordedFlightAndTheDroneFliesItAlsoAfterAPowerLoss) {
  const fs::path bag = dir_ / "ground_bag";
  const fs::path cache = dir_ / "drone_disk" / "field.cache";
  // The vehicle starts at the circle's centre (the expert flies out and one lap, as in the
  // one-host closed loop) and holds, without landing, while the ground learns.
  std::ofstream(dir_ / "vehicle_link_fly.yaml")
      << "mocap: {dropout_probability: 0.0}\nheartbeat_hz: 5\nrates: {status_hz: 10}\n"
      << "initial_pose: {x_m: 0.0, y_m: 0.0, z_m: 1.0, yaw_rad: 0.0}\n"
      << "failsafe: {hold_after_s: 0.5, land_after_s: 600.0}\n";
  std::ofstream(dir_ / "expert.yaml")
      << "node_name: expert\nmode: expert\ninput: pose\nheartbeat_hz: 5.0\n"
      << "expert: {center_m: [0.0, 0.0, 1.0], radius_m: 0.8, speed_mps: 1.0, laps: 1,"
         " land_at_end: false}\n";
  std::ofstream(dir_ / "fly_planner.yaml")
      << "mode: dvpf\ninput: belief\nheartbeat_hz: 5.0\nfield_cache: \"" << cache.string()
      << "\"\n";
  std::ofstream(dir_ / "drone_fly.yaml")
      << "name: drone_fly\ndds: " << vendor_ << "\ndomain_id: " << lease_.id()
      << "\nstop_timeout_s: 10\nnodes:\n"
      << "  - {name: vehicle_link, executable: " << DVPF_VEHICLE_LINK_EXE
      << ", params: vehicle_link_fly.yaml}\n"
      << "  - {name: belief_tracker, executable: " << DVPF_BELIEF_TRACKER_EXE << "}\n"
      << "  - {name: planner, executable: " << DVPF_PLANNER_EXE << ", params: fly_planner.yaml}\n";
  std::ofstream(dir_ / "learner.yaml")
      << "output_dir: \"" << (dir_ / "learner").string() << "\"\npersist_dir: \""
      << (dir_ / "learner_persist").string() << "\"\nreward: {epochs: 10}\nevaluate: {seeds: 1}\n";
  std::ofstream(dir_ / "ground.yaml")
      << "name: ground_test\ndds: " << ground_vendor_ << "\ndomain_id: " << lease_.id()
      << "\nstop_timeout_s: 10\nnodes:\n"
      << "  - {name: learner_service, executable: " << DVPF_LEARNER_SERVICE_EXE
      << ", params: learner.yaml}\n";
  // 1. The drone up (the planner waits for a field), the expert's demonstration on board,
  // recorded on the ground from what crosses the link.
  NodeProcess& ground = start_ground_launch(dir_ / "ground.yaml");
  NodeProcess& recorder = start_ground_tool(
      "recorder", DVPF_BAG_EXE,
      {"record", "--output", bag.string(), "dvpf/vehicle/pose", "dvpf/vehicle/cmd_vel"});
  NodeProcess& poses = start_ground_topic(
      "ground_pose", {"echo", "dvpf/vehicle/pose", "--type", "dvpf_msgs::PoseStamped", "--csv",
                      "--field", "header.stamp_ns", "x_m", "y_m", "z_m"});
  NodeProcess* drone = &start_drone("drone_fly.yaml");
  ASSERT_TRUE(wait_until([&] { return pose_rows(poses.log()).size() > 50; }, 60s))
      << "no poses from the drone on the ground host";
  NodeProcess& expert =
      start_drone_tool("expert", DVPF_PLANNER_EXE, {"--params", (dir_ / "expert.yaml").string()});
  // Out to the circle and a whole lap on it (the angle swept at radius > 0.5 m), then a
  // second for the recorder to take the last of it.
  auto lap_angle = [](const std::vector<PoseRow>& r) {
    double swept = 0.0;
    for (std::size_t i = 1; i < r.size(); ++i) {
      if (std::hypot(r[i].x, r[i].y) < 0.5 || std::hypot(r[i - 1].x, r[i - 1].y) < 0.5) continue;
      swept += std::remainder(std::atan2(r[i].y, r[i].x) - std::atan2(r[i - 1].y, r[i - 1].x),
                              2.0 * std::numbers::pi);
    }
    return std::abs(swept);
  };
  ASSERT_TRUE(
      wait_until([&] { return lap_angle(pose_rows(poses.log())) > 2.0 * std::numbers::pi; }, 90s))
      << "the expert did not fly its lap";
  const std::size_t demo_end = pose_rows(poses.log()).size() + 100;
  ASSERT_TRUE(wait_until([&] { return pose_rows(poses.log()).size() > demo_end; }, 30s));
  EXPECT_EQ(expert.stop(30s), 0) << "the expert did not stop cleanly";
  EXPECT_EQ(recorder.stop(30s), 0) << recorder.log();
  std::vector<PoseRow> demo_rows = pose_rows(poses.log());
  // The demonstration: from the expert's first motion (the vehicle hovered at the centre).
  std::size_t demo_from = 0;
  while (demo_from + 1 < demo_rows.size() &&
         std::hypot(demo_rows[demo_from].x, demo_rows[demo_from].y) < 0.05) {
    ++demo_from;
  }
  const std::vector<core::State4> demo_path = states_of(demo_rows, demo_from, demo_rows.size());

  // 2. The drone asks the ground to learn from the ground's bag; a 5 s cut while the reward
  // job runs.
  NodeProcess& transition = start_drone_tool("learn_transition", DVPF_LEARNER_CLIENT_EXE,
                                             {"--kind", "transition", "--demos", bag.string(),
                                              "--timeout", "240", "--server-timeout", "60"});
  ASSERT_EQ(transition.stop(300s, 0), 0) << transition.log();
  NodeProcess& reward = start_drone_tool(
      "learn_reward", DVPF_LEARNER_CLIENT_EXE,
      {"--kind", "reward", "--demos", bag.string(), "--timeout", "400", "--server-timeout", "60"});
  // The cut begins once the service works on the request (its progress reached the drone).
  ASSERT_TRUE(wait_until(
      [&] {
        static const std::regex kProgress("progress [0-9]+%");
        return !reward.alive() || std::regex_search(reward.log(), kProgress);
      },
      60s))
      << reward.log();
  const bool finished_before_cut = !reward.alive();
  ASSERT_TRUE(net_->set_link(false));
  const auto cut_start = testing::Clock::now();
  ASSERT_TRUE(wait_until([&] { return testing::Clock::now() - cut_start >= 5s; }, 10s));
  const bool replied_in_cut = !reward.alive();
  ASSERT_TRUE(net_->set_link(true));
  const auto link_back = testing::Clock::now();
  const int reward_rc = reward.stop(400s, 0);
  const double reply_after_s =
      std::chrono::duration<double>(testing::Clock::now() - link_back).count();
  ASSERT_EQ(reward_rc, 0) << reward.log();
  EXPECT_FALSE(finished_before_cut) << "the reward job ended before the cut: nothing in flight";
  EXPECT_FALSE(replied_in_cut) << "a reply reached the drone across a cut link";

  // 3. The latched model and field reach the drone, which flies them from where it holds.
  const std::size_t fly_from = pose_rows(poses.log()).size();
  ASSERT_TRUE(wait_until(
      [&] { return drone->log().find("policy field version") != std::string::npos; }, 60s))
      << "the drone's planner got no policy field";
  ASSERT_TRUE(wait_until(
      [&] { return drone->log().find("transition model version") != std::string::npos; }, 60s))
      << "the drone's belief tracker got no transition model";
  const std::string fly_log = drone->log();
  EXPECT_NE(fly_log.find(bag.filename().string()), std::string::npos)
      << "the field's provenance does not name the ground's bag";
  // 12 s of the learned flight on the vehicle's clock.
  std::int64_t flight_start_ns = 0;
  ASSERT_TRUE(wait_until(
      [&] {
        const auto r = pose_rows(poses.log());
        if (r.size() <= fly_from) return false;
        if (flight_start_ns == 0) flight_start_ns = r[fly_from].stamp_ns;
        return r.back().stamp_ns - flight_start_ns >= 12'000'000'000LL;
      },
      90s))
      << "the vehicle's clock did not advance 12 s";
  const std::vector<PoseRow> fly_rows = pose_rows(poses.log());
  std::size_t fly_to = fly_from;
  while (fly_to < fly_rows.size() &&
         fly_rows[fly_to].stamp_ns - flight_start_ns <= 12'000'000'000LL) {
    ++fly_to;
  }
  const std::vector<core::State4> flown = states_of(fly_rows, fly_from, fly_to);
  const double progress = core::path_progress(flown, demo_path);
  const double demo_m = core::path_arc_length(demo_path);
  double travelled_m = 0.0;
  for (std::size_t i = 1; i < flown.size(); ++i) {
    travelled_m += std::hypot(flown[i].x() - flown[i - 1].x(), flown[i].y() - flown[i - 1].y(),
                              flown[i].z() - flown[i - 1].z());
  }
  const double lap_m = 2.0 * std::numbers::pi * 0.8;

  // 4. The ground station goes off the air (its end of the link down: the drone's radio keeps
  // its address, without carrier) and the drone loses power; it restarts with the ground
  // unreachable.
  ASSERT_TRUE(net_->set_peer_link(false));
  int killed = 0;
  ASSERT_TRUE(wait_until(
      [&] {
        const int n = NetnsPair::kill_all(net_->a());
        killed += n;
        return n == 0 && !drone->alive();  // until every process of the namespace is gone
      },
      10s));
  ASSERT_FALSE(drone->alive());
  drone = &start_drone("drone_fly.yaml");
  NodeProcess& onboard = start_drone_topic(
      "drone_pose", {"echo", "dvpf/vehicle/pose", "--type", "dvpf_msgs::PoseStamped", "--csv",
                     "--field", "header.stamp_ns", "x_m", "y_m", "z_m"});
  ASSERT_TRUE(wait_until(
      [&] { return drone->log().find("from the field cache") != std::string::npos; }, 60s))
      << "the restarted planner did not load its field cache";
  // It flies the cached field on the nominal model (the learned one is on the ground): moving
  // along the circle, 0.5 m within 10 s of the vehicle's clock.
  double cached_moved_m = 0.0;
  ASSERT_TRUE(wait_until(
      [&] {
        const auto r = pose_rows(onboard.log());
        if (r.size() < 50) return false;
        double d = 0.0;
        for (std::size_t i = 1; i < r.size(); ++i) {
          d += std::hypot(r[i].x - r[i - 1].x, r[i].y - r[i - 1].y);
        }
        cached_moved_m = d;
        return d > 0.5 || r.back().stamp_ns - r.front().stamp_ns > 10'000'000'000LL;
      },
      60s));
  EXPECT_GT(cached_moved_m, 0.5) << "the restarted drone did not fly its cached field";
  const std::size_t models_before = count_of(drone->log(), "transition model version");
  ASSERT_TRUE(net_->set_peer_link(true));
  ASSERT_TRUE(wait_until(
      [&] { return count_of(drone->log(), "transition model version") > models_before; }, 60s))
      << "the learned model did not reach the restarted drone after the link returned";

  std::cout << "[measured] " << GetParam().name << " learning across the link: demonstration "
            << demo_rows.size() << " poses on the ground (" << demo_m << " m); reward reply "
            << reply_after_s << " s after the 5 s cut ended; learned flight (12 s): travelled "
            << travelled_m << " m, progress " << 100.0 * progress << " % of the demonstration ("
            << progress * demo_m << " m of the " << lap_m << " m lap); after the power loss ("
            << killed << " processes killed): moved " << cached_moved_m
            << " m on the cached field, the model back after the link returned\n";
  // The field learned on the ground drives the vehicle: it travels at least 0.3 m in the 12 s
  // (holding, it moves a few millimetres: mocap noise is off). What the field flies is the
  // learned policy's quality, which is not robust yet (issue 11) and not this test's subject
  // (dvpf_closed_loop_test asks 80 % of the lap on one host, from the demonstration CSV); it is
  // printed. Over 15 runs of this test the field learned from the same kind of flight flew
  // 6.5-6.6 m of the 7.1 m demonstration (91 %) in 4, 5.4 m (77 %) in 1, 4.5 m (63 %) in 1,
  // stalled after 2.06-2.47 m (29-35 %) in 7 and after 0.62 m (9 %; travelled 0.98 m) in 2,
  // on every vendor.
  EXPECT_GT(travelled_m, 0.3);
  EXPECT_EQ(drone->stop(30s), 0) << "the drone's launcher did not stop cleanly";
  EXPECT_EQ(ground.stop(30s), 0) << "the ground's launcher did not stop cleanly";
}
#endif

INSTANTIATE_TEST_SUITE_P(Vendors, TwoHostTest,
                         ::testing::Values(VendorPair{transport::Vendor::kCycloneDds,
                                                      transport::Vendor::kCycloneDds, "cyclonedds"},
                                           VendorPair{transport::Vendor::kFastDds,
                                                      transport::Vendor::kFastDds, "fastdds"},
                                           VendorPair{transport::Vendor::kCycloneDds,
                                                      transport::Vendor::kFastDds, "mixed"}),
                         [](const auto& tp) { return std::string(tp.param.name); });

// ---- Link-fault and operator drills across the two hosts (issue 14) ----

/// A row of `dvpf_topic echo dvpf/vehicle/status --csv --field header.stamp_ns mode
/// failsafe_active last_command_age_s`.
struct DrillStatus {
  std::int64_t stamp_ns = 0;
  int mode = 0;
  bool failsafe = false;
  double age_s = 0.0;
};
bool parse_status_row(const std::string& line, DrillStatus* row) {
  static const std::regex kRow("^(-?[0-9]+),([0-9]+),(true|false),(-?[0-9.eE+-]+)$");
  std::smatch m;
  if (!std::regex_match(line, m, kRow)) return false;
  *row = {std::stoll(m[1]), std::stoi(m[2]), m[3] == "true", std::stod(m[4])};
  return true;
}

/// N of a "[NODE] ... policy field version N in use" line of a launcher's log (0: another
/// line).
std::uint64_t field_version_in_use(const std::string& line, const std::string& node) {
  if (line.rfind("[" + node + "] ", 0) != 0) return 0;
  static const std::regex kLine("policy field version ([0-9]+) in use");
  std::smatch m;
  return std::regex_search(line, m, kLine) ? std::stoull(m[1]) : 0;
}

/// Follows a growing log file: poll() hands each complete line written since the last poll to
/// `on_line` (a drill polls its logs every few milliseconds; re-reading them whole would
/// cost the loaded machine more and more).
class LogFollower {
 public:
  explicit LogFollower(std::filesystem::path path) : path_(std::move(path)) {}
  template <class F>
  void poll(F&& on_line) {
    std::ifstream in(path_, std::ios::binary);
    if (!in) return;
    in.seekg(static_cast<std::streamoff>(offset_));
    std::stringstream read;
    read << in.rdbuf();
    const std::string chunk = read.str();
    offset_ += chunk.size();
    partial_ += chunk;
    std::size_t start = 0;
    for (auto nl = partial_.find('\n'); nl != std::string::npos; nl = partial_.find('\n', start)) {
      on_line(partial_.substr(start, nl - start));
      start = nl + 1;
    }
    partial_.erase(0, start);
  }

 private:
  std::filesystem::path path_;
  std::size_t offset_ = 0;
  std::string partial_;
};

/// The drills run on Cyclone DDS on both hosts and mixed (drone Cyclone, ground Fast DDS):
/// the whole-Fast-DDS two-host case is covered by TwoHostTest (CI time, see the cmake file).
class TwoHostDrillTest : public TwoHostTest {
 protected:
  std::pair<int, std::string> op(const std::string& command, std::vector<std::string> extra = {}) {
    std::vector<std::string> args{"--command", command, "--operator", "drill"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_on_ground("op_" + std::to_string(++op_runs_) + "_" + command, DVPF_OPERATOR_EXE,
                         args);
  }
  int op_runs_ = 0;
};

/// Steady seconds since `t`.
double seconds_since(testing::Clock::time_point t) {
  return std::chrono::duration<double>(testing::Clock::now() - t).count();
}

#ifdef DVPF_LEARNER_SERVICE_EXE
// Tests 20 cuts of the link in a row, of seeded random length (0.1-4 s, weighted towards short
// ones: 0.1 + 3.9 u^2 for u uniform in [0, 1)) and gaps (0.5-1.5 s), with the
// planner on the ground (every command crosses the link) and the learner service on the ground
// asked for a new policy field with every cut (dvpf_learner_client --kind plan on the ground:
// at the start of the cuts of 1.5 s or more, published while the link is down; after the
// shorter ones) for a planner on board (in dvpf mode without beliefs: it takes
// fields and flies nothing; the ground's expert flies). Asserts: every process
// alive at the end and exiting 0 on SIGINT; each cut's failsafe reaction as its length predicts
// (rule below); every hold and landing logged by the vehicle link and counted in its failsafe
// events; the on-board planner's field version reaching the last one published after every cut
// (0 lost policy updates).
//
// The rule: no command crosses a cut link, so the vehicle link's watchdog sees at least the
// cut's length without commands: L, measured between the two `ip link` calls (a lower bound) and
// taken on the vehicle's clock, which the watchdog counts (see below). It sees at most L plus the
// last command's age when the cut began (one control period, 20 ms, and the latency) plus the time
// the first fresh command needs after the link is back (a pose to the ground, the planner's
// answer, the command back): D. So a cut with L >= hold_after_s (0.5 s) must hold, one with
// L >= land_after_s (3 s) must land; one with L + D below the threshold must not; in between
// either outcome passes ("edge"). D is 0.15 s for the hold (the first fresh command came
// 0.00-0.13 s after the link's return in the runs here) and 1 s for the landing: a field crossing
// the link just after a long cut (the request made in the cut) can hold up the ground planner's
// commands for about a second on this loaded 2-core machine (seen: a 2.45 s cut landed, the
// first commands after it built from poses 1 s old and refused as stale). After a failsafe
// landing the vehicle flies again either on the next command (the re-launch rule `command`) or
// after the operator's take-off and resume (rule `operator`): the drill does what the vehicle
// needs and says which.
TEST_P(TwoHostDrillTest, TwentyRandomLinkCutsPlannerOnTheGround) {
  constexpr int kCuts = 20;
  constexpr double kHoldS = 0.5, kLandS = 3.0, kHoldEdgeS = 0.15, kLandEdgeS = 1.0;
  constexpr double kAskInCutS = 1.5;  // cuts at least this long: the field is asked for in them
  constexpr int kFlying = 2, kHold = 3, kLanding = 4, kLanded = 5;
  testing::write_circle_policy(dir_ / "ground_persist");
  std::ofstream(dir_ / "onboard_planner.yaml")
      << "node_name: onboard_planner\nmode: dvpf\ninput: belief\nheartbeat_hz: 5.0\n";
  std::ofstream(dir_ / "learner.yaml")
      << "heartbeat_hz: 5.0\noutput_dir: \"" << (dir_ / "learner").string() << "\"\npersist_dir: \""
      << (dir_ / "ground_persist").string() << "\"\n";
  std::ofstream(dir_ / "drone_drill.yaml")
      << "name: drone_drill\ndds: " << vendor_ << "\ndomain_id: " << lease_.id()
      << "\nstop_timeout_s: 10\nnodes:\n"
      << "  - {name: vehicle_link, executable: " << DVPF_VEHICLE_LINK_EXE
      << ", params: vehicle_link.yaml}\n"
      << "  - {name: onboard_planner, executable: " << DVPF_PLANNER_EXE
      << ", params: onboard_planner.yaml}\n";
  std::ofstream(dir_ / "ground_drill.yaml")
      << "name: ground_drill\ndds: " << ground_vendor_ << "\ndomain_id: " << lease_.id()
      << "\nstop_timeout_s: 10\nnodes:\n"
      << "  - {name: planner, executable: " << DVPF_PLANNER_EXE << ", params: planner.yaml}\n"
      << "  - {name: learner_service, executable: " << DVPF_LEARNER_SERVICE_EXE
      << ", params: learner.yaml}\n";
  NodeProcess& drone = start_drone("drone_drill.yaml");
  NodeProcess& ground = start_ground_launch(dir_ / "ground_drill.yaml");
  NodeProcess& status = start_drone_topic(
      "drone_status",
      {"echo", "dvpf/vehicle/status", "--type", "dvpf_msgs::VehicleStatus", "--csv", "--field",
       "header.stamp_ns", "mode", "failsafe_active", "last_command_age_s"});
  // Every pose sample's stamp, on the drone: the vehicle's own clock (below).
  NodeProcess& pose_stamps = start_drone_topic(
      "drone_pose", {"echo", "dvpf/vehicle/pose", "--type", "dvpf_msgs::PoseStamped", "--csv",
                     "--field", "header.stamp_ns"});
  // What the drill watches, read as the logs grow: the vehicle status and the pose stamps on
  // the drone, and the field version in use on board (with the time it last changed).
  LogFollower status_log(status.log_path()), drone_log(drone.log_path()),
      pose_log(pose_stamps.log_path());
  std::vector<DrillStatus> rows;
  std::vector<std::int64_t> pose_ns;
  std::uint64_t onboard_version = 0;
  auto field_changed = testing::Clock::now();
  const auto poll = [&] {
    status_log.poll([&](const std::string& line) {
      DrillStatus r;
      if (parse_status_row(line, &r)) rows.push_back(r);
    });
    pose_log.poll([&](const std::string& line) {
      if (!line.empty() && line.find_first_not_of("-0123456789") == std::string::npos) {
        pose_ns.push_back(std::stoll(line));
      }
    });
    drone_log.poll([&](const std::string& line) {
      const std::uint64_t v = field_version_in_use(line, "onboard_planner");
      if (v > onboard_version) {
        onboard_version = v;
        field_changed = testing::Clock::now();
      }
    });
  };
  // Flying on fresh commands from the ground, after `after_ns` (wall clock, the stamps' clock).
  const auto flying_fresh = [&](std::int64_t after_ns) {
    poll();
    return !rows.empty() && rows.back().stamp_ns > after_ns && rows.back().mode == kFlying &&
           rows.back().age_s < 0.2;
  };
  ASSERT_TRUE(wait_until([&] { return flying_fresh(0); }, 90s))
      << "the ground's planner does not fly the drone";
  // The learner's persisted field crossed the link at start.
  ASSERT_TRUE(wait_until(
      [&] {
        poll();
        return onboard_version >= 1;
      },
      60s))
      << "the on-board planner got no policy field from the ground";

  struct Cut {
    double drawn_s = 0.0, length_s = 0.0;
    double vehicle_s = 0.0;  ///< the cut's length in the vehicle's (simulated) time
    const char* expect_hold = "";
    const char* expect_land = "";
    bool hold = false, landing = false, operator_relaunch = false;
    bool field_in_cut = false;  ///< the request was answered (the field published) in the cut
    double recovery_s = -1.0;
    std::uint64_t published = 0, received = 0;
    double field_s = -1.0;
    std::size_t rows_from = 0, rows_to = 0;  ///< the cut's status rows: its start to recovery
  };
  std::vector<Cut> cuts;
  // Seeded: the same cuts every run. Seed 2 draws 4 cuts that must not hold, 8 that must hold
  // only and 3 that must land, one of 0.349 s at the hold threshold's edge and 4 of 2.45-2.62 s
  // at the landing threshold's.
  constexpr std::uint64_t kSeed = 2;
  std::mt19937_64 rng(kSeed);
  const auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  for (int k = 0; k < kCuts; ++k) {
    SCOPED_TRACE("cut " + std::to_string(k + 1));
    Cut c;
    const double u = uniform();
    c.drawn_s = 0.1 + 3.9 * u * u;
    const double gap_s = 0.5 + 1.0 * uniform();
    ASSERT_TRUE(wait_until([&] { return flying_fresh(0); }, 30s)) << "not flying before the cut";
    poll();
    const std::size_t rows_mark = rows.size();

    ASSERT_TRUE(net_->set_link(false));
    const auto down = testing::Clock::now();
    const std::int64_t down_ns = wall_ns();
    // A new field asked of the learner on the ground: at the start of a long cut (published
    // while the link is down, delivered when it is back), after a short one (a request takes
    // 0.3-1 s; its field then crosses the link while the commands fly again).
    const auto ask_for_field = [&] {
      return &start_ground_tool("plan_" + std::to_string(k + 1), DVPF_LEARNER_CLIENT_EXE,
                                {"--kind", "plan", "--server-timeout", "30", "--timeout", "60"});
    };
    NodeProcess* plan = c.drawn_s >= kAskInCutS ? ask_for_field() : nullptr;
    ASSERT_TRUE(wait_until([&] { return seconds_since(down) >= c.drawn_s; }, 30s));
    c.field_in_cut = plan != nullptr && !plan->alive();
    c.length_s = seconds_since(down);
    ASSERT_TRUE(net_->set_link(true));
    const auto up = testing::Clock::now();
    const std::int64_t up_ns = wall_ns();

    // Recovery: flying on fresh commands again; after a landing the operator may have to take
    // off and resume (the vehicle sat landed for 1.5 s with the link back).
    const auto sat_landed = [&] {
      poll();
      std::int64_t since_ns = -1;
      for (std::size_t i = rows_mark; i < rows.size(); ++i) {
        if (rows[i].stamp_ns <= up_ns) continue;
        if (rows[i].mode != kLanded) {
          since_ns = -1;
        } else if (since_ns < 0) {
          since_ns = rows[i].stamp_ns;
        }
      }
      return since_ns > 0 && rows.back().stamp_ns - since_ns > 1'500'000'000;
    };
    ASSERT_TRUE(wait_until([&] { return flying_fresh(up_ns) || sat_landed(); }, 30s))
        << "neither flying nor landed after the cut";
    if (!flying_fresh(up_ns)) {
      c.operator_relaunch = true;
      auto [rc, out] = op("takeoff", {"--height-m", "1.0"});
      ASSERT_EQ(rc, 0) << out;
      ASSERT_TRUE(wait_until(
          [&] {
            poll();
            return rows.back().mode == kHold && !rows.back().failsafe;  // the operator's hold
          },
          30s))
          << "the take-off did not reach its height";
      std::tie(rc, out) = op("resume");
      ASSERT_EQ(rc, 0) << out;
      ASSERT_TRUE(wait_until([&] { return flying_fresh(up_ns); }, 30s))
          << "not flying after the operator's resume";
    }
    poll();
    c.rows_from = rows_mark;
    c.rows_to = rows.size();
    for (std::size_t i = rows_mark; i < rows.size(); ++i) {
      if (rows[i].failsafe && rows[i].mode == kHold) c.hold = true;
      if (rows[i].failsafe && rows[i].mode == kLanding) c.landing = true;
      if (c.recovery_s < 0.0 && rows[i].stamp_ns > up_ns && rows[i].mode == kFlying &&
          rows[i].age_s < 0.2) {
        c.recovery_s = 1e-9 * static_cast<double>(rows[i].stamp_ns - up_ns);
      }
    }
    // The request completes; its field reaches the drone.
    if (plan == nullptr) plan = ask_for_field();
    ASSERT_TRUE(wait_until([&] { return !plan->alive(); }, 60s)) << "the learner request hung";
    EXPECT_EQ(plan->stop(1s), 0) << plan->log();
    std::smatch m;
    const std::string plan_log = plan->log();
    if (std::regex_search(plan_log, m, std::regex("field_version: ([0-9]+)"))) {
      c.published = std::stoull(m[1]);
    }
    EXPECT_GT(c.published, 0U) << plan_log;
    wait_until(
        [&] {
          poll();
          return onboard_version >= c.published;
        },
        60s);
    c.received = onboard_version;
    c.field_s = std::chrono::duration<double>(field_changed - up).count();
    EXPECT_EQ(c.received, c.published) << "a policy update was lost across the cut";

    // The cut on the vehicle's clock: the watchdog counts simulated time, and a vehicle link
    // that cannot keep up (a loaded machine) drops the wall time beyond 50 ms a step (its
    // "lagging steps"): its pose samples (100 Hz of simulated time, stamped with the system
    // time) then come further apart. Simulated time in the cut = (samples - 1) * 10 ms.
    {
      std::size_t n = 0;
      std::int64_t first = 0, last = 0;
      for (const std::int64_t t : pose_ns) {
        if (t < down_ns || t > up_ns) continue;
        if (n++ == 0) first = t;
        last = t;
      }
      const double lost_s = n < 2 ? 0.0
                                  : std::max(0.0, 1e-9 * static_cast<double>(last - first) -
                                                      0.01 * static_cast<double>(n - 1));
      c.vehicle_s = c.length_s - lost_s;
    }
    const auto predict = [&](double threshold, double edge) {
      return c.vehicle_s >= threshold ? "yes" : c.vehicle_s < threshold - edge ? "no" : "edge";
    };
    c.expect_hold = predict(kHoldS, kHoldEdgeS);
    c.expect_land = predict(kLandS, kLandEdgeS);
    if (std::string(c.expect_hold) != "edge") {
      EXPECT_EQ(c.hold, std::string(c.expect_hold) == "yes") << "cut of " << c.length_s << " s";
    }
    if (std::string(c.expect_land) != "edge") {
      EXPECT_EQ(c.landing, std::string(c.expect_land) == "yes") << "cut of " << c.length_s << " s";
    }
    cuts.push_back(c);
    const auto gap = testing::Clock::now();  // the drill's seeded pause between cuts
    wait_until([&] { return seconds_since(gap) >= gap_s; }, 10s);
  }

  for (auto& p : procs_)
    EXPECT_TRUE(p->alive() || p->name().rfind("plan_", 0) == 0 || p->name().rfind("op_", 0) == 0)
        << p->name() << " is not running at the end of the drill";
  EXPECT_EQ(status.stop(10s), 0);
  EXPECT_EQ(ground.stop(30s), 0) << "the ground's launcher did not stop cleanly";
  EXPECT_EQ(drone.stop(30s), 0) << "the drone's launcher did not stop cleanly";

  std::size_t holds = 0, landings = 0, relaunches = 0, edges = 0;
  std::cout << "[measured] " << GetParam().name << " 20-cut drill (seed " << kSeed
            << ", planner on the ground, "
            << "hold_after_s " << kHoldS << ", land_after_s " << kLandS << ", edges " << kHoldEdgeS
            << " / " << kLandEdgeS << " s):\n"
            << "[measured]  cut | drawn s | cut s (vehicle s) | hold exp/obs | landing exp/obs |"
               " recovery s |"
               " relaunch | field published (in the cut?) / received, s after up\n";
  for (std::size_t i = 0; i < cuts.size(); ++i) {
    const Cut& c = cuts[i];
    holds += c.hold ? 1 : 0;
    landings += c.landing ? 1 : 0;
    relaunches += c.operator_relaunch ? 1 : 0;
    edges += std::string(c.expect_hold) == "edge" || std::string(c.expect_land) == "edge" ? 1 : 0;
    std::ostringstream row;
    row.setf(std::ios::fixed);
    row.precision(2);
    row << "[measured] " << std::setw(4) << i + 1 << " | " << std::setw(7) << c.drawn_s << " | "
        << std::setw(5) << c.length_s << " (" << c.vehicle_s << ") | " << std::setw(4)
        << c.expect_hold << "/" << (c.hold ? "yes" : "no") << " | " << std::setw(4) << c.expect_land
        << "/" << (c.landing ? "yes" : "no") << " | " << std::setw(6) << c.recovery_s << " | "
        << (c.operator_relaunch ? "operator" : "-") << " | " << c.published
        << (c.field_in_cut ? " (in)" : " (after)") << " / " << c.received << ", " << c.field_s
        << "\n";
    std::cout << row.str();
  }
  // Every failsafe in the status stream: in the cuts' windows (above), and outside them (between
  // a recovery and the next cut: a field crossing the link after a short cut can hold up the
  // ground planner's commands on this loaded machine, see the rule).
  poll();
  const auto entries = [&](std::size_t from, std::size_t to, int mode) {
    std::size_t n = 0;
    for (std::size_t i = std::max<std::size_t>(from, 1); i < to && i < rows.size(); ++i) {
      const bool in = rows[i].failsafe && rows[i].mode == mode;
      const bool before = rows[i - 1].failsafe && rows[i - 1].mode == mode;
      n += in && !before ? 1 : 0;
    }
    return n;
  };
  std::size_t in_cuts_holds = 0, outside_holds = 0, outside_landings = 0;
  for (std::size_t i = 0; i < cuts.size(); ++i) {
    in_cuts_holds += entries(cuts[i].rows_from, cuts[i].rows_to, kHold);
    const std::size_t next = i + 1 < cuts.size() ? cuts[i + 1].rows_from : rows.size();
    outside_holds += entries(cuts[i].rows_to, next, kHold);
    outside_landings += entries(cuts[i].rows_to, next, kLanding);
  }
  outside_holds += cuts.empty() ? 0 : entries(0, cuts.front().rows_from, kHold);
  const std::string log = drone.log();
  const std::size_t hold_lines = count_of(log, "] failsafe: hold (");
  const std::size_t landing_lines = count_of(log, "] failsafe: landing (");
  std::uint64_t failsafe_events = 0;
  std::smatch m;
  if (std::regex_search(log, m, std::regex("failsafe events ([0-9]+)"))) {
    failsafe_events = std::stoull(m[1]);
  }
  const std::size_t clean_exits =
      count_of(log, "' exited with status 0") + count_of(ground.log(), "' exited with status 0");
  const std::size_t signalled =
      count_of(log, "was killed by signal") + count_of(ground.log(), "was killed by signal");
  std::cout << "[measured] " << GetParam().name << " 20-cut drill: holds " << holds << ", landings "
            << landings << " (operator re-launches " << relaunches << "), edge cuts " << edges
            << "; the vehicle link logged " << hold_lines << " holds and " << landing_lines
            << " landings and counted " << failsafe_events
            << " failsafe events; nodes exiting 0 on SIGINT " << clean_exits
            << " of 4, killed by a signal " << signalled << "; failsafes outside the cuts: holds "
            << outside_holds << ", landings " << outside_landings << "\n";
  EXPECT_EQ(in_cuts_holds, holds) << "a cut held twice";
  EXPECT_EQ(hold_lines, holds + outside_holds) << "a hold was not logged (or logged twice)";
  EXPECT_EQ(landing_lines, landings + outside_landings)
      << "a landing was not logged (or logged twice)";
  EXPECT_EQ(failsafe_events, holds + outside_holds)
      << "each hold is one failsafe event (a landing follows one)";
  EXPECT_EQ(clean_exits, 4U) << log << ground.log();
  EXPECT_EQ(signalled, 0U);
  // The seeded draw covers every outcome with decisive cuts (a property of the seed).
  std::size_t no_hold = 0, hold_only = 0, land = 0;
  for (const Cut& c : cuts) {
    no_hold += std::string(c.expect_hold) == "no" ? 1 : 0;
    hold_only += std::string(c.expect_hold) == "yes" && std::string(c.expect_land) == "no" ? 1 : 0;
    land += std::string(c.expect_land) == "yes" ? 1 : 0;
  }
  EXPECT_GE(no_hold, 2U);
  EXPECT_GE(hold_only, 5U);
  EXPECT_GE(land, 2U);
}
#endif

// Tests operator commands across the two hosts: dvpf_operator on the ground commands the
// vehicle link on the drone (take-off, hold, resume, land, a refusal, an emergency stop and
// its latch, a disarm that clears it), each answer and exit status asserted (0 accepted,
// 1 refused, 3 no answer: with the link cut, the operator learns that nobody answered).
TEST_P(TwoHostDrillTest, OperatorCommandsTheDroneFromTheGround) {
  std::ofstream(dir_ / "vehicle_link_ground.yaml")
      << "start: ground\ninitial_pose: {x_m: 0.0, y_m: 0.0, z_m: 0.0}\n"
         "mocap: {dropout_probability: 0.0}\nheartbeat_hz: 5\nrates: {status_hz: 10}\n";
  std::ofstream(dir_ / "drone_link.yaml")
      << "name: drone_link\ndds: " << vendor_ << "\ndomain_id: " << lease_.id()
      << "\nstop_timeout_s: 10\nnodes:\n"
      << "  - {name: vehicle_link, executable: " << DVPF_VEHICLE_LINK_EXE
      << ", params: vehicle_link_ground.yaml}\n";
  NodeProcess& drone = start_drone("drone_link.yaml");
  // The ground watches the height (rows: stamp, x, z).
  NodeProcess& poses = start_ground_topic(
      "ground_pose", {"echo", "dvpf/vehicle/pose", "--type", "dvpf_msgs::PoseStamped", "--csv",
                      "--field", "header.stamp_ns", "x_m", "z_m"});
  const auto z = [&] {
    const auto r = pose_rows(poses.log());
    return r.empty() ? -1.0 : r.back().y;  // the second field is z here
  };
  ASSERT_TRUE(wait_until([&] { return pose_rows(poses.log()).size() > 50; }, 60s))
      << "no poses from the drone on the ground";
  ASSERT_LT(z(), 0.1);

  struct Step {
    std::string command;
    int status;
    double seconds;
    std::size_t resent;  ///< requests the tool sent again (the first arrived late: stale)
  };
  std::vector<Step> steps;
  const auto run = [&](const std::string& command, std::vector<std::string> extra = {}) {
    const auto t0 = testing::Clock::now();
    auto r = op(command, std::move(extra));
    steps.push_back(
        {command, r.first, seconds_since(t0), count_of(r.second, "; sending it again")});
    return r;
  };
  auto [rc, out] = run("takeoff", {"--height-m", "1.0"});
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("accepted: takeoff: taking off to 1 m"), std::string::npos) << out;
  ASSERT_TRUE(wait_until([&] { return z() > 0.9; }, 30s)) << "z " << z();
  std::tie(rc, out) = run("hold");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("accepted: hold: holding the position"), std::string::npos) << out;
  std::tie(rc, out) = run("resume");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("accepted: resume"), std::string::npos) << out;
  std::tie(rc, out) = run("land");
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("accepted: land: landing where it is"), std::string::npos) << out;
  ASSERT_TRUE(wait_until([&] { return z() < 0.05; }, 30s)) << "z " << z();
  // Landed by the operator: disarmed; a take-off needs an arm first.
  ASSERT_TRUE(wait_until(
      [&] {
        auto [r, o] = run("takeoff", {"--height-m", "1.0"});
        return r == 1 && o.find("arm first") != std::string::npos;
      },
      30s))
      << "a take-off of the disarmed vehicle was not refused";
  std::tie(rc, out) = run("estop");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("EMERGENCY STOP"), std::string::npos) << out;
  std::tie(rc, out) = run("arm");
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("emergency stop is latched"), std::string::npos) << out;
  // With the link cut nobody answers: exit 3, the reason named.
  ASSERT_TRUE(net_->set_link(false));
  std::tie(rc, out) = run("hold", {"--timeout-s", "2"});
  ASSERT_TRUE(net_->set_link(true));
  EXPECT_EQ(rc, 3) << out;
  EXPECT_NE(out.find("no vehicle link answered"), std::string::npos) << out;
  // Back: a disarm on the ground clears the latch, an arm is accepted again.
  std::tie(rc, out) = run("disarm");
  EXPECT_EQ(rc, 0) << out;
  std::tie(rc, out) = run("arm");
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("armed"), std::string::npos) << out;

  ASSERT_TRUE(drone.alive());
  EXPECT_EQ(poses.stop(10s), 0);
  EXPECT_EQ(drone.stop(30s), 0);
  const std::string log = drone.log();
  std::ostringstream line;
  for (const Step& s : steps)
    line << " " << s.command << "=" << s.status << " (" << s.seconds << " s"
         << (s.resent > 0 ? ", sent again " + std::to_string(s.resent) : std::string()) << ")";
  std::cout << "[measured] " << GetParam().name << " operator across the link:" << line.str()
            << "; the vehicle link logged " << count_of(log, "operator command '")
            << " operator commands\n";
  // Every request that reached the vehicle link was logged by it: each answered one, and
  // each first attempt refused as stale that the tool sent again (the cut one never arrived).
  std::size_t reached = 0;
  for (const Step& s : steps) reached += (s.status == 0 || s.status == 1 ? 1 : 0) + s.resent;
  EXPECT_EQ(count_of(log, "operator command '"), reached);
  EXPECT_NE(log.find("operator command 'emergency stop' from drill"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Vendors, TwoHostDrillTest,
                         ::testing::Values(VendorPair{transport::Vendor::kCycloneDds,
                                                      transport::Vendor::kCycloneDds, "cyclonedds"},
                                           VendorPair{transport::Vendor::kCycloneDds,
                                                      transport::Vendor::kFastDds, "mixed"}),
                         [](const auto& tp) { return std::string(tp.param.name); });

}  // namespace
}  // namespace dvpf
