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
// Needs root for the namespaces; skips with the reason otherwise.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "../common/netns.hpp"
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
  double x = 0.0, y = 0.0;
};

// Rows of `dvpf_topic echo --csv --field header.stamp_ns x_m y_m` (header line skipped).
std::vector<PoseRow> pose_rows(const std::string& log) {
  std::vector<PoseRow> rows;
  static const std::regex kRow("^(-?[0-9]+),(-?[0-9.eE+-]+),(-?[0-9.eE+-]+)$");
  std::istringstream in(log);
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (std::regex_match(line, m, kRow)) {
      rows.push_back({std::stoll(m[1]), std::stod(m[2]), std::stod(m[3])});
    }
  }
  return rows;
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

  NodeProcess& start_drone(const fs::path& keystore = {}) {
    std::vector<std::string> args{DVPF_LAUNCH_EXE,    (dir_ / "drone.yaml").string(),
                                  "--deployment",     (dir_ / "deployment.yaml").string(),
                                  "--host",           "drone",
                                  "--dds-config-dir", (dir_ / "drone").string()};
    if (!keystore.empty()) args.insert(args.end(), {"--security", keystore.string()});
    procs_.push_back(
        std::make_unique<NodeProcess>("drone", NetnsPair::in(net_->a(), args), dir_ / "drone.log"));
    return *procs_.back();
  }
  /// dvpf_topic on the ground host with the deployment's DDS configuration (or `env`).
  NodeProcess& start_ground_topic(const std::string& name, std::vector<std::string> args,
                                  const std::vector<std::string>* env = nullptr) {
    std::vector<std::string> argv{"/usr/bin/env"};
    const std::vector<std::string>& e = env != nullptr ? *env : ground_env_;
    argv.insert(argv.end(), e.begin(), e.end());
    argv.push_back(DVPF_TOPIC_EXE);
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--dds", ground_vendor_, "--domain-id",
                             domain_override_.empty() ? lease_.id_string() : domain_override_});
    procs_.push_back(std::make_unique<NodeProcess>(name, NetnsPair::in(net_->b(), argv),
                                                   dir_ / (name + ".log")));
    return *procs_.back();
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
  /// dvpf_topic on the drone host (its DDS configuration from the deployment file).
  NodeProcess& start_drone_topic(const std::string& name, std::vector<std::string> args) {
    if (drone_env_.empty()) drone_env_ = dds_env("drone_tools", {}, {}, "drone");
    std::vector<std::string> argv{"/usr/bin/env"};
    argv.insert(argv.end(), drone_env_.begin(), drone_env_.end());
    argv.push_back(DVPF_TOPIC_EXE);
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--dds", vendor_, "--domain-id", lease_.id_string()});
    procs_.push_back(std::make_unique<NodeProcess>(name, NetnsPair::in(net_->a(), argv),
                                                   dir_ / (name + ".log")));
    return *procs_.back();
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
  std::vector<std::string> args{DVPF_LAUNCH_EXE,    (dir_ / "drone_link_only.yaml").string(),
                                "--deployment",     (dir_ / "deployment.yaml").string(),
                                "--host",           "drone",
                                "--dds-config-dir", (dir_ / "drone").string()};
  procs_.push_back(
      std::make_unique<NodeProcess>("drone", NetnsPair::in(net_->a(), args), dir_ / "drone.log"));
  NodeProcess& drone = *procs_.back();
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
    std::vector<std::string> argv{"/usr/bin/env"};
    argv.insert(argv.end(), ground_env_.begin(), ground_env_.end());
    argv.insert(argv.end(),
                {DVPF_OPERATOR_EXE, "--command", command, "--height-m", "1.0", "--timeout-s", "10",
                 "--dds", ground_vendor_, "--domain-id", lease_.id_string()});
    NodeProcess op("operator", NetnsPair::in(net_->b(), argv),
                   dir_ / ("operator_" + command + std::to_string(attempt) + ".log"));
    const int rc = op.stop(30s, 0);
    if (rc != 0) std::cerr << op.log();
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

  NodeProcess& drone = start_drone(keys);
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

INSTANTIATE_TEST_SUITE_P(Vendors, TwoHostTest,
                         ::testing::Values(VendorPair{transport::Vendor::kCycloneDds,
                                                      transport::Vendor::kCycloneDds, "cyclonedds"},
                                           VendorPair{transport::Vendor::kFastDds,
                                                      transport::Vendor::kFastDds, "fastdds"},
                                           VendorPair{transport::Vendor::kCycloneDds,
                                                      transport::Vendor::kFastDds, "mixed"}),
                         [](const auto& tp) { return std::string(tp.param.name); });

}  // namespace
}  // namespace dvpf
