// Closed loop on loopback: dvpf_vehicle_link (simulator) + dvpf_belief_tracker + dvpf_planner
// as processes on a DDS domain id leased for the test (Cyclone DDS); this process watches
// the topics.
//
// The fixture starts and stops node processes (start_vehicle_link / start_tracker /
// start_planner / start_node), records poses, estimates, commands and heartbeats, and prints
// every node's log when a test fails. Later steps (learner service, learned field, failsafe on
// a killed planner) add tests with the same fixture; RestartDrillTest (issue 14's kill -9
// drill) kills and restarts each node in turn, some nodes on Fast DDS in its mixed case.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <regex>
#include <sstream>
#include <unordered_map>

#include <gtest/gtest.h>

#include "../common/circle_policy.hpp"
#include "dvpf/core/angle.hpp"
#include "dvpf/core/path_metrics.hpp"
#include "dvpf/io/demonstration_csv.hpp"
#include "dvpf/latency/latency.hpp"
#include "dvpf/planner/circle_expert.hpp"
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

/// What the test process saw on the system's topics.
struct Recorder {
  std::mutex mutex;
  std::unordered_map<std::int64_t, msg::PoseStamped> pose_by_stamp;
  std::vector<msg::PoseStamped> poses;
  std::vector<msg::Odometry> estimates;
  std::vector<msg::VelocityCommand> commands;
  std::map<std::string, msg::Heartbeat> heartbeats;
  std::map<std::string, std::size_t> heartbeat_counts;  ///< received per node name
  std::vector<msg::VehicleStatus> statuses;
  template <class F>
  auto with(F f) {
    std::lock_guard lock(mutex);
    return f();
  }
};

// A circle that fits the default lattice and a short test: centre at the vehicle's start.
constexpr const char* kExpertYaml =
    "expert: {center_m: [0.0, 0.0, 1.0], radius_m: 0.8, speed_mps: 1.0, laps: 1,"
    " land_at_end: false}\n";

planner::CircleExpertOptions test_circle() {
  planner::CircleExpertOptions o;
  o.center_m = {0.0, 0.0, 1.0};
  o.radius_m = 0.8;
  o.speed_mps = 1.0;
  o.laps = 1;
  o.land_at_end = false;
  return o;
}

class ClosedLoopTest : public ::testing::Test {
 protected:
  void start_system() {
    domain_ = lease_.id();
    dir_ = tmp_.path();
    participant_ = transport::make_participant(
        transport::ParticipantOptions{transport::Vendor::kCycloneDds, domain_, "closed_loop_test"});
    transport::SubscriberOptions<msg::PoseStamped> po;
    po.on_message = [this](const msg::PoseStamped& m) {
      rec_.with([&] {
        rec_.poses.push_back(m);
        rec_.pose_by_stamp[m.header.stamp_ns] = m;
      });
    };
    pose_sub_ =
        participant_->create_subscriber<msg::PoseStamped>(topics::kPose, topics::pose_qos(), po);
    transport::SubscriberOptions<msg::Odometry> eo;
    eo.on_message = [this](const msg::Odometry& m) {
      rec_.with([&] { rec_.estimates.push_back(m); });
    };
    estimate_sub_ =
        participant_->create_subscriber<msg::Odometry>(topics::kEstimate, topics::pose_qos(), eo);
    transport::SubscriberOptions<msg::VelocityCommand> co;
    co.on_message = [this](const msg::VelocityCommand& m) {
      rec_.with([&] { rec_.commands.push_back(m); });
    };
    // Keep-last 1 like the vehicle link; best effort would also do for watching.
    command_sub_ = participant_->create_subscriber<msg::VelocityCommand>(topics::kVelocityCommand,
                                                                         topics::command_qos(), co);
    transport::SubscriberOptions<msg::Heartbeat> ho;
    ho.on_message = [this](const msg::Heartbeat& m) {
      rec_.with([&] {
        rec_.heartbeats[m.node_name] = m;
        ++rec_.heartbeat_counts[m.node_name];
      });
    };
    heartbeat_sub_ = participant_->create_subscriber<msg::Heartbeat>(topics::kHeartbeat,
                                                                     topics::heartbeat_qos(), ho);
    transport::SubscriberOptions<msg::VehicleStatus> so;
    so.on_message = [this](const msg::VehicleStatus& m) {
      rec_.with([&] { rec_.statuses.push_back(m); });
    };
    status_sub_ = participant_->create_subscriber<msg::VehicleStatus>(topics::kVehicleStatus,
                                                                      topics::status_qos(), so);
  }

  /// The DDS vendor node `name` runs on: Cyclone DDS unless node_vendor_ names another.
  std::string vendor_of(const std::string& name) const {
    const auto it = node_vendor_.find(name);
    return it == node_vendor_.end() ? "cyclonedds" : it->second;
  }
  /// Starts `exe` with a params file holding `yaml` (on this test's domain, its vendor_of).
  NodeProcess& start_node(const std::string& name, const std::string& exe, const std::string& yaml,
                          const std::vector<std::string>& extra_args = {}) {
    const auto params = dir_ / (name + ".yaml");
    std::ofstream(params) << "node_name: " << name << "\nheartbeat_hz: 5.0\n" << yaml;
    std::vector<std::string> args{
        exe,        "--dds",        vendor_of(name), "--domain-id", std::to_string(domain_),
        "--params", params.string()};
    args.insert(args.end(), extra_args.begin(), extra_args.end());
    return nodes_.start(name, args, dir_ / (name + ".log"));
  }
  NodeProcess& start_vehicle_link(const std::string& yaml = "") {
    const auto params = dir_ / "vehicle_link.yaml";
    std::ofstream(params) << "node_name: vehicle_link\nmocap: {dropout_probability: 0.0}\n"
                             "heartbeat_hz: 5\nrates: {status_hz: 10}\n"
                          << yaml;
    return nodes_.start("vehicle_link",
                        std::vector<std::string>{
                            DVPF_VEHICLE_LINK_EXE, "--dds", vendor_of("vehicle_link"),
                            "--domain-id", std::to_string(domain_), "--params", params.string()},
                        dir_ / "vehicle_link.log");
  }
  NodeProcess& start_tracker(const std::string& yaml = "") {
    return start_node("belief_tracker", DVPF_BELIEF_TRACKER_EXE, yaml);
  }
  NodeProcess& start_planner(const std::string& yaml) {
    return start_node("planner", DVPF_PLANNER_EXE, yaml);
  }

  /// Waits until every started node sent a heartbeat.
  void wait_for_heartbeats() {
    for (const auto& n : nodes_) {
      ASSERT_TRUE(wait_until(
          [&] { return rec_.with([&] { return rec_.heartbeats.contains(n->name()); }); }, 30s))
          << "no heartbeat from " << n->name();
    }
  }
  std::size_t command_count() {
    return rec_.with([&] { return rec_.commands.size(); });
  }

  /// SIGINT to every node (last started first); each must exit 0 and log its counters.
  void stop_all() { nodes_.expect_clean_stop(15s); }
  NodeProcess* node(const std::string& name) { return nodes_.find(name); }

  void TearDown() override {
    nodes_.tear_down(HasFailure());
    pose_sub_.reset();
    estimate_sub_.reset();
    command_sub_.reset();
    heartbeat_sub_.reset();
    status_sub_.reset();
    extra_pose_pub_.reset();
    extra_belief_pub_.reset();
    extra_model_pub_.reset();
    participant_.reset();
    if (HasFailure()) tmp_.keep();  // the logs stay for the reader
  }

  transport::DomainLease lease_;  // this test's own domain id on this host (first in, last out)
  int domain_ = 0;
  dvpf::testing::TempDir tmp_{"dvpf_closed_loop"};  // kept when the test fails
  std::filesystem::path dir_;
  NodeGroup nodes_;
  std::map<std::string, std::string> node_vendor_;  ///< node name -> vendor (default Cyclone)
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Subscriber<msg::PoseStamped>> pose_sub_;
  std::unique_ptr<transport::Subscriber<msg::Odometry>> estimate_sub_;
  std::unique_ptr<transport::Subscriber<msg::VelocityCommand>> command_sub_;
  std::unique_ptr<transport::Subscriber<msg::Heartbeat>> heartbeat_sub_;
  std::unique_ptr<transport::Subscriber<msg::VehicleStatus>> status_sub_;
  std::unique_ptr<transport::Publisher<msg::PoseStamped>> extra_pose_pub_;
  std::unique_ptr<transport::Publisher<msg::SparseBelief>> extra_belief_pub_;
  std::unique_ptr<transport::Publisher<msg::TransitionModel>> extra_model_pub_;
  Recorder rec_;
};

/// Flight time (s since the expert's start) at which the laps end.
double laps_end_s(const planner::CircleExpert& e) {
  double last = 0.0;
  for (double t = 0.0; t < e.duration_s(); t += 0.01) {
    if (e.command(t, {0.0, 0.0, 1.0, 0.0}).in_laps) last = t;
  }
  return last;
}

// Tests that the planner in expert mode flies the circle through the vehicle link, that the
// belief tracker's estimate follows the vehicle, and that the flown demonstration is written.
TEST_F(ClosedLoopTest, ExpertFliesCircleAndEstimateFollowsVehicle) {
  start_system();
  start_vehicle_link();
  start_tracker();
  const auto demo = dir_ / "demo" / "circle.csv";
  start_planner(std::string("mode: expert\ninput: pose\ndemo_file: \"") + demo.string() + "\"\n" +
                kExpertYaml);
  wait_for_heartbeats();
  ASSERT_TRUE(wait_until([&] { return command_count() > 0; }, 20s)) << "no commands";
  const std::int64_t t0_ns = rec_.with([&] { return rec_.commands.front().header.stamp_ns; });
  const planner::CircleExpert expert(test_circle(), 0.0);
  const double t_end_s = laps_end_s(expert);
  ASSERT_TRUE(wait_until(
      [&] {
        return rec_.with([&] {
          return static_cast<double>(rec_.commands.back().header.stamp_ns - t0_ns) * 1e-9 >
                 t_end_s + 0.5;
        });
      },
      std::chrono::seconds(static_cast<int>(t_end_s) + 30)))
      << "the flight did not reach the end of the laps";

  // 1. The vehicle follows the circle during the laps (flight time from the expert's start).
  double worst_m = 0.0, sum_m = 0.0;
  std::size_t in_laps = 0;
  rec_.with([&] {
    for (const auto& p : rec_.poses) {
      const double t = static_cast<double>(p.header.stamp_ns - t0_ns) * 1e-9;
      if (t < 0.0 || !expert.command(t, {p.x_m, p.y_m, p.z_m, p.yaw_rad}).in_laps) continue;
      const double d = expert.distance_to_circle_m({p.x_m, p.y_m, p.z_m});
      worst_m = std::max(worst_m, d);
      sum_m += d;
      ++in_laps;
    }
  });
  ASSERT_GT(in_laps, 200U) << "too few poses during the laps";
  std::cout << "[measured] distance to the circle during the laps: mean " << sum_m / in_laps
            << " m, max " << worst_m << " m over " << in_laps << " poses\n";
  constexpr double kCircleMaxM = 0.25;  // real quadrotor dynamics, 0.8 m circle at 1 m/s
  EXPECT_LT(worst_m, kCircleMaxM);

  // 2. The estimate (belief mean) follows the pose it was computed with (same stamp).
  std::vector<double> err_m;
  double worst_yaw = 0.0;
  rec_.with([&] {
    for (const auto& e : rec_.estimates) {
      const auto it = rec_.pose_by_stamp.find(e.header.stamp_ns);
      if (it == rec_.pose_by_stamp.end()) continue;
      const auto& p = it->second;
      err_m.push_back(std::sqrt((e.x_m - p.x_m) * (e.x_m - p.x_m) +
                                (e.y_m - p.y_m) * (e.y_m - p.y_m) +
                                (e.z_m - p.z_m) * (e.z_m - p.z_m)));
      worst_yaw = std::max(worst_yaw, std::abs(std::remainder(e.yaw_rad - p.yaw_rad, 2.0 * M_PI)));
    }
  });
  ASSERT_GT(err_m.size(), 100U) << "too few estimates matched to poses";
  const latency::LatencySummary s = latency::summarize_latencies(err_m);  // same percentiles
  std::cout << "[measured] estimate - pose position error: median " << s.median_us << " m, p99 "
            << s.p99_us << " m, max " << s.max_us << " m; yaw max " << worst_yaw << " rad over "
            << s.samples << " estimates\n";
  // Bounds: the default lattice has 0.15 m x/y and 0.10 m z cells, 22.5 deg yaw bins.
  constexpr double kEstimateMedianM = 0.05;
  constexpr double kEstimateMaxM = 0.15;
  constexpr double kEstimateYawMaxRad = 0.3;  // yaw bins are 0.39 rad
  EXPECT_LT(s.median_us, kEstimateMedianM);
  EXPECT_LT(s.max_us, kEstimateMaxM);
  EXPECT_LT(worst_yaw, kEstimateYawMaxRad);

  stop_all();
  // 3. The demonstration the expert flew is a readable CSV.
  const io::RawTrajectory raw = io::read_demonstration_csv(demo);
  EXPECT_GT(raw.t_s.size(), 300U);
  EXPECT_TRUE(raw.has_command());
}

// Tests that the loop driven by beliefs (vehicle link -> belief tracker -> planner -> vehicle
// link) survives NaN poses, inconsistent beliefs and an unusable transition model, counting
// them, and measures the pose -> command latency of that path.
TEST_F(ClosedLoopTest, BeliefDrivenLoopSurvivesBadMessagesAndReportsLatency) {
  start_system();
  start_vehicle_link();
  start_tracker();
  start_planner(std::string("mode: expert\ninput: belief\n") + kExpertYaml);
  wait_for_heartbeats();
  ASSERT_TRUE(wait_until([&] { return command_count() > 20; }, 20s)) << "no commands";

  // Latency while the loop runs undisturbed (5 s).
  const auto latency_log = dir_ / "latency.log";
  {
    NodeProcess probe("command_latency",
                      {DVPF_COMMAND_LATENCY_EXE, "--dds", "cyclonedds", "--domain-id",
                       std::to_string(domain_), "--duration-s", "5"},
                      latency_log);
    ASSERT_TRUE(wait_until([&] { return !probe.alive(); }, 30s));
    const std::string out = probe.log();
    std::cout << "[measured] " << out;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(out, m, std::regex("samples (\\d+), median ([0-9.]+) us")))
        << out;
    EXPECT_GT(std::stoi(m[1]), 40);        // 16 Hz beliefs for 4 s
    EXPECT_LT(std::stod(m[2]), 20'000.0);  // loose: a loaded 2-core machine
  }

  // Bad messages from a rogue participant on the same domain.
  extra_pose_pub_ =
      participant_->create_publisher<msg::PoseStamped>(topics::kPose, topics::pose_qos());
  extra_belief_pub_ =
      participant_->create_publisher<msg::SparseBelief>(topics::kBelief, topics::pose_qos());
  extra_model_pub_ = participant_->create_publisher<msg::TransitionModel>(topics::kTransitionModel,
                                                                          topics::model_qos());
  ASSERT_TRUE(extra_pose_pub_->wait_for_subscribers(2, 10s));  // tracker + this test
  ASSERT_TRUE(extra_belief_pub_->wait_for_subscribers(1, 10s));
  ASSERT_TRUE(extra_model_pub_->wait_for_subscribers(1, 10s));
  msg::TransitionModel bad_model;
  bad_model.lattice = {-2.5, 2.5, 34, -2.5, 2.5, 34, 0.0, 2.0, 21, 16};
  bad_model.dt_s = 0.0625;
  bad_model.version = 99;
  bad_model.kernels.fill(0.5);  // kernels sum to 40.5: not distributions
  extra_model_pub_->publish(bad_model);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < 20; ++k) {
    msg::PoseStamped p;
    p.header.stamp_ns = 1;
    p.x_m = nan;
    extra_pose_pub_->publish(p);
    msg::SparseBelief b;
    b.lattice = bad_model.lattice;
    b.indices = {1, 2, 3};
    b.probabilities = {0.5, 0.5};  // inconsistent sizes
    extra_belief_pub_->publish(b);
    std::this_thread::sleep_for(5ms);  // pacing of the injected stream (not a wait)
  }
  const std::size_t before = command_count();
  EXPECT_TRUE(wait_until([&] { return command_count() > before + 16; }, 5s))
      << "commands stopped after the bad messages";
  for (auto& n : nodes_) EXPECT_TRUE(n->alive()) << n->name() << " died";

  stop_all();
  std::smatch m;
  const std::string tracker_log = node("belief_tracker")->log();
  ASSERT_TRUE(std::regex_search(tracker_log, m, std::regex("poses \\d+ \\(rejected (\\d+)\\)")))
      << tracker_log;
  EXPECT_GE(std::stoi(m[1]), 1) << "NaN poses not counted";
  ASSERT_TRUE(std::regex_search(tracker_log, m, std::regex("models (\\d+) \\(rejected (\\d+)\\)")));
  EXPECT_EQ(std::stoi(m[2]), 1) << "the bad model was not counted";
  const std::string planner_log = node("planner")->log();
  ASSERT_TRUE(std::regex_search(planner_log, m, std::regex("inputs \\d+ \\(rejected (\\d+)")))
      << planner_log;
  EXPECT_GE(std::stoi(m[1]), 1) << "inconsistent beliefs not counted";
}

// Tests the failsafe end to end: when the planner process is killed (SIGKILL: no goodbye),
// the vehicle link holds position after 0.5 s without commands, then lands after 3 s.
TEST_F(ClosedLoopTest, FailsafeHoldsThenLandsWhenThePlannerIsKilled) {
  start_system();
  start_vehicle_link();
  NodeProcess& planner = start_planner(std::string("mode: expert\ninput: pose\n") + kExpertYaml);
  wait_for_heartbeats();
  const auto flying = [&] {
    return rec_.with([&] {
      return !rec_.statuses.empty() &&
             rec_.statuses.back().mode == static_cast<std::uint8_t>(msg::VehicleMode::kFlying);
    });
  };
  ASSERT_TRUE(wait_until(flying, 20s)) << "the vehicle never flew on the planner's commands";
  ASSERT_TRUE(wait_until([&] { return command_count() > 30; }, 20s));

  planner.kill_hard();
  const auto killed = Clock::now();
  const std::size_t seen = rec_.with([&] { return rec_.statuses.size(); });
  const auto reached = [&](msg::VehicleMode mode) {
    return [&, mode] {
      return rec_.with([&] {
        for (std::size_t i = seen; i < rec_.statuses.size(); ++i) {
          if (rec_.statuses[i].mode == static_cast<std::uint8_t>(mode)) return true;
        }
        return false;
      });
    };
  };
  ASSERT_TRUE(wait_until(reached(msg::VehicleMode::kHold), 5s)) << "no failsafe hold";
  const double hold_s = std::chrono::duration<double>(Clock::now() - killed).count();
  const double z_hold = rec_.with([&] { return rec_.poses.back().z_m; });
  ASSERT_TRUE(wait_until(reached(msg::VehicleMode::kLanding), 10s)) << "no failsafe landing";
  const double landing_s = std::chrono::duration<double>(Clock::now() - killed).count();
  ASSERT_TRUE(wait_until(reached(msg::VehicleMode::kLanded), 30s)) << "never touched down";
  const double z_landed = rec_.with([&] { return rec_.poses.back().z_m; });
  std::cout << "[measured] after the planner was killed: hold at " << hold_s << " s, landing at "
            << landing_s << " s (status seen by this process), z " << z_hold << " m -> " << z_landed
            << " m\n";
  // 0.5 s and 3 s after the last command; commands came at the control rate, and status at
  // 10 Hz adds up to 0.1 s.
  EXPECT_GT(hold_s, 0.3);
  EXPECT_LT(hold_s, 1.5);
  EXPECT_GT(landing_s, 2.5);
  EXPECT_LT(landing_s, 4.5);
  EXPECT_GT(z_hold, 0.5);  // it held in the air
  EXPECT_LT(z_landed, 0.1);
  rec_.with([&] { EXPECT_TRUE(rec_.statuses.back().failsafe_active); });
  NodeProcess* link = node("vehicle_link");
  ASSERT_NE(link, nullptr);
  EXPECT_TRUE(link->alive());
  EXPECT_EQ(link->stop(15s), 0);
}

#ifdef DVPF_LEARNER_SERVICE_EXE
/// The learned-field flight has to fly at least this share of the demonstrated lap along the
/// demonstrated path (core::path_progress times the path's arc length).
constexpr double kMinLapShare = 0.8;
using dvpf::core::kPi;

/// Mean and max distance (m, x/y/z) from each point to the polyline through `path`.
std::pair<double, double> distance_to_path(const std::vector<Eigen::Vector3d>& points,
                                           const std::vector<Eigen::Vector3d>& path) {
  double sum = 0.0, worst = 0.0;
  for (const auto& p : points) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const Eigen::Vector3d ab = path[i + 1] - path[i];
      const double len2 = ab.squaredNorm();
      const double u = len2 > 0.0 ? std::clamp((p - path[i]).dot(ab) / len2, 0.0, 1.0) : 0.0;
      best = std::min(best, (path[i] + u * ab - p).norm());
    }
    sum += best;
    worst = std::max(worst, best);
  }
  return {points.empty() ? 0.0 : sum / static_cast<double>(points.size()), worst};
}

// Tests the whole loop of the paper on the simulator over DDS: the expert flies a circle and
// records it, the learner service learns the transition model and the reward from that
// demonstration and publishes both (latched), the belief tracker takes the new model, and the
// planner flies the learned vector policy field from the beliefs. The learned flight must stay
// near the demonstrated path.
TEST_F(ClosedLoopTest, LearnerTrainsFromTheFlownCircleAndThePlannerFliesTheLearnedField) {
  start_system();
  // The vehicle holds (and does not land) while the learner trains between the two flights.
  start_vehicle_link("failsafe: {hold_after_s: 0.5, land_after_s: 600.0}\n");
  start_tracker();
  const auto demo = dir_ / "demo" / "circle.csv";
  NodeProcess& expert = start_node("expert", DVPF_PLANNER_EXE,
                                   std::string("mode: expert\ninput: pose\ndemo_file: \"") +
                                       demo.string() + "\"\n" + kExpertYaml);
  start_node("learner_service", DVPF_LEARNER_SERVICE_EXE,
             "output_dir: \"" + (dir_ / "learner").string() +
                 "\"\nreward: {epochs: 10}\nevaluate: {seeds: 1}\n");
  wait_for_heartbeats();

  // 1. The expert's demonstration.
  ASSERT_TRUE(wait_until([&] { return command_count() > 0; }, 20s)) << "no commands";
  const planner::CircleExpert circle(test_circle(), 0.0);
  const std::int64_t t0_ns = rec_.with([&] { return rec_.commands.front().header.stamp_ns; });
  const double t_end_s = laps_end_s(circle);
  ASSERT_TRUE(wait_until(
      [&] {
        return rec_.with([&] {
          return static_cast<double>(rec_.commands.back().header.stamp_ns - t0_ns) * 1e-9 >
                 t_end_s + 0.5;
        });
      },
      std::chrono::seconds(static_cast<int>(t_end_s) + 30)));
  EXPECT_EQ(expert.stop(15s), 0);
  const io::RawTrajectory raw = io::read_demonstration_csv(demo);
  ASSERT_GT(raw.t_s.size(), 300U);
  std::vector<Eigen::Vector3d> path;
  for (const core::State4& st : raw.state) path.emplace_back(st.head<3>());

  // 2. The learner service learns from it (transition model, then reward) over DDS.
  {
    transport::ServiceClient<msg::LearnerRequest, msg::LearnerReply> client(
        *participant_, topics::kLearnerService);
    ASSERT_TRUE(client.wait_for_server(20s));
    msg::LearnerRequest req;
    req.demonstration_files = {demo.string()};
    req.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kLearnTransition);
    auto reply = client.call(req, 120s);
    ASSERT_TRUE(reply.has_value()) << "no reply to learn transition";
    ASSERT_TRUE(reply->success) << reply->error_message;
    req.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kLearnReward);
    reply = client.call(req, 300s);
    ASSERT_TRUE(reply.has_value()) << "no reply to learn reward";
    ASSERT_TRUE(reply->success) << reply->error_message;
  }

  // 3. The planner flies the learned field from the tracker's beliefs.
  const std::size_t poses_before = rec_.with([&] { return rec_.poses.size(); });
  const std::size_t commands_before = command_count();
  start_planner("mode: dvpf\ninput: belief\n");
  ASSERT_TRUE(wait_until([&] { return command_count() > commands_before + 50; }, 60s))
      << "the planner sent no commands from the learned field";
  // 12 s of flight on the vehicle's clock (pose stamps), however long a loaded machine takes
  // to deliver them; the poses of those 12 s are the flight.
  const std::int64_t flight_start_ns = rec_.with([&] { return rec_.poses.back().header.stamp_ns; });
  constexpr std::int64_t kFlightNs = 12'000'000'000;
  ASSERT_TRUE(wait_until(
      [&] {
        return rec_.with(
            [&] { return rec_.poses.back().header.stamp_ns - flight_start_ns >= kFlightNs; });
      },
      60s))
      << "the vehicle's clock did not advance 12 s within 60 s";
  std::vector<Eigen::Vector3d> flown;
  rec_.with([&] {
    for (std::size_t i = poses_before; i < rec_.poses.size(); ++i) {
      if (rec_.poses[i].header.stamp_ns - flight_start_ns > kFlightNs) continue;
      const auto& p = rec_.poses[i];
      flown.emplace_back(p.x_m, p.y_m, p.z_m);
    }
  });
  ASSERT_GT(flown.size(), 500U);
  const auto [mean_m, max_m] = distance_to_path(flown, path);
  double travelled_m = 0.0;
  for (std::size_t i = 1; i < flown.size(); ++i) travelled_m += (flown[i] - flown[i - 1]).norm();
  // Progress along the demonstration (core::path_progress): the share of the demonstrated
  // path's arc length flown along it, in order and in its direction, within 0.3 m of it. The
  // demonstration is take-off, the way out to the circle and one lap; the learned flight
  // starts where it ended (on the circle), so what it can fly again is the lap: it has to fly
  // it in the demonstrated direction. A hovering vehicle, or one that circles the other way,
  // scores about nothing.
  std::vector<core::State4> flown4, path4;
  for (const auto& p : flown) flown4.emplace_back(p.x(), p.y(), p.z(), 0.0);
  for (const auto& p : path) path4.emplace_back(p.x(), p.y(), p.z(), 0.0);
  const double progress = core::path_progress(flown4, path4);
  const double path_m = core::path_arc_length(path4);
  std::cout << "[measured] learned-field flight: distance to the demonstrated path mean " << mean_m
            << " m, max " << max_m << " m over " << flown.size() << " poses; travelled "
            << travelled_m << " m; progress along the demonstration " << 100.0 * progress
            << " % of " << path_m << " m (" << progress * path_m << " m of the "
            << 2.0 * kPi * test_circle().radius_m << " m lap)\n";
  for (auto& n : nodes_) {
    if (n.get() != &expert) {
      EXPECT_TRUE(n->alive()) << n->name() << " died";
    }
  }
  // Stated bounds: the learned field keeps the vehicle near the demonstrated circle (0.8 m
  // radius, 0.15 m cells) and flies the demonstrated lap again (at ~1 m/s, 12 s is over two
  // laps of 5 m; progress saturates at the end of the demonstrated path).
  EXPECT_LT(mean_m, 0.35);
  EXPECT_LT(max_m, 1.0);
  EXPECT_GE(progress * path_m, kMinLapShare * 2.0 * kPi * test_circle().radius_m);
  stop_all();
}

// The kill -9 drill (issue 14, "kill -9 and restart of each node in turn"), on one host: the
// closed loop of the vehicle link, the belief tracker (waiting for a model: it tracks nothing
// without one), the planner (flying the learned field from the beliefs: it commands nothing
// without one) and the learner service (the latched model and field: a hand-made circle
// policy it republishes from its persist_dir at start). Each node in turn is killed with
// SIGKILL and, after an outage, started again with the same command line.
class RestartDrillTest : public ClosedLoopTest {
 protected:
  static constexpr auto kFlying = static_cast<std::uint8_t>(msg::VehicleMode::kFlying);
  static constexpr auto kHold = static_cast<std::uint8_t>(msg::VehicleMode::kHold);

  struct Figures {
    std::string node;
    double outage_s = 0.0;         ///< from the kill to the restart
    std::size_t others_beats = 0;  ///< fewest heartbeats another node sent during the outage
    double rejoin_s = 0.0;         ///< restart -> its first heartbeat
    double latched_s = -1.0;       ///< restart -> the latched model / field in use again
    double flying_s = 0.0;         ///< restart -> the vehicle link flies commands again
    double moving_s = 0.0;         ///< restart -> the vehicle moved 0.1 m along the field
    std::size_t holds_after = 0;   ///< failsafe holds after the restart (until it moved again)
  };

  std::size_t beats(const std::string& n) {
    return rec_.with([&] {
      const auto it = rec_.heartbeat_counts.find(n);
      return it == rec_.heartbeat_counts.end() ? std::size_t{0} : it->second;
    });
  }
  static std::size_t count_of(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  }
  static double since(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  }
  /// A status after index `status_from` says flying (on the planner's commands).
  bool flying_since(std::size_t status_from) {
    return rec_.with(
        [&] { return rec_.statuses.size() > status_from && rec_.statuses.back().mode == kFlying; });
  }
  /// The poses after index `pose_from` show the vehicle moving: over 0.1 m horizontally
  /// between the first of the last 100 of them (1 s at 100 Hz) and the last. The field flies at
  /// about 0.2-0.3 m/s; a holding vehicle moves a fraction of a millimetre.
  bool moving_since(std::size_t pose_from) {
    return rec_.with([&] {
      if (rec_.poses.size() < pose_from + 10) return false;
      const auto& a = rec_.poses[std::max(
          pose_from, rec_.poses.size() - std::min<std::size_t>(rec_.poses.size(), 100))];
      const auto& b = rec_.poses.back();
      return std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) > 0.1;
    });
  }
  /// The last status's mode, the last pose and the motion over the last 100 poses (for
  /// failure messages).
  std::string flight_state() {
    return rec_.with([&] {
      std::ostringstream o;
      o << "statuses " << rec_.statuses.size() << " (last mode "
        << (rec_.statuses.empty() ? -1 : int{rec_.statuses.back().mode}) << "), poses "
        << rec_.poses.size();
      if (rec_.poses.size() > 100) {
        const auto& a = rec_.poses[rec_.poses.size() - 100];
        const auto& b = rec_.poses.back();
        o << " (last at " << b.x_m << ", " << b.y_m << ", " << b.z_m << "; moved "
          << std::hypot(b.x_m - a.x_m, b.y_m - a.y_m) << " m in the last 100)";
      }
      o << ", commands " << rec_.commands.size();
      if (!rec_.commands.empty()) {
        const auto& c = rec_.commands.back();
        o << " (last " << c.vx_mps << ", " << c.vy_mps << ", " << c.vz_mps << ", "
          << c.yaw_rate_radps << ")";
      }
      return o.str();
    });
  }
  /// Statuses after index `from` that enter `mode` (the one before them in another mode).
  std::size_t entered_since(std::size_t from, std::uint8_t mode) {
    return rec_.with([&] {
      std::size_t n = 0;
      for (std::size_t i = std::max<std::size_t>(from, 1); i < rec_.statuses.size(); ++i) {
        n += rec_.statuses[i].mode == mode && rec_.statuses[i - 1].mode != mode ? 1 : 0;
      }
      return n;
    });
  }
  bool status_since(std::size_t from, std::uint8_t mode) {
    return rec_.with([&] {
      for (std::size_t i = from; i < rec_.statuses.size(); ++i) {
        if (rec_.statuses[i].mode == mode) return true;
      }
      return false;
    });
  }

  void run_drill(const std::string& label) {
    start_system();
    const auto persist = dir_ / "persist";
    testing::write_circle_policy(persist);
    // Holds while the loop is broken, never lands (a landing would need the operator's
    // re-launch): each outage shows as a hold, and the flight resumes on fresh commands.
    start_vehicle_link(
        "initial_pose: {x_m: 0.8, y_m: 0.0, z_m: 1.0, yaw_rad: 0.0}\n"
        "failsafe: {hold_after_s: 0.5, land_after_s: 600.0}\n");
    start_node("learner_service", DVPF_LEARNER_SERVICE_EXE,
               "output_dir: \"" + (dir_ / "learner").string() + "\"\npersist_dir: \"" +
                   persist.string() + "\"\n");
    start_tracker("wait_for_model: true\n");
    start_planner("mode: dvpf\ninput: belief\n");
    wait_for_heartbeats();
    ASSERT_TRUE(wait_until([&] { return flying_since(0) && moving_since(0); }, 60s))
        << "the loop does not fly the latched field: " << flight_state();

    const std::string kField = "policy field version", kModel = "transition model version";
    std::vector<Figures> figures;
    const std::vector<std::string> order{"planner", "belief_tracker", "learner_service",
                                         "vehicle_link"};
    for (const std::string& name : order) {
      SCOPED_TRACE("killed: " + name);
      std::map<std::string, std::size_t> before;
      for (auto& n : nodes_) before[n->name()] = beats(n->name());
      const std::size_t status_mark = rec_.with([&] { return rec_.statuses.size(); });
      const std::size_t commands_mark = command_count();
      const std::size_t fields_mark = count_of(node("planner")->log(), kField);
      const std::size_t models_mark = count_of(node("belief_tracker")->log(), kModel);
      Figures f;
      f.node = name;
      node(name)->kill_hard();
      const auto killed = Clock::now();
      // The outage: every other node runs on and beats (8 heartbeats each: 1.6 s at 5 Hz).
      const auto others_beat = [&](std::size_t k) {
        for (auto& n : nodes_) {
          if (n->name() != name && beats(n->name()) < before[n->name()] + k) return false;
        }
        return true;
      };
      ASSERT_TRUE(wait_until([&] { return others_beat(8); }, 20s))
          << "a node's heartbeats stopped while " << name << " was down";
      if (name == "planner" || name == "belief_tracker") {
        // No beliefs or no planner: no commands; the vehicle link's watchdog holds.
        ASSERT_TRUE(wait_until([&] { return status_since(status_mark, kHold); }, 10s))
            << "the vehicle link did not hold without commands";
      } else if (name == "learner_service") {
        // The latched model and field are in use: the loop flies on undisturbed.
        ASSERT_TRUE(wait_until([&] { return command_count() > commands_mark + 16; }, 10s))
            << "commands stopped while the learner service was down";
        EXPECT_FALSE(status_since(status_mark, kHold)) << "the flight was disturbed";
      } else {
        // No poses: the tracker and the planner wait, alive.
        const std::size_t poses = rec_.with([&] { return rec_.poses.size(); });
        ASSERT_TRUE(wait_until([&] { return others_beat(10); }, 20s));
        EXPECT_LT(rec_.with([&] { return rec_.poses.size(); }), poses + 5)
            << "poses without a link";
      }
      for (auto& n : nodes_) {
        if (n->name() != name) {
          ASSERT_TRUE(n->alive()) << n->name() << " died";
        }
      }
      f.others_beats = std::numeric_limits<std::size_t>::max();
      for (auto& n : nodes_) {
        if (n->name() != name)
          f.others_beats = std::min(f.others_beats, beats(n->name()) - before[n->name()]);
      }
      f.outage_s = since(killed);

      const std::size_t beats_mark = beats(name);
      const std::size_t status_mark2 = rec_.with([&] { return rec_.statuses.size(); });
      const std::size_t pose_mark2 = rec_.with([&] { return rec_.poses.size(); });
      NodeProcess& again = nodes_.restart(name, dir_ / (name + ".restarted.log"));
      const auto restarted = Clock::now();
      ASSERT_TRUE(wait_until([&] { return beats(name) > beats_mark; }, 30s))
          << name << " sent no heartbeat after its restart";
      f.rejoin_s = since(restarted);
      // The latched model and field reach the restarted node (the learner's: its republished
      // ones reach the tracker and the planner again).
      std::function<bool()> latched;
      if (name == "planner") {
        latched = [&] { return count_of(again.log(), kField) >= 1; };
      } else if (name == "belief_tracker") {
        latched = [&] { return count_of(again.log(), kModel) >= 1; };
      } else if (name == "learner_service") {
        latched = [&] {
          return count_of(node("planner")->log(), kField) > fields_mark &&
                 count_of(node("belief_tracker")->log(), kModel) > models_mark;
        };
      }
      if (latched) {
        ASSERT_TRUE(wait_until(latched, 30s)) << "the latched model / field was not re-delivered";
        f.latched_s = since(restarted);
      }
      ASSERT_TRUE(wait_until([&] { return flying_since(status_mark2); }, 30s))
          << "the vehicle link flies no commands after the restart of " << name << ": "
          << flight_state();
      f.flying_s = since(restarted);
      ASSERT_TRUE(wait_until([&] { return moving_since(pose_mark2); }, 30s))
          << "the vehicle does not move again after the restart of " << name << ": "
          << flight_state();
      f.moving_s = since(restarted);
      f.holds_after = entered_since(status_mark2, kHold);
      figures.push_back(f);
    }
    const double r =
        rec_.with([&] { return std::hypot(rec_.poses.back().x_m, rec_.poses.back().y_m); });
    for (const Figures& f : figures) {
      std::cout << "[measured] kill -9 drill (" << label << "): " << f.node << " down "
                << f.outage_s << " s (the others sent >= " << f.others_beats
                << " heartbeats each meanwhile); after its restart: heartbeat " << f.rejoin_s
                << " s, latched model/field in use "
                << (f.latched_s < 0.0 ? std::string("n/a") : std::to_string(f.latched_s) + " s")
                << ", flying commands again " << f.flying_s << " s, moved 0.1 m " << f.moving_s
                << " s; holds after it " << f.holds_after << "\n";
    }
    std::cout << "[measured] kill -9 drill (" << label << "): radius at the end " << r << " m\n";
    EXPECT_NEAR(r, 0.8, 0.35) << "not on the field's circle at the end";
    // Every failsafe of the drill was a hold, none a landing: one while the planner was down,
    // one while the tracker was, and any seen after a restart (on a loaded machine the planner
    // can pause its commands for 0.5 s while it builds a re-delivered field: the learner's
    // restart). The first vehicle link's log (it was killed) has them all, each logged once.
    std::size_t extra = 0;
    for (const Figures& f : figures) {
      if (f.node != "vehicle_link") extra += f.holds_after;
    }
    const std::string first_link = [&] {
      std::ifstream in(dir_ / "vehicle_link.log");
      std::stringstream t;
      t << in.rdbuf();
      return t.str();
    }();
    EXPECT_EQ(count_of(first_link, "failsafe: hold"), 2U + extra) << first_link;
    EXPECT_EQ(count_of(first_link, "failsafe: landing"), 0U);
    stop_all();
  }
};

// Tests the drill with every node on Cyclone DDS.
TEST_F(RestartDrillTest, KillNineAndRestartOfEachNodeInTurnCyclone) { run_drill("cyclonedds"); }

// Tests the drill with the planner and the learner service on Fast DDS, the vehicle link and
// the tracker on Cyclone DDS (fields, models, beliefs and commands cross vendors).
TEST_F(RestartDrillTest, KillNineAndRestartOfEachNodeInTurnMixed) {
  node_vendor_ = {{"planner", "fastdds"}, {"learner_service", "fastdds"}};
  run_drill("mixed");
}
#endif

}  // namespace
}  // namespace dvpf
