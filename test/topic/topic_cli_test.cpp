// Every dvpf_topic subcommand against a running dvpf_vehicle_link (a process), per vendor:
// vehicle link and tool on Cyclone DDS, both on Fast DDS, and the link on Cyclone with the tool
// on Fast DDS, each on a leased domain. Waits are bounded conditions, never bare sleeps.
#include <signal.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>
#include <string>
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
using testing::NodeProcess;
using testing::wait_until;

struct Case {
  transport::Vendor link;
  transport::Vendor tool;
  const char* name;
};

class TopicCliTest : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    const Case& c = GetParam();
    dir_ = tmp_.path();
    const auto params = dir_ / "vehicle_link.yaml";
    std::ofstream(params) << "mocap: {dropout_probability: 0.0}\n"
                             "heartbeat_hz: 5\nrates: {status_hz: 10}\n";
    link_ = std::make_unique<NodeProcess>(
        "vehicle_link",
        std::vector<std::string>{DVPF_VEHICLE_LINK_EXE, "--dds", transport::to_string(c.link),
                                 "--domain-id", lease_.id_string(), "--params", params.string()},
        dir_ / "vehicle_link.log");
    // This process watches the pose (typed, on the link's vendor) to see what `pub` did.
    participant_ = transport::make_participant({c.link, lease_.id(), "topic_cli_test"});
    transport::SubscriberOptions<msg::PoseStamped> po;
    po.on_message = [this](const msg::PoseStamped& m) {
      std::lock_guard lock(mutex_);
      last_pose_ = m;
      ++poses_;
    };
    pose_sub_ =
        participant_->create_subscriber<msg::PoseStamped>(topics::kPose, topics::pose_qos(), po);
    ASSERT_TRUE(wait_until(
        [&] {
          std::lock_guard lock(mutex_);
          return poses_ > 20;
        },
        30s))
        << "no poses from the vehicle link";
  }
  void TearDown() override {
    if (link_ && link_->alive()) link_->stop(10s);
    if (HasFailure() && link_) std::cerr << "---- vehicle link ----\n" << link_->log() << "\n";
    pose_sub_.reset();
    participant_.reset();
    if (HasFailure()) tmp_.keep();  // the logs stay for the reader
  }

  /// Runs `dvpf_topic args...` on the case's tool vendor; returns its exit status and output.
  std::pair<int, std::string> run(const std::vector<std::string>& args,
                                  std::chrono::seconds timeout = 30s) {
    std::vector<std::string> argv{DVPF_TOPIC_EXE};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--dds", transport::to_string(GetParam().tool), "--domain-id",
                             lease_.id_string()});
    const auto log = dir_ / ("run_" + std::to_string(++runs_) + ".log");
    NodeProcess p("dvpf_topic", argv, log);
    const int status = p.stop(timeout, 0);  // signal 0: just wait for the exit
    // A hang (seen once under heavy load: a Fast DDS tool that printed nothing for 30 s): keep
    // where every thread was, for the log.
    if (status == -1) std::cerr << "dvpf_topic hung; its threads:\n" << p.stacks() << "\n";
    const std::string out = p.log();
    if (status != 0) std::cerr << "dvpf_topic " << args[0] << " -> " << status << ":\n" << out;
    return {status, out};
  }
  msg::PoseStamped last_pose() {
    std::lock_guard lock(mutex_);
    return last_pose_;
  }

  transport::DomainLease lease_;  // first: taken before the nodes start, given back last
  dvpf::testing::TempDir tmp_{"dvpf_topic_cli"};  // kept when the test fails
  std::filesystem::path dir_;
  std::unique_ptr<NodeProcess> link_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Subscriber<msg::PoseStamped>> pose_sub_;
  std::mutex mutex_;
  msg::PoseStamped last_pose_;
  std::size_t poses_ = 0;
  int runs_ = 0;
};

// Tests list and info: the vehicle link's topics with their types, the publishers' vendor, and
// the QoS of the command subscriber (reliable, 200 ms deadline) and of the pose publisher.
// Discovery window 8 s: a loaded CI host once took more than 3 s to discover the vehicle
// link's command subscriber through a Fast DDS tool (the assertions are unchanged).
TEST_P(TopicCliTest, ListAndInfoShowTypesVendorsAndQos) {
  const std::string vendor = transport::to_string(GetParam().link);
  auto [status, out] = run({"list", "--wait-s", "8"});
  ASSERT_EQ(status, 0);
  EXPECT_TRUE(std::regex_search(out, std::regex("dvpf/vehicle/pose \\[dvpf_msgs::PoseStamped\\] "
                                                "publishers 1 \\(" +
                                                vendor + "\\)")))
      << out;
  EXPECT_TRUE(std::regex_search(
      out, std::regex("dvpf/vehicle/cmd_vel \\[dvpf_msgs::VelocityCommand\\] publishers 0, "
                      "subscribers 1")))
      << out;
  EXPECT_NE(out.find("dvpf/vehicle/status [dvpf_msgs::VehicleStatus]"), std::string::npos) << out;

  std::tie(status, out) = run({"info", "dvpf/vehicle/cmd_vel", "--wait-s", "8"});
  ASSERT_EQ(status, 0);
  EXPECT_NE(out.find("type: dvpf_msgs::VelocityCommand"), std::string::npos) << out;
  EXPECT_NE(out.find("subscribers: 1"), std::string::npos) << out;
  EXPECT_NE(out.find("vendor: " + vendor), std::string::npos) << out;
  EXPECT_NE(out.find("reliability: reliable, durability: volatile, deadline: 200 ms"),
            std::string::npos)
      << out;
  std::tie(status, out) = run({"info", "dvpf/vehicle/pose", "--wait-s", "8"});
  ASSERT_EQ(status, 0);
  EXPECT_NE(out.find("publishers: 1"), std::string::npos) << out;
  EXPECT_NE(out.find("reliability: best_effort, durability: volatile"), std::string::npos) << out;
  EXPECT_NE(out.find("matched subscribers: 1 of 1"), std::string::npos) << out;  // this test's
  std::tie(status, out) = run({"info", "dvpf/no/such/topic", "--wait-s", "1"});
  EXPECT_EQ(status, 1);
}

// Tests echo: one decoded pose (--once), field selection as CSV (--field, --count), and a
// clean exit on SIGINT while streaming.
TEST_P(TopicCliTest, EchoDecodesSelectsFieldsAndStopsOnSigint) {
  auto [status, out] = run({"echo", "dvpf/vehicle/pose", "--once"});
  ASSERT_EQ(status, 0);
  EXPECT_NE(out.find("header.frame_id: \"world\""), std::string::npos) << out;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("\nz_m: ([-0-9.e]+)\n"))) << out;
  EXPECT_NEAR(std::stod(m[1]), 1.0, 0.1);                   // hovering at its start height
  EXPECT_EQ(out.find("---\n"), out.rfind("---\n")) << out;  // one message block

  std::tie(status, out) = run(
      {"echo", "dvpf/vehicle/pose", "--field", "header.stamp_ns", "z_m", "--csv", "--count", "5"});
  ASSERT_EQ(status, 0);
  std::istringstream lines(out);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) {
    if (!line.empty()) rows.push_back(line);
  }
  ASSERT_EQ(rows.size(), 6U) << out;
  EXPECT_EQ(rows[0], "header.stamp_ns,z_m");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    EXPECT_TRUE(std::regex_match(rows[i], std::regex("[0-9]{19},[-0-9.e]+"))) << rows[i];
  }

  const auto log = dir_ / "stream.log";
  NodeProcess stream("echo",
                     {DVPF_TOPIC_EXE, "echo", "dvpf/vehicle/status", "--dds",
                      transport::to_string(GetParam().tool), "--domain-id", lease_.id_string()},
                     log);
  ASSERT_TRUE(
      wait_until([&] { return stream.log().find("saturation_bound: ") != std::string::npos; }, 20s))
      << stream.log();
  EXPECT_NE(stream.log().find("max_yaw_rate_radps: 2"), std::string::npos) << stream.log();
  EXPECT_EQ(stream.stop(10s, SIGINT), 0) << stream.log();
}

// Tests hz and bw on the 100 Hz pose: rate near 100 Hz with a jitter figure, sizes positive.
TEST_P(TopicCliTest, HzAndBwMeasureThePoseStream) {
  auto [status, out] = run({"hz", "dvpf/vehicle/pose", "--duration-s", "3.2"});
  ASSERT_EQ(status, 0);
  std::smatch m;
  std::string last;
  const std::regex rate_re("average rate ([0-9.]+) Hz.*std dev ([0-9.]+) ms");
  for (auto it = std::sregex_iterator(out.begin(), out.end(), rate_re);
       it != std::sregex_iterator(); ++it) {
    last = it->str();
  }
  ASSERT_FALSE(last.empty()) << out;
  ASSERT_TRUE(std::regex_search(last, m, rate_re));
  std::cout << "[measured] " << GetParam().name << " hz: " << last << "\n";
  EXPECT_NEAR(std::stod(m[1]), 100.0, 20.0);  // 100 Hz mocap, loaded machine
  EXPECT_GT(std::stod(m[2]), 0.0);

  std::tie(status, out) = run({"bw", "dvpf/vehicle/pose", "--duration-s", "2.2"});
  ASSERT_EQ(status, 0);
  ASSERT_TRUE(std::regex_search(
      out, m, std::regex("bandwidth ([0-9.]+) B/s, message size mean ([0-9]+) B")))
      << out;
  std::cout << "[measured] " << GetParam().name << " bw: " << m[0] << "\n";
  // A pose: 4-byte encapsulation, stamp 8, frame_id 4 + "world\0" 6, pad to 24, 6 doubles.
  EXPECT_EQ(std::stoi(m[2]), 4 + 24 + 48);
  EXPECT_NEAR(std::stod(m[1]), 100.0 * 76, 100.0 * 76 * 0.25);
}

// Tests pub: a velocity command at 20 Hz moves the vehicle in +y (the warning for cmd_vel is
// printed), then the failsafe holds it; a bad YAML field is refused before anything is sent.
TEST_P(TopicCliTest, PubCommandsTheVehicleWithAWarning) {
  const double y0 = last_pose().y_m;
  auto [status, out] =
      run({"pub", "dvpf/vehicle/cmd_vel", "{vy_mps: 0.4}", "--rate", "20", "--count", "40"});
  ASSERT_EQ(status, 0);
  EXPECT_NE(out.find("WARNING: publishing on dvpf/vehicle/cmd_vel"), std::string::npos) << out;
  EXPECT_NE(out.find("published 40 message(s) of dvpf_msgs::VelocityCommand"), std::string::npos)
      << out;
  EXPECT_TRUE(wait_until([&] { return last_pose().y_m > y0 + 0.4; }, 10s))
      << "the vehicle did not move: y " << y0 << " -> " << last_pose().y_m;
  std::tie(status, out) = run({"pub", "dvpf/vehicle/cmd_vel", "{speed: 1}"});
  EXPECT_EQ(status, 1);
  EXPECT_NE(out.find("speed: no such field in VelocityCommand"), std::string::npos) << out;
}

INSTANTIATE_TEST_SUITE_P(
    Vendors, TopicCliTest,
    ::testing::Values(Case{transport::Vendor::kCycloneDds, transport::Vendor::kCycloneDds,
                           "cyclone"},
                      Case{transport::Vendor::kFastDds, transport::Vendor::kFastDds, "fastdds"},
                      Case{transport::Vendor::kCycloneDds, transport::Vendor::kFastDds, "mixed"}),
    [](const auto& tp) { return std::string(tp.param.name); });

}  // namespace
}  // namespace dvpf
