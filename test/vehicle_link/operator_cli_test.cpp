// dvpf_operator against a running dvpf_vehicle_link (both installed executables as
// subprocesses), the link on Cyclone DDS and the tool on each vendor, on leased domain ids: a
// take-off from the floor, a refusal that names its reason, an emergency stop that drops the
// vehicle (seen in its poses), the latch, and the exit status when no vehicle link answers.
#include <chrono>
#include <fstream>
#include <mutex>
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

class OperatorCliTest : public ::testing::TestWithParam<transport::Vendor> {
 protected:
  void SetUp() override {
    dir_ = tmp_.path();
    const auto params = dir_ / "vehicle_link.yaml";
    std::ofstream(params) << "start: ground\ninitial_pose: {z_m: 0.0}\n"
                             "mocap: {dropout_probability: 0.0}\n";
    link_ = std::make_unique<NodeProcess>(
        "vehicle_link",
        std::vector<std::string>{DVPF_VEHICLE_LINK_EXE, "--dds", "cyclonedds", "--domain-id",
                                 lease_.id_string(), "--params", params.string()},
        dir_ / "vehicle_link.log");
    participant_ =
        transport::make_participant({transport::Vendor::kCycloneDds, lease_.id(), "observer"});
    transport::SubscriberOptions<msg::PoseStamped> po;
    po.on_message = [this](const msg::PoseStamped& m) {
      std::lock_guard lock(mutex_);
      z_m_ = m.z_m;
      ++poses_;
    };
    pose_sub_ =
        participant_->create_subscriber<msg::PoseStamped>(topics::kPose, topics::pose_qos(), po);
    ASSERT_TRUE(wait_until([&] { return poses() > 20; }, 30s)) << "no poses from the link";
  }
  void TearDown() override {
    if (link_ && link_->alive()) link_->stop(10s);
    if (HasFailure() && link_) std::cerr << "---- vehicle link ----\n" << link_->log() << "\n";
    pose_sub_.reset();
    participant_.reset();
    if (HasFailure()) tmp_.keep();  // the logs stay for the reader
  }
  std::size_t poses() {
    std::lock_guard lock(mutex_);
    return poses_;
  }
  double z() {
    std::lock_guard lock(mutex_);
    return z_m_;
  }
  /// Runs `dvpf_operator args...` on the case's vendor: exit status and output.
  std::pair<int, std::string> op(std::vector<std::string> args, const std::string& domain = "") {
    std::vector<std::string> argv{DVPF_OPERATOR_EXE};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--dds", transport::to_string(GetParam()), "--domain-id",
                             domain.empty() ? lease_.id_string() : domain, "--operator", "test"});
    const auto log = dir_ / ("op_" + std::to_string(++runs_) + ".log");
    NodeProcess p("dvpf_operator", argv, log);
    const int status = p.stop(60s, 0);  // signal 0: wait for the exit
    if (status == -1) std::cerr << "dvpf_operator hung; its threads:\n" << p.stacks() << "\n";
    return {status, p.log()};
  }

  transport::DomainLease lease_;  // first: taken before the nodes start, given back last
  dvpf::testing::TempDir tmp_{"dvpf_operator_cli"};  // kept when the test fails
  std::filesystem::path dir_;
  std::unique_ptr<NodeProcess> link_;
  std::unique_ptr<transport::Participant> participant_;
  std::unique_ptr<transport::Subscriber<msg::PoseStamped>> pose_sub_;
  std::mutex mutex_;
  double z_m_ = 0.0;
  std::size_t poses_ = 0;
  int runs_ = 0;
};

TEST_P(OperatorCliTest, TakeOffRefusalEmergencyStopAndNoAnswer) {
  ASSERT_LT(z(), 0.2);
  auto [status, out] = op({"--command", "takeoff", "--height-m", "1.0"});
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("accepted: takeoff: taking off to 1 m"), std::string::npos) << out;
  ASSERT_TRUE(wait_until([&] { return z() > 0.9; }, 30s)) << "z " << z();

  std::tie(status, out) = op({"--command", "disarm"});
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("REFUSED: disarm: airborne"), std::string::npos) << out;

  std::tie(status, out) = op({"--command", "estop"});
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("EMERGENCY STOP"), std::string::npos) << out;
  EXPECT_NE(out.find("(vehicle mode error)"), std::string::npos) << out;
  // On the floor (z = 0; mocap noise 0.3 mm): a vehicle still falling is airborne.
  ASSERT_TRUE(wait_until([&] { return z() < 0.005; }, 30s)) << "z " << z();

  std::tie(status, out) = op({"--command", "takeoff", "--height-m", "1.0"});
  EXPECT_EQ(status, 1) << out;
  EXPECT_NE(out.find("arm first"), std::string::npos) << out;

  // Nobody on this domain: exit 3 after the timeout.
  transport::DomainLease empty;
  std::tie(status, out) = op({"--command", "hold", "--timeout-s", "2"}, empty.id_string());
  EXPECT_EQ(status, 3) << out;
  EXPECT_NE(out.find("no vehicle link answered"), std::string::npos) << out;
  EXPECT_NE(link_->log().find("operator command 'emergency stop' from test"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Tools, OperatorCliTest,
                         ::testing::Values(transport::Vendor::kCycloneDds,
                                           transport::Vendor::kFastDds),
                         [](const auto& p) { return transport::to_string(p.param); });

}  // namespace
}  // namespace dvpf
