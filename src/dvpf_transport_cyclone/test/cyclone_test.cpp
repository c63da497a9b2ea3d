#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "convert.hpp"
#include "dvpf/testing/message_types.hpp"
#include "dvpf/testing/messages.hpp"
#include "dvpf/transport/cyclone.hpp"
#include "dvpf/transport/domain_lease.hpp"

namespace dvpf::transport::cyclone {
namespace {

using namespace std::chrono_literals;

template <class T>
class CycloneConvertTest : public ::testing::Test {};
using AllTypes = msg::testing::MessageTopicTypes;
TYPED_TEST_SUITE(CycloneConvertTest, AllTypes);

// Tests that neutral -> C -> neutral keeps every field, for empty and non-empty sequences.
TYPED_TEST(CycloneConvertTest, RoundTripKeepsEveryField) {
  for (std::size_t len : {std::size_t{0}, std::size_t{1}, std::size_t{9}}) {
    const TypeParam m = msg::testing::random_message<TypeParam>(11 + len, len);
    Arena arena;
    typename CType<TypeParam>::type c{};
    to_c(m, c, arena);
    TypeParam back;
    from_c(c, back);
    EXPECT_EQ(msg::testing::first_difference(m, back), "") << "sequence length " << len;
  }
}

// Tests a Cyclone-only loopback on a private domain: write, read, compare.
TEST(CycloneParticipantTest, LoopbackPose) {
  const DomainLease lease;
  ParticipantOptions o;
  o.domain_id = lease.id();
  auto p = make_participant(o);
  EXPECT_EQ(p->vendor(), "cyclonedds");
  auto sub = p->create_subscriber<msg::PoseStamped>("dvpf/test/pose", Qos::status());
  auto pub = p->create_publisher<msg::PoseStamped>("dvpf/test/pose", Qos::status());
  ASSERT_TRUE(pub->wait_for_subscribers(1, 5s));
  const auto m = msg::testing::random_message<msg::PoseStamped>(3);
  ASSERT_TRUE(pub->publish(m));
  auto got = sub->wait_take(5s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(msg::testing::first_difference(m, *got), "");
}

// Tests that a command subscriber counts missed deadlines once the publisher goes quiet.
TEST(CycloneParticipantTest, CommandDeadlineMissIsCounted) {
  const DomainLease lease;
  ParticipantOptions o;
  o.domain_id = lease.id();
  auto p = make_participant(o);
  auto sub = p->create_subscriber<msg::VelocityCommand>("dvpf/test/cmd", Qos::command(50ms));
  auto pub = p->create_publisher<msg::VelocityCommand>("dvpf/test/cmd", Qos::command(50ms));
  ASSERT_TRUE(pub->wait_for_subscribers(1, 5s));
  ASSERT_TRUE(pub->publish(msg::VelocityCommand{}));
  ASSERT_TRUE(sub->wait_take(5s).has_value());
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (sub->stats().deadline_missed == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_GT(sub->stats().deadline_missed, 0U);
}

}  // namespace
}  // namespace dvpf::transport::cyclone
