// dvpf_learner_service as a process over Cyclone DDS on a leased domain id: a client in this
// process sends requests, gets replies and progress, the latched field and heartbeats; SIGTERM
// stops the node cleanly (exit status 0).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "dvpf/learner/learner_service.hpp"
#include "dvpf/msg_codec/policy_field_codec.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/service.hpp"
#include "dvpf/transport/topics.hpp"
#include "test_util.hpp"

namespace dvpf::learner {
namespace {

// Tests the node over DDS: learn transition, learn reward, a bad request, heartbeats, SIGTERM.
TEST(LearnerServiceDdsTest, ServesRequestsOverCycloneAndExitsOnSigterm) {
  const transport::DomainLease lease;  // a domain id of its own on this host
  const std::string domain = lease.id_string();
  std::random_device rd;
  const auto dir =
      std::filesystem::temp_directory_path() / ("dvpf_svc_dds_" + std::to_string(rd()));
  std::filesystem::create_directories(dir);
  testing::write_circle_csv(dir / "circle.csv", 1200);
  testing::write_small_config(dir / "small.yaml", 2);
  std::ofstream(dir / "svc.yaml") << "node_name: learner_dds_test\nheartbeat_hz: 10\n"
                                     "config: small.yaml\noutput_dir: "
                                  << (dir / "out").string()
                                  << "\nreward: {epochs: 2}\nevaluate: {seeds: 1}\n";
  const std::string exe = DVPF_LEARNER_SERVICE_EXE;
  const std::string params = (dir / "svc.yaml").string();
  const std::string log = (dir / "node.log").string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stderr);
    execl(exe.c_str(), exe.c_str(), "--params", params.c_str(), "--dds", "cyclonedds",
          "--domain-id", domain.c_str(), "--log-level", "info", static_cast<char*>(nullptr));
    _exit(127);
  }
  {
    transport::ParticipantOptions o;
    o.vendor = transport::Vendor::kCycloneDds;
    o.domain_id = lease.id();
    auto participant = transport::make_participant(o);
    auto heartbeats =
        participant->create_subscriber<msg::Heartbeat>(topics::kHeartbeat, topics::heartbeat_qos());
    auto progress = participant->create_subscriber<msg::LearnerProgress>(
        transport::progress_topic(topics::kLearnerService), topics::learner_progress_qos());
    auto field =
        participant->create_subscriber<msg::PolicyField>(topics::kPolicyField, topics::model_qos());
    {
      transport::ServiceClient<msg::LearnerRequest, msg::LearnerReply> client(
          *participant, topics::kLearnerService);
      ASSERT_TRUE(client.wait_for_server(std::chrono::seconds(20)));
      progress->wait_for_publishers(1, std::chrono::seconds(5));
      msg::LearnerRequest req;
      req.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kLearnTransition);
      req.demonstration_files = {(dir / "circle.csv").string()};
      auto reply = client.call(req, std::chrono::seconds(60));
      ASSERT_TRUE(reply.has_value());
      EXPECT_TRUE(reply->success) << reply->error_message;
      req.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kLearnReward);
      reply = client.call(req, std::chrono::seconds(60));
      ASSERT_TRUE(reply.has_value());
      EXPECT_TRUE(reply->success) << reply->error_message;
      EXPECT_TRUE(std::filesystem::exists(reply->result_path));
      const auto f = field->wait_take(std::chrono::seconds(10));
      ASSERT_TRUE(f.has_value());
      EXPECT_EQ(msg_codec::decode_policy_field(*f).lattice.x.bins, 17);
      req.kind = 42;
      reply = client.call(req, std::chrono::seconds(20));
      ASSERT_TRUE(reply.has_value());
      EXPECT_FALSE(reply->success);
      EXPECT_EQ(reply->error_code, kBadRequest);
      int progress_count = 0;
      while (progress->take()) ++progress_count;
      EXPECT_GT(progress_count, 0);
      const auto hb = heartbeats->wait_take(std::chrono::seconds(5));
      ASSERT_TRUE(hb.has_value());
      EXPECT_EQ(hb->node_name, "learner_dds_test");
    }
    heartbeats.reset();
    progress.reset();
    field.reset();
  }
  ASSERT_EQ(kill(pid, SIGTERM), 0);
  int status = 0;
  for (int i = 0; i < 100 && waitpid(pid, &status, WNOHANG) == 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (waitpid(pid, &status, WNOHANG) == 0 && !WIFEXITED(status)) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    ADD_FAILURE() << "the node did not exit within 10 s of SIGTERM";
  }
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
}

}  // namespace
}  // namespace dvpf::learner
