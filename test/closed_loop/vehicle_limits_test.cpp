// Closed loop with the vehicle's limits (issue 12): the learner service learns transition and
// reward from two REAL flights over DDS, with the limits the vehicle link advertises in its
// status; the planner flies that field from the tracker's beliefs, shaping its commands to the
// same limits. The vehicle link must reject nothing, never enter its failsafe, and the vehicle
// must make progress around the demonstrated circle (a hovering or stalled vehicle fails).
// One test per vendor (every node and this process on that vendor), each on a leased domain.
//
// Needs ../shared/data/real_flights (repository root relative; DVPF_REAL_FLIGHTS_DIR in the
// environment overrides it, e.g. from a git worktree); skips with a message when absent.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <numbers>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "dvpf/testing/node_process.hpp"
#include "dvpf/testing/temp_dir.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/service.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf {
namespace {

using namespace std::chrono_literals;
using testing::Clock;
using testing::NodeGroup;
using testing::NodeProcess;
using testing::wait_until;

constexpr double kPi = std::numbers::pi;
// The real circles (data README): centre about (-0.1, -0.1), radius 1.71-1.76 m, altitude
// 0.75-0.79 m, clockwise.
constexpr double kCx = -0.1, kCy = -0.1, kRadius = 1.75, kAltitude = 0.77;

std::filesystem::path real_flights_dir() {
  if (const char* env = std::getenv("DVPF_REAL_FLIGHTS_DIR"); env != nullptr && *env != '\0') {
    return env;
  }
  return DVPF_REAL_FLIGHTS_DIR;
}

struct Seen {
  std::mutex mutex;
  std::vector<msg::PoseStamped> poses;
  std::vector<msg::VehicleStatus> statuses;
  std::size_t commands = 0;
  std::set<std::string> heartbeat_names;
};

class VehicleLimitsClosedLoopTest : public ::testing::TestWithParam<transport::Vendor> {
 protected:
  void SetUp() override {
    dir_ = real_flights_dir();
    if (!std::filesystem::is_regular_file(dir_ / "circle_T0.csv")) {
      GTEST_SKIP() << "real flights not found at " << dir_.string()
                   << " (../shared/data/real_flights next to the repository, or set "
                      "DVPF_REAL_FLIGHTS_DIR); skipping";
    }
    vendor_ = transport::to_string(GetParam());
    lease_.emplace();
    domain_ = lease_->id();
    work_ = tmp_.path();
    participant_ = transport::make_participant({GetParam(), domain_, "vehicle_limits_test"});
    transport::SubscriberOptions<msg::PoseStamped> po;
    po.on_message = [this](const msg::PoseStamped& m) {
      std::lock_guard lock(seen_.mutex);
      seen_.poses.push_back(m);
    };
    pose_sub_ =
        participant_->create_subscriber<msg::PoseStamped>(topics::kPose, topics::pose_qos(), po);
    transport::SubscriberOptions<msg::VehicleStatus> so;
    so.on_message = [this](const msg::VehicleStatus& m) {
      std::lock_guard lock(seen_.mutex);
      seen_.statuses.push_back(m);
    };
    status_sub_ = participant_->create_subscriber<msg::VehicleStatus>(topics::kVehicleStatus,
                                                                      topics::status_qos(), so);
    transport::SubscriberOptions<msg::VelocityCommand> co;
    co.on_message = [this](const msg::VelocityCommand&) {
      std::lock_guard lock(seen_.mutex);
      ++seen_.commands;
    };
    command_sub_ = participant_->create_subscriber<msg::VelocityCommand>(topics::kVelocityCommand,
                                                                         topics::command_qos(), co);
    transport::SubscriberOptions<msg::Heartbeat> ho;
    ho.on_message = [this](const msg::Heartbeat& m) {
      std::lock_guard lock(seen_.mutex);
      seen_.heartbeat_names.insert(m.node_name);
    };
    heartbeat_sub_ = participant_->create_subscriber<msg::Heartbeat>(topics::kHeartbeat,
                                                                     topics::heartbeat_qos(), ho);
  }

  void TearDown() override {
    nodes_.tear_down(HasFailure());
    pose_sub_.reset();
    status_sub_.reset();
    command_sub_.reset();
    heartbeat_sub_.reset();
    participant_.reset();
    if (HasFailure()) tmp_.keep();  // the logs stay for the reader
  }

  NodeProcess& start(const std::string& name, const std::string& exe, const std::string& yaml) {
    const auto params = work_ / (name + ".yaml");
    std::ofstream(params) << "node_name: " << name << "\n" << yaml;
    return nodes_.start(
        name,
        std::vector<std::string>{exe, "--dds", vendor_, "--domain-id", std::to_string(domain_),
                                 "--params", params.string()},
        work_ / (name + ".log"));
  }
  NodeProcess* node(const std::string& name) { return nodes_.find(name); }
  template <class F>
  auto with(F f) {
    std::lock_guard lock(seen_.mutex);
    return f();
  }

  std::optional<transport::DomainLease> lease_;     // taken in SetUp (after the skip check)
  dvpf::testing::TempDir tmp_{"dvpf_limits_loop"};  // kept when the test fails
  std::filesystem::path dir_, work_;
  std::string vendor_;
  int domain_ = 0;
  NodeGroup nodes_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Subscriber<msg::PoseStamped>> pose_sub_;
  std::unique_ptr<transport::Subscriber<msg::VehicleStatus>> status_sub_;
  std::unique_ptr<transport::Subscriber<msg::VelocityCommand>> command_sub_;
  std::unique_ptr<transport::Subscriber<msg::Heartbeat>> heartbeat_sub_;
  Seen seen_;
};

/// Clockwise angle swept around the circle's centre along `poses` (radians, unwrapped).
double clockwise_progress_rad(const std::vector<msg::PoseStamped>& poses) {
  double swept = 0.0;
  for (std::size_t i = 1; i < poses.size(); ++i) {
    const double a0 = std::atan2(poses[i - 1].y_m - kCy, poses[i - 1].x_m - kCx);
    const double a1 = std::atan2(poses[i].y_m - kCy, poses[i].x_m - kCx);
    swept -= std::remainder(a1 - a0, 2.0 * kPi);  // clockwise = decreasing angle
  }
  return swept;
}

// Tests the by-hand session as a test: the real-flight field flown through the vehicle
// link with its default limits (2 m/s, 1 m/s, 2 rad/s): no rejected command, no failsafe
// event, and progress around the demonstrated circle.
TEST_P(VehicleLimitsClosedLoopTest, RealFlightFieldFliesWithinTheLimitsWithoutFailsafe) {
  // Start on the demonstrated circle, heading along it (clockwise at angle 0: yaw -pi/2).
  std::ostringstream link;
  link << "mocap: {dropout_probability: 0.0}\nheartbeat_hz: 5\nrates: {status_hz: 10}\n"
       << "initial_pose: {x_m: " << kCx + kRadius << ", y_m: " << kCy << ", z_m: " << kAltitude
       << ", yaw_rad: " << -kPi / 2.0 << "}\n"
       << "limits: {max_speed_xy_mps: 2.0, max_speed_z_mps: 1.0, max_yaw_rate_radps: 2.0,"
          " saturation_bound: 2.0}\n";
  start("vehicle_link", DVPF_VEHICLE_LINK_EXE, link.str());
  start("belief_tracker", DVPF_BELIEF_TRACKER_EXE, "heartbeat_hz: 5.0\n");
  start("learner_service", DVPF_LEARNER_SERVICE_EXE,
        "heartbeat_hz: 5.0\noutput_dir: \"" + (work_ / "learner").string() + "\"\n");
  for (const char* n : {"vehicle_link", "belief_tracker", "learner_service"}) {
    ASSERT_TRUE(
        wait_until([&] { return with([&] { return seen_.heartbeat_names.contains(n); }); }, 30s))
        << "no heartbeat from " << n;
  }
  // The vehicle advertises its limits in its status.
  ASSERT_TRUE(wait_until([&] { return with([&] { return !seen_.statuses.empty(); }); }, 10s));
  with([&] {
    const msg::VehicleStatus& s = seen_.statuses.back();
    EXPECT_DOUBLE_EQ(s.max_speed_xy_mps, 2.0);
    EXPECT_DOUBLE_EQ(s.max_speed_z_mps, 1.0);
    EXPECT_DOUBLE_EQ(s.max_yaw_rate_radps, 2.0);
    EXPECT_DOUBLE_EQ(s.saturation_bound, 2.0);
  });

  // Learn from two real flights over DDS (as the session did).
  double over_fraction = -1.0, limits_from_vehicle = -1.0, demo_max_yaw = -1.0;
  {
    transport::ServiceClient<msg::LearnerRequest, msg::LearnerReply> client(
        *participant_, topics::kLearnerService);
    ASSERT_TRUE(client.wait_for_server(30s));
    msg::LearnerRequest req;
    req.demonstration_files = {(dir_ / "circle_T0.csv").string(),
                               (dir_ / "circle_T1.csv").string()};
    req.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kLearnTransition);
    auto reply = client.call(req, 180s);
    ASSERT_TRUE(reply.has_value()) << "no reply to learn transition";
    ASSERT_TRUE(reply->success) << reply->error_message;
    req.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kLearnReward);
    reply = client.call(req, 300s);
    ASSERT_TRUE(reply.has_value()) << "no reply to learn reward";
    ASSERT_TRUE(reply->success) << reply->error_message;
    for (const msg::Metric& m : reply->metrics) {
      if (m.name == "demo_fraction_over_limits") over_fraction = m.value;
      if (m.name == "limits_from_vehicle") limits_from_vehicle = m.value;
      if (m.name == "demo_max_yaw_rate_radps") demo_max_yaw = m.value;
    }
  }
  EXPECT_EQ(limits_from_vehicle, 1.0) << "the learner did not take the vehicle's limits";
  std::cout << "[measured] " << vendor_ << ": " << 100.0 * over_fraction
            << " % of the demonstrated (moving) steps exceeded the vehicle limits; max yaw rate "
            << demo_max_yaw << " rad/s\n";

  // Fly the field.
  const std::size_t poses_before = with([&] { return seen_.poses.size(); });
  const std::size_t statuses_before = with([&] { return seen_.statuses.size(); });
  start("planner", DVPF_PLANNER_EXE, "heartbeat_hz: 5.0\nmode: dvpf\ninput: belief\n");
  ASSERT_TRUE(wait_until([&] { return with([&] { return seen_.commands > 50; }); }, 60s))
      << "the planner sent no commands from the learned field";
  const auto flight_start = Clock::now();
  ASSERT_TRUE(wait_until([&] { return Clock::now() - flight_start > 15s; }, 30s));

  std::vector<msg::PoseStamped> flown;
  std::uint32_t rejected = 0, saturated = 0;
  std::size_t failsafe_statuses = 0, statuses = 0;
  with([&] {
    flown.assign(seen_.poses.begin() + static_cast<std::ptrdiff_t>(poses_before),
                 seen_.poses.end());
    for (std::size_t i = statuses_before; i < seen_.statuses.size(); ++i) {
      failsafe_statuses += seen_.statuses[i].failsafe_active ? 1 : 0;
      ++statuses;
    }
    rejected = seen_.statuses.back().rejected_commands;
    saturated = seen_.statuses.back().saturated_commands;
  });
  for (auto& n : nodes_) EXPECT_TRUE(n->alive()) << n->name() << " died";
  // The vehicle link first: its failsafe count is about the flight, and a planner stopped
  // before it would (rightly) trip its command watchdog during the shutdown.
  EXPECT_EQ(node("vehicle_link")->stop(15s), 0) << "vehicle_link did not exit cleanly on SIGINT";
  for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it) {
    if ((*it)->name() == "vehicle_link") continue;
    EXPECT_EQ((*it)->stop(15s), 0) << (*it)->name() << " did not exit cleanly on SIGINT";
  }
  ASSERT_GT(flown.size(), 800U);
  ASSERT_GT(statuses, 100U);
  const double progress = clockwise_progress_rad(flown);
  double travelled = 0.0, off_circle = 0.0;
  for (std::size_t i = 1; i < flown.size(); ++i) {
    travelled += std::hypot(flown[i].x_m - flown[i - 1].x_m, flown[i].y_m - flown[i - 1].y_m);
  }
  for (const auto& p : flown)
    off_circle += std::abs(std::hypot(p.x_m - kCx, p.y_m - kCy) - kRadius);
  off_circle /= static_cast<double>(flown.size());

  std::smatch m;
  const std::string planner_log = node("planner")->log();
  const std::string link_log = node("vehicle_link")->log();
  std::string shaped = "?";
  if (std::regex_search(planner_log, m, std::regex("shaped to the vehicle limits (\\d+)"))) {
    shaped = m[1];
  }
  std::uint64_t failsafe_events = 99;
  if (std::regex_search(link_log, m, std::regex("failsafe events (\\d+)"))) {
    failsafe_events = std::stoull(m[1]);
  }
  std::cout << "[measured] " << vendor_ << " real-flight field, 15 s: progress "
            << progress * 180.0 / kPi << " deg clockwise around the circle, travelled " << travelled
            << " m, mean |r - R| " << off_circle << " m; vehicle link: " << rejected
            << " rejected, " << saturated << " saturated, failsafe events " << failsafe_events
            << " (" << failsafe_statuses << " failsafe statuses of " << statuses
            << "); planner shaped " << shaped << " commands\n";
  EXPECT_EQ(rejected, 0U);
  EXPECT_EQ(failsafe_events, 0U);
  EXPECT_EQ(failsafe_statuses, 0U);
  // Flies within the limits along the demonstrated circle: it moves (a hovering vehicle
  // travels next to nothing), clockwise as demonstrated (one that wanders off or turns back
  // sweeps next to nothing), near the circle (1.75 m radius; 0.15 m lattice cells). What it
  // does not do reliably is fly laps: measured 88, 89, 95 and 195 deg of progress in 15 s over
  // four runs on both vendors (the demonstrations fly a lap in about 6 s); the field mostly
  // stalls after about a quarter lap, with 7-8 m travelled (back and forth). That
  // is issue 11's target (a lap on flights nobody tuned on), not met; this test is about the
  // limits, so it asserts an eighth of a lap and states the stall.
  EXPECT_GT(travelled, 3.0);
  EXPECT_GT(progress, kPi / 4.0);
  EXPECT_LT(off_circle, 0.6);
}

INSTANTIATE_TEST_SUITE_P(
    Vendors, VehicleLimitsClosedLoopTest,
    ::testing::Values(transport::Vendor::kCycloneDds, transport::Vendor::kFastDds),
    [](const auto& tp) {
      return std::string(tp.param == transport::Vendor::kCycloneDds ? "CycloneDds" : "FastDds");
    });

}  // namespace
}  // namespace dvpf
