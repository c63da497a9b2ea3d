#include "dvpf/transport/inprocess.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "dvpf/testing/message_types.hpp"
#include "dvpf/testing/messages.hpp"
#include "dvpf/transport/service.hpp"

namespace dvpf::transport {
namespace {

using namespace std::chrono_literals;
using msg::PoseStamped;

class InProcessTest : public ::testing::Test {
 protected:
  // Each test gets its own domain, so tests never see each other's topics.
  static int next_domain() {
    static int d = 100;
    return d++;
  }
  std::unique_ptr<Participant> a_ = make_inprocess_participant(next_domain());
  std::unique_ptr<Participant> b_ = make_inprocess_participant(a_->domain_id());
};

// Tests that a published message arrives intact at a pull-mode subscriber of another participant.
TEST_F(InProcessTest, DeliversToPullSubscriber) {
  auto sub = b_->create_subscriber<PoseStamped>("pose", Qos::sensor());
  auto pub = a_->create_publisher<PoseStamped>("pose", Qos::sensor());
  EXPECT_EQ(pub->matched_subscribers(), 1);
  EXPECT_EQ(sub->matched_publishers(), 1);
  PoseStamped p;
  p.header.stamp_ns = 42;
  p.x_m = 1.5;
  EXPECT_TRUE(pub->publish(p));
  auto got = sub->wait_take(1s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(*got, p);
  EXPECT_FALSE(sub->take().has_value());
  EXPECT_EQ(sub->stats().received, 1U);
}

// Tests that wait_take returns nothing after the timeout when nobody publishes.
TEST_F(InProcessTest, WaitTakeTimesOut) {
  auto sub = b_->create_subscriber<PoseStamped>("pose", Qos::sensor());
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(sub->wait_take(20ms).has_value());
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 20ms);
}

// Tests that a sample published from another thread wakes a waiting subscriber.
TEST_F(InProcessTest, WaitTakeWakesOnPublishFromAnotherThread) {
  auto sub = b_->create_subscriber<PoseStamped>("pose", Qos::sensor());
  auto pub = a_->create_publisher<PoseStamped>("pose", Qos::sensor());
  std::thread t([&] {
    std::this_thread::sleep_for(10ms);
    pub->publish(PoseStamped{});
  });
  EXPECT_TRUE(sub->wait_take(5s).has_value());
  t.join();
}

// Tests that callback subscribers get each sample and that take() then returns nothing.
TEST_F(InProcessTest, CallbackReceivesEverySample) {
  int count = 0;
  SubscriberOptions<PoseStamped> opt;
  opt.on_message = [&](const PoseStamped& p) { count += static_cast<int>(p.x_m); };
  auto sub = b_->create_subscriber<PoseStamped>("pose", Qos::status(), opt);
  auto pub = a_->create_publisher<PoseStamped>("pose", Qos::status());
  for (int i = 1; i <= 3; ++i) {
    PoseStamped p;
    p.x_m = i;
    pub->publish(p);
  }
  EXPECT_EQ(count, 6);
  EXPECT_FALSE(sub->take().has_value());
}

// Tests that an exception thrown by a callback is caught and counted.
TEST_F(InProcessTest, ThrowingCallbackIsCounted) {
  SubscriberOptions<PoseStamped> opt;
  opt.on_message = [](const PoseStamped&) { throw std::runtime_error("boom"); };
  auto sub = b_->create_subscriber<PoseStamped>("pose", Qos::sensor(), opt);
  auto pub = a_->create_publisher<PoseStamped>("pose", Qos::sensor());
  pub->publish(PoseStamped{});
  EXPECT_EQ(sub->stats().callback_errors, 1U);
  EXPECT_NE(sub->stats().last_problem.find("boom"), std::string::npos);
}

// Tests that keep-last depth drops the oldest samples.
TEST_F(InProcessTest, KeepLastDropsOldest) {
  auto sub = b_->create_subscriber<PoseStamped>("pose", Qos::sensor(2));
  auto pub = a_->create_publisher<PoseStamped>("pose", Qos::sensor(2));
  for (int i = 0; i < 5; ++i) {
    PoseStamped p;
    p.x_m = i;
    pub->publish(p);
  }
  EXPECT_EQ(sub->take()->x_m, 3.0);
  EXPECT_EQ(sub->take()->x_m, 4.0);
  EXPECT_FALSE(sub->take().has_value());
}

// Tests that a latched (transient local) sample reaches a late subscriber, and only the last.
TEST_F(InProcessTest, LatchedModelReachesLateSubscriber) {
  auto pub = a_->create_publisher<msg::PolicyField>("policy", Qos::latched_model());
  msg::PolicyField f;
  f.values.assign(msg::cell_count(f.lattice), 0.5F);
  f.version = 1;
  pub->publish(f);
  f.version = 2;
  pub->publish(f);
  auto sub = b_->create_subscriber<msg::PolicyField>("policy", Qos::latched_model());
  auto got = sub->take();
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->version, 2U);
  EXPECT_FALSE(sub->take().has_value());
  // A volatile subscriber gets no history.
  auto vol = b_->create_subscriber<msg::PolicyField>("policy", Qos::status());
  EXPECT_FALSE(vol->take().has_value());
}

// Tests that an invalid sample (NaN) is counted, reported and not delivered, and that
// validation can be turned off.
TEST_F(InProcessTest, InvalidSampleIsRejectedAndCounted) {
  std::string reported;
  SubscriberOptions<PoseStamped> opt;
  opt.on_rejected = [&](const std::string& p) { reported = p; };
  auto sub = b_->create_subscriber<PoseStamped>("pose", Qos::sensor(), opt);
  SubscriberOptions<PoseStamped> raw_opt;
  raw_opt.validate = false;
  auto raw = b_->create_subscriber<PoseStamped>("pose", Qos::sensor(), raw_opt);
  auto pub = a_->create_publisher<PoseStamped>("pose", Qos::sensor());
  PoseStamped bad;
  bad.y_m = std::numeric_limits<double>::quiet_NaN();
  pub->publish(bad);
  EXPECT_FALSE(sub->take().has_value());
  EXPECT_EQ(sub->stats().rejected, 1U);
  EXPECT_NE(reported.find("PoseStamped.y_m"), std::string::npos) << reported;
  EXPECT_TRUE(raw->take().has_value());
  // A good sample after the bad one still arrives.
  pub->publish(PoseStamped{});
  EXPECT_TRUE(sub->take().has_value());
}

// Tests that a topic cannot be reused with another type.
TEST_F(InProcessTest, TopicTypeMismatchThrows) {
  auto pub = a_->create_publisher<PoseStamped>("t", Qos::sensor());
  EXPECT_THROW(b_->create_subscriber<msg::Heartbeat>("t", Qos::sensor()), TransportError);
}

// Tests that another domain id is isolated.
TEST_F(InProcessTest, DomainsAreIsolated) {
  auto other = make_inprocess_participant(a_->domain_id() + 1000);
  auto sub = other->create_subscriber<PoseStamped>("pose", Qos::sensor());
  auto pub = a_->create_publisher<PoseStamped>("pose", Qos::sensor());
  pub->publish(PoseStamped{});
  EXPECT_EQ(pub->matched_subscribers(), 0);
  EXPECT_FALSE(sub->take().has_value());
}

// Tests request/reply with correlation: the server thread answers, the client matches its id.
TEST_F(InProcessTest, RequestReplyRoundTrip) {
  ServiceServer<msg::LearnerRequest, msg::LearnerReply> server(*a_, "learner");
  ServiceClient<msg::LearnerRequest, msg::LearnerReply> client(*b_, "learner");
  ServiceClient<msg::LearnerRequest, msg::LearnerReply> other(*b_, "learner");
  std::thread t([&] {
    for (int i = 0; i < 2; ++i) {
      auto req = server.wait_request(5s);
      if (!req) return;
      msg::LearnerReply rep;
      rep.success = req->kind == 3;
      rep.result_path = req->output_dir;
      server.reply(*req, rep);
    }
  });
  msg::LearnerRequest r;
  r.kind = 3;
  r.output_dir = "/tmp/x";
  auto rep = client.call(r, 5s);
  ASSERT_TRUE(rep.has_value());
  EXPECT_TRUE(rep->success);
  EXPECT_EQ(rep->result_path, "/tmp/x");
  EXPECT_EQ(rep->correlation.client_id, client.client_id());
  EXPECT_EQ(rep->correlation.request_id, 1U);
  r.kind = 99;  // unknown kind: the server decides (here: success = false)
  auto rep2 = other.call(r, 5s);
  ASSERT_TRUE(rep2.has_value());
  EXPECT_FALSE(rep2->success);
  EXPECT_EQ(rep2->correlation.client_id, other.client_id());
  t.join();
}

// Tests that call() times out when no server exists.
TEST_F(InProcessTest, CallWithoutServerTimesOut) {
  ServiceClient<msg::LearnerRequest, msg::LearnerReply> client(*b_, "nobody");
  EXPECT_FALSE(client.call(msg::LearnerRequest{}, 20ms).has_value());
}

// Tests that every message type passes through the in-process bus intact.
template <class T>
class InProcessTypedTest : public InProcessTest {};
using AllTypes = msg::testing::MessageTopicTypes;
TYPED_TEST_SUITE(InProcessTypedTest, AllTypes);

TYPED_TEST(InProcessTypedTest, EveryTypeArrivesIntact) {
  SubscriberOptions<TypeParam> opt;
  opt.validate = false;  // random contents are not semantically valid
  auto sub = this->b_->template create_subscriber<TypeParam>("t", Qos::status(), opt);
  auto pub = this->a_->template create_publisher<TypeParam>("t", Qos::status());
  const TypeParam m = msg::testing::random_message<TypeParam>(7);
  pub->publish(m);
  auto got = sub->take();
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(msg::testing::first_difference(m, *got), "");
}

}  // namespace
}  // namespace dvpf::transport
