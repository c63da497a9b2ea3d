// NodeClock (use_sim_time): the system clock, sim time from topics::kClock, heartbeats stamped
// by it, and use_sim_time resolved from the parameter file, DVPF_USE_SIM_TIME and the flag.
#include "dvpf/node/node_clock.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "dvpf/node/node_support.hpp"
#include "dvpf/transport/inprocess.hpp"
#include "dvpf/transport/topics.hpp"

namespace dvpf::node {
namespace {

using namespace std::chrono_literals;

// In-process buses are per process and domain: ids of this file only.
constexpr int kDomainSimTime = 71;
constexpr int kDomainHeartbeat = 72;
constexpr int kDomainDrivenHeartbeat = 73;

// Tests that the default clock is the system clock and has always started.
TEST(NodeClockTest, SystemClockReadsTheSystemTime) {
  const NodeClock c;
  EXPECT_FALSE(c.sim());
  const std::int64_t before = system_now_ns();
  const std::int64_t now = c.now_ns();
  const std::int64_t after = system_now_ns();
  EXPECT_GE(now, before);
  EXPECT_LE(now, after);
  EXPECT_TRUE(c.wait_started(0ns));
  EXPECT_EQ(c.received(), 0U);
  EXPECT_FALSE(NodeClock::system().sim());
}

// Tests that sim time is 0 until the first clock message, then the last one received
// (also when it goes back, as a looped replay does); an invalid clock message is dropped.
TEST(NodeClockTest, SimTimeFollowsTheClockTopic) {
  auto a = transport::make_inprocess_participant(kDomainSimTime);
  auto b = transport::make_inprocess_participant(kDomainSimTime);
  const NodeClock c(*b);
  EXPECT_TRUE(c.sim());
  EXPECT_EQ(c.now_ns(), 0);
  EXPECT_FALSE(c.wait_started(10ms));
  auto pub = a->create_publisher<msg::Clock>(topics::kClock, topics::clock_qos());
  ASSERT_TRUE(pub->wait_for_subscribers(1, 5s));
  EXPECT_EQ(c.matched_publishers(), 1);
  pub->publish(msg::Clock{5'000'000'000});
  ASSERT_TRUE(c.wait_started(5s));
  EXPECT_EQ(c.now_ns(), 5'000'000'000);
  pub->publish(msg::Clock{3'000'000'000});  // back: followed
  EXPECT_EQ(c.now_ns(), 3'000'000'000);
  pub->publish(msg::Clock{-1});  // invalid: dropped
  EXPECT_EQ(c.now_ns(), 3'000'000'000);
  EXPECT_EQ(c.received(), 2U);
}

// Tests that a heartbeat is stamped with the node's clock: sim time when it runs on sim time.
TEST(NodeClockTest, HeartbeatsAreStampedWithSimTime) {
  auto a = transport::make_inprocess_participant(kDomainHeartbeat);
  auto b = transport::make_inprocess_participant(kDomainHeartbeat);
  const NodeClock c(*b);
  auto clock_pub = a->create_publisher<msg::Clock>(topics::kClock, topics::clock_qos());
  ASSERT_TRUE(clock_pub->wait_for_subscribers(1, 5s));
  clock_pub->publish(msg::Clock{7'000'000'123});
  ASSERT_TRUE(c.wait_started(5s));
  auto sub = a->create_subscriber<msg::Heartbeat>(topics::kHeartbeat, topics::heartbeat_qos());
  HeartbeatPublisher hb(*b, "clocked", 50.0, {}, c);
  const auto m = sub->wait_take(10s);
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->header.stamp_ns, 7'000'000'123);
  EXPECT_EQ(m->node_name, "clocked");
}

// Tests that a driven heartbeat publisher beats only when told, with the given stamp, health
// and detail, and counts its beats from 1 as the threaded one does.
TEST(NodeClockTest, DrivenHeartbeatBeatsWhenToldWithTheGivenStamp) {
  auto a = transport::make_inprocess_participant(kDomainDrivenHeartbeat);
  auto b = transport::make_inprocess_participant(kDomainDrivenHeartbeat);
  auto sub = a->create_subscriber<msg::Heartbeat>(topics::kHeartbeat, topics::heartbeat_qos());
  HeartbeatPublisher hb(*b, "driven", HeartbeatPublisher::Driven{});
  EXPECT_FALSE(sub->wait_take(200ms).has_value());  // no thread: nothing without beat()
  EXPECT_EQ(hb.published(), 0U);
  ASSERT_TRUE(hb.beat(42, msg::Health::kWarn, "first"));
  ASSERT_TRUE(hb.beat(7, msg::Health::kError, "second"));  // the owner's time, not a clock
  const auto m1 = sub->wait_take(5s);
  const auto m2 = sub->wait_take(5s);
  ASSERT_TRUE(m1.has_value());
  ASSERT_TRUE(m2.has_value());
  EXPECT_EQ(m1->header.stamp_ns, 42);
  EXPECT_EQ(m1->node_name, "driven");
  EXPECT_EQ(m1->counter, 1U);
  EXPECT_EQ(m1->health, static_cast<std::uint8_t>(msg::Health::kWarn));
  EXPECT_EQ(m1->detail, "first");
  EXPECT_EQ(m2->header.stamp_ns, 7);
  EXPECT_EQ(m2->counter, 2U);
  EXPECT_EQ(m2->health, static_cast<std::uint8_t>(msg::Health::kError));
  EXPECT_EQ(hb.published(), 2U);
}

/// Sets an environment variable for the scope (unset: nullptr), restoring it after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) {
      old_ = old;
      had_ = true;
    }
    if (value) {
      setenv(name, value, 1);
    } else {
      unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (had_) {
      setenv(name_, old_.c_str(), 1);
    } else {
      unsetenv(name_);
    }
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

// Tests that use_sim_time comes from the parameter file, then DVPF_USE_SIM_TIME (either way),
// then --use-sim-time, and that a bad environment value is refused naming the variable.
TEST(NodeClockTest, UseSimTimeFromParamsEnvironmentAndFlag) {
  const YamlReader r("node.yaml");
  CommonParams p = CommonParams::named("n");
  r.get_common(r.load("use_sim_time: true\n"), &p);
  EXPECT_TRUE(p.use_sim_time);
  EXPECT_NE(common_to_yaml(p).find("use_sim_time: true"), std::string::npos);
  EXPECT_THROW(r.get_common(r.load("use_sim_time: sometimes\n"), &p), ParamsError);

  const char* argv[] = {"prog"};
  NodeCommandLine cl;
  cl.argc = 1;
  cl.argv = argv;
  {
    ScopedEnv env("DVPF_USE_SIM_TIME", nullptr);
    CommonParams q = CommonParams::named("n");
    (void)cl.participant_options(q);
    EXPECT_FALSE(q.use_sim_time);
    q.use_sim_time = true;  // from the file
    (void)cl.participant_options(q);
    EXPECT_TRUE(q.use_sim_time);
  }
  {
    ScopedEnv env("DVPF_USE_SIM_TIME", "off");  // the environment overrides the file
    CommonParams q = CommonParams::named("n");
    q.use_sim_time = true;
    (void)cl.participant_options(q);
    EXPECT_FALSE(q.use_sim_time);
    cl.use_sim_time = true;  // the flag wins
    (void)cl.participant_options(q);
    EXPECT_TRUE(q.use_sim_time);
    cl.use_sim_time = false;
  }
  {
    ScopedEnv env("DVPF_USE_SIM_TIME", "1");
    CommonParams q = CommonParams::named("n");
    (void)cl.participant_options(q);
    EXPECT_TRUE(q.use_sim_time);
  }
  {
    ScopedEnv env("DVPF_USE_SIM_TIME", "maybe");
    CommonParams q = CommonParams::named("n");
    try {
      (void)cl.participant_options(q);
      ADD_FAILURE() << "no ParamsError";
    } catch (const ParamsError& e) {
      EXPECT_NE(std::string(e.what()).find("DVPF_USE_SIM_TIME='maybe'"), std::string::npos)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace dvpf::node
