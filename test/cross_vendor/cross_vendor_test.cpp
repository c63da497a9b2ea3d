// Cross-vendor integration: a Cyclone DDS participant and a Fast DDS participant (same
// process, real UDP loopback, separate DDS stacks) exchange every message type, a
// multi-megabyte latched policy field, request/reply with progress, and bad messages.
// Every test waits on conditions with timeouts and uses its own domain id (a DomainLease).
#include <gtest/gtest.h>

#include <chrono>
#include <limits>
#include <string>
#include <thread>

#include "dvpf/testing/message_types.hpp"
#include "dvpf/testing/messages.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/factory.hpp"
#include "dvpf/transport/service.hpp"

namespace dvpf::transport {
namespace {

using namespace std::chrono_literals;

constexpr Duration kMatchTimeout = 20s;
constexpr Duration kReceiveTimeout = 20s;

struct Direction {
  Vendor from;
  Vendor to;
  int index;  // 0 or 1, part of the domain id
};
const Direction kCycloneToFast{Vendor::kCycloneDds, Vendor::kFastDds, 0};
const Direction kFastToCyclone{Vendor::kFastDds, Vendor::kCycloneDds, 1};

std::string name_of(const Direction& d) {
  return std::string(to_string(d.from)) + "_to_" + to_string(d.to);
}

std::unique_ptr<Participant> participant(Vendor v, int domain, const std::string& name) {
  return make_participant(ParticipantOptions{v, domain, name});
}

// ------------------------------------------------------------------ every type, both ways

template <class T>
class CrossVendorTypedTest : public ::testing::Test {};
using AllTypes = msg::testing::MessageTopicTypes;
TYPED_TEST_SUITE(CrossVendorTypedTest, AllTypes);

template <class T>
void exchange_intact(const Direction& dir) {
  const DomainLease lease;  // a domain id of its own on this host
  const int domain = lease.id();
  SCOPED_TRACE(name_of(dir) + " domain " + std::to_string(domain));
  auto pub_p = participant(dir.from, domain, "pub");
  auto sub_p = participant(dir.to, domain, "sub");
  SubscriberOptions<T> opt;
  opt.validate = false;  // random field values are not semantically valid
  auto sub = sub_p->create_subscriber<T>("dvpf/it/sample", Qos::status(10), opt);
  auto pub = pub_p->create_publisher<T>("dvpf/it/sample", Qos::status(10));
  ASSERT_TRUE(pub->wait_for_subscribers(1, kMatchTimeout));
  ASSERT_TRUE(sub->wait_for_publishers(1, kMatchTimeout));
  for (std::size_t len : {std::size_t{0}, std::size_t{3}, std::size_t{40}}) {
    const T sent = msg::testing::random_message<T>(1000 + len, len);
    ASSERT_TRUE(pub->publish(sent));
    auto got = sub->wait_take(kReceiveTimeout);
    ASSERT_TRUE(got.has_value()) << "sequence length " << len;
    EXPECT_EQ(msg::testing::first_difference(sent, *got), "") << "sequence length " << len;
  }
}

// Tests that every message type crosses from Cyclone DDS to Fast DDS with every field intact.
TYPED_TEST(CrossVendorTypedTest, CycloneToFastDdsIntact) {
  exchange_intact<TypeParam>(kCycloneToFast);
}

// Tests that every message type crosses from Fast DDS to Cyclone DDS with every field intact.
TYPED_TEST(CrossVendorTypedTest, FastDdsToCycloneIntact) {
  exchange_intact<TypeParam>(kFastToCyclone);
}

// ------------------------------------------------------------------ per direction

class CrossVendorTest : public ::testing::TestWithParam<Direction> {};

msg::PolicyField big_policy_field() {
  msg::PolicyField f;
  f.header.stamp_ns = 123456789;
  f.header.frame_id = "world";
  f.lattice = {-2.5, 2.5, 34, -2.5, 2.5, 34, 0.0, 2.0, 14, 16};  // the default DVPF lattice
  f.version = 7;
  f.values_per_cell = 8;
  f.values.resize(msg::cell_count(f.lattice) * f.values_per_cell);
  for (std::size_t i = 0; i < f.values.size(); ++i) {
    f.values[i] = static_cast<float>(i % 10007) * 0.25F - 1000.0F;
  }
  return f;
}

// Tests that an 8 MB latched policy field published BEFORE the other vendor's subscriber
// exists reaches it intact (transient local + the large-message settings), validation on.
TEST_P(CrossVendorTest, LatchedMultiMegabytePolicyFieldReachesLateSubscriber) {
  const Direction dir = GetParam();
  const DomainLease lease;  // a domain id of its own on this host
  const int domain = lease.id();
  auto pub_p = participant(dir.from, domain, "learner");
  auto sub_p = participant(dir.to, domain, "planner");
  const msg::PolicyField sent = big_policy_field();
  ASSERT_GT(sent.values.size() * sizeof(float), std::size_t{8000000});  // 8.3 MB
  auto pub = pub_p->create_publisher<msg::PolicyField>("dvpf/policy_field", Qos::latched_model());
  ASSERT_TRUE(pub->publish(sent));
  auto sub = sub_p->create_subscriber<msg::PolicyField>("dvpf/policy_field", Qos::latched_model());
  auto got = sub->wait_take(kReceiveTimeout);
  ASSERT_TRUE(got.has_value()) << "stats: rejected " << sub->stats().rejected << " "
                               << sub->stats().last_problem;
  EXPECT_EQ(msg::testing::first_difference(sent, *got), "");
  EXPECT_EQ(sub->stats().rejected, 0U);
}

// Tests that several multi-megabyte samples in a row all arrive (reliable, transient local,
// keep last 4). With a VOLATILE reader, a Cyclone reader drops the first fragmented sample of
// a just-matched Fast DDS writer in most runs (and never repairs it): large samples that must
// arrive go latched / transient local.
TEST_P(CrossVendorTest, MultiMegabyteStreamAllDelivered) {
  const Direction dir = GetParam();
  const DomainLease lease;  // a domain id of its own on this host
  const int domain = lease.id();
  auto pub_p = participant(dir.from, domain, "pub");
  auto sub_p = participant(dir.to, domain, "sub");
  const Qos qos{Reliability::kReliable, Durability::kTransientLocal, 4, Duration::zero()};
  auto sub = sub_p->create_subscriber<msg::PolicyField>("dvpf/it/big", qos);
  auto pub = pub_p->create_publisher<msg::PolicyField>("dvpf/it/big", qos);
  ASSERT_TRUE(pub->wait_for_subscribers(1, kMatchTimeout));
  ASSERT_TRUE(sub->wait_for_publishers(1, kMatchTimeout));
  msg::PolicyField f = big_policy_field();
  for (std::uint64_t v = 1; v <= 3; ++v) {
    f.version = v;
    ASSERT_TRUE(pub->publish(f));
    auto got = sub->wait_take(kReceiveTimeout);
    ASSERT_TRUE(got.has_value()) << "version " << v;
    EXPECT_EQ(got->version, v);
    EXPECT_EQ(got->values, f.values);
  }
}

// Tests a best-effort sensor stream (pose): keep publishing until one arrives.
TEST_P(CrossVendorTest, BestEffortSensorPoseArrives) {
  const Direction dir = GetParam();
  const DomainLease lease;  // a domain id of its own on this host
  const int domain = lease.id();
  auto pub_p = participant(dir.from, domain, "vehicle");
  auto sub_p = participant(dir.to, domain, "tracker");
  auto sub = sub_p->create_subscriber<msg::PoseStamped>("dvpf/pose", Qos::sensor());
  auto pub = pub_p->create_publisher<msg::PoseStamped>("dvpf/pose", Qos::sensor());
  ASSERT_TRUE(sub->wait_for_publishers(1, kMatchTimeout));
  msg::PoseStamped p;
  p.x_m = 1.25;
  std::optional<msg::PoseStamped> got;
  const auto deadline = std::chrono::steady_clock::now() + kReceiveTimeout;
  while (!got && std::chrono::steady_clock::now() < deadline) {
    pub->publish(p);
    got = sub->wait_take(20ms);
  }
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->x_m, 1.25);
}

// Tests request/reply with progress across vendors: the server (one vendor) answers a known
// request with progress then a reply, and an unknown request kind with an error reply; two
// clients (other vendor) each get only their own replies.
TEST_P(CrossVendorTest, RequestReplyWithProgress) {
  const Direction dir = GetParam();
  const DomainLease lease;  // a domain id of its own on this host
  const int domain = lease.id();
  auto server_p = participant(dir.from, domain, "learner");
  auto client_p = participant(dir.to, domain, "client");
  const std::string service = "dvpf/learner";
  using Server = ServiceServer<msg::LearnerRequest, msg::LearnerReply>;
  using Client = ServiceClient<msg::LearnerRequest, msg::LearnerReply>;
  Server server(*server_p, service);
  auto progress_pub =
      server_p->create_publisher<msg::LearnerProgress>(progress_topic(service), Qos::status(50));
  Client client(*client_p, service);
  Client other(*client_p, service);
  auto progress_sub =
      client_p->create_subscriber<msg::LearnerProgress>(progress_topic(service), Qos::status(50));
  ASSERT_TRUE(progress_pub->wait_for_subscribers(1, kMatchTimeout));
  ASSERT_TRUE(progress_sub->wait_for_publishers(1, kMatchTimeout));

  std::thread worker([&] {
    for (int handled = 0; handled < 2;) {
      auto req = server.wait_request(kReceiveTimeout);
      if (!req) return;
      ++handled;
      msg::LearnerReply rep;
      if (req->kind == static_cast<std::uint8_t>(msg::LearnerRequestKind::kPlan)) {
        msg::LearnerProgress pr;
        pr.correlation = req->correlation;
        pr.fraction = 0.5F;
        pr.stage = "value iteration";
        progress_pub->publish(pr);
        rep.success = true;
        rep.metrics = {{"iterations", 12.0}, {"residual", 1e-6}};
        rep.result_path = req->output_dir + "/policy.bin";
      } else {
        rep.success = false;
        rep.error_code = 22;
        rep.error_message = "unknown request kind " + std::to_string(int{req->kind});
      }
      server.reply(*req, rep);
    }
  });

  msg::LearnerRequest plan;
  plan.kind = static_cast<std::uint8_t>(msg::LearnerRequestKind::kPlan);
  plan.output_dir = "/tmp/dvpf";
  plan.demonstration_files = {"/data/a.bag", "/data/b.bag"};
  plan.parameters = {{"gamma", "0.95"}};
  auto rep = client.call(plan, kReceiveTimeout);
  ASSERT_TRUE(rep.has_value());
  EXPECT_TRUE(rep->success);
  EXPECT_EQ(rep->correlation.client_id, client.client_id());
  EXPECT_EQ(rep->result_path, "/tmp/dvpf/policy.bin");
  ASSERT_EQ(rep->metrics.size(), 2U);
  auto pr = progress_sub->wait_take(kReceiveTimeout);
  ASSERT_TRUE(pr.has_value());
  EXPECT_EQ(pr->correlation, rep->correlation);
  EXPECT_EQ(pr->stage, "value iteration");

  msg::LearnerRequest unknown;
  unknown.kind = 99;
  auto err = other.call(unknown, kReceiveTimeout);
  ASSERT_TRUE(err.has_value());
  EXPECT_FALSE(err->success);
  EXPECT_EQ(err->error_code, 22);
  EXPECT_EQ(err->correlation.client_id, other.client_id());
  worker.join();
  // The first client never saw the other client's reply.
  EXPECT_FALSE(client.wait_reply(1, 10ms).has_value());
}

// Tests that NaN fields and inconsistent sequence lengths sent by one vendor are counted and
// dropped by the other vendor's subscriber, which keeps working.
TEST_P(CrossVendorTest, BadMessagesAreCountedAndSurvived) {
  const Direction dir = GetParam();
  const DomainLease lease;  // a domain id of its own on this host
  const int domain = lease.id();
  auto pub_p = participant(dir.from, domain, "bad");
  auto sub_p = participant(dir.to, domain, "good");
  std::atomic<int> reported{0};
  SubscriberOptions<msg::SparseBelief> opt;
  opt.on_rejected = [&](const std::string&) { ++reported; };
  auto belief_sub = sub_p->create_subscriber<msg::SparseBelief>("dvpf/belief", Qos::status(), opt);
  auto pose_sub = sub_p->create_subscriber<msg::PoseStamped>("dvpf/pose", Qos::status());
  auto belief_pub = pub_p->create_publisher<msg::SparseBelief>("dvpf/belief", Qos::status());
  auto pose_pub = pub_p->create_publisher<msg::PoseStamped>("dvpf/pose", Qos::status());
  // Both ends must have matched: a volatile reader that has not yet discovered the writer
  // drops its samples.
  ASSERT_TRUE(belief_pub->wait_for_subscribers(1, kMatchTimeout));
  ASSERT_TRUE(pose_pub->wait_for_subscribers(1, kMatchTimeout));
  ASSERT_TRUE(belief_sub->wait_for_publishers(1, kMatchTimeout));
  ASSERT_TRUE(pose_sub->wait_for_publishers(1, kMatchTimeout));

  msg::PoseStamped nan_pose;
  nan_pose.z_m = std::numeric_limits<double>::quiet_NaN();
  msg::SparseBelief bad;
  bad.lattice = {-1, 1, 4, -1, 1, 4, 0, 1, 2, 4};
  bad.indices = {1, 2, 3};
  bad.probabilities = {0.5, 0.5};  // one short
  msg::SparseBelief good = bad;
  good.probabilities = {0.25, 0.25, 0.5};
  ASSERT_TRUE(pose_pub->publish(nan_pose));
  ASSERT_TRUE(belief_pub->publish(bad));
  ASSERT_TRUE(pose_pub->publish(msg::PoseStamped{}));
  ASSERT_TRUE(belief_pub->publish(good));

  auto pose = pose_sub->wait_take(kReceiveTimeout);
  ASSERT_TRUE(pose.has_value());
  EXPECT_EQ(pose->z_m, 0.0);
  auto belief = belief_sub->wait_take(kReceiveTimeout);
  ASSERT_TRUE(belief.has_value());
  EXPECT_EQ(belief->probabilities.size(), 3U);
  EXPECT_EQ(pose_sub->stats().rejected, 1U);
  EXPECT_NE(pose_sub->stats().last_problem.find("PoseStamped.z_m"), std::string::npos);
  EXPECT_EQ(belief_sub->stats().rejected, 1U);
  EXPECT_NE(belief_sub->stats().last_problem.find("indices.size() = 3"), std::string::npos)
      << belief_sub->stats().last_problem;
  EXPECT_EQ(reported.load(), 1);
}

// Tests that a command subscriber counts missed deadlines when the other vendor's publisher
// stops (command QoS: reliable, keep last 1, 50 ms deadline).
TEST_P(CrossVendorTest, CommandDeadlineMissIsCounted) {
  const Direction dir = GetParam();
  if (dir.from == Vendor::kFastDds) {
    // Measured: a Cyclone DDS 0.10.2 reader never raises requested-deadline-missed for a
    // Fast DDS 2.9.1 writer (Cyclone <-> Cyclone and Cyclone -> Fast DDS do). Nodes must
    // time out commands with their own clock, not rely on deadline events.
    GTEST_SKIP() << "Cyclone reader reports no deadline misses for a Fast DDS writer";
  }
  const DomainLease lease;  // a domain id of its own on this host
  const int domain = lease.id();
  auto pub_p = participant(dir.from, domain, "planner");
  auto sub_p = participant(dir.to, domain, "vehicle");
  const Qos qos = Qos::command(50ms);
  auto sub = sub_p->create_subscriber<msg::VelocityCommand>("dvpf/cmd_vel", qos);
  auto pub = pub_p->create_publisher<msg::VelocityCommand>("dvpf/cmd_vel", qos);
  ASSERT_TRUE(pub->wait_for_subscribers(1, kMatchTimeout));
  ASSERT_TRUE(sub->wait_for_publishers(1, kMatchTimeout));
  msg::VelocityCommand c;
  c.vx_mps = 0.5;
  ASSERT_TRUE(pub->publish(c));
  auto got = sub->wait_take(kReceiveTimeout);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->vx_mps, 0.5);
  const auto deadline = std::chrono::steady_clock::now() + kReceiveTimeout;
  while (sub->stats().deadline_missed == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_GT(sub->stats().deadline_missed, 0U);
}

INSTANTIATE_TEST_SUITE_P(Directions, CrossVendorTest,
                         ::testing::Values(kCycloneToFast, kFastToCyclone),
                         [](const auto& param_info) { return name_of(param_info.param); });

}  // namespace
}  // namespace dvpf::transport
