#include <gtest/gtest.h>

#include <chrono>

#include "convert.hpp"
#include "dvpf/testing/message_types.hpp"
#include "dvpf/testing/messages.hpp"
#include "dvpf/transport/domain_lease.hpp"
#include "dvpf/transport/fastdds.hpp"

namespace dvpf::transport::fastdds {
namespace {

using namespace std::chrono_literals;

template <class T>
class FastDdsConvertTest : public ::testing::Test {};
using AllTypes = msg::testing::MessageTopicTypes;
TYPED_TEST_SUITE(FastDdsConvertTest, AllTypes);

// Tests that neutral -> generated -> neutral keeps every field, for empty and non-empty sequences.
TYPED_TEST(FastDdsConvertTest, RoundTripKeepsEveryField) {
  for (std::size_t len : {std::size_t{0}, std::size_t{1}, std::size_t{9}}) {
    const TypeParam m = msg::testing::random_message<TypeParam>(11 + len, len);
    typename FdType<TypeParam>::type c;
    to_fd(m, c);
    TypeParam back;
    from_fd(c, back);
    EXPECT_EQ(msg::testing::first_difference(m, back), "") << "sequence length " << len;
  }
}

// Tests a Fast DDS-only loopback on a private domain: write, read, compare.
TEST(FastDdsParticipantTest, LoopbackPose) {
  const DomainLease lease;
  ParticipantOptions o;
  o.domain_id = lease.id();
  auto p = make_participant(o);
  EXPECT_EQ(p->vendor(), "fastdds");
  auto sub = p->create_subscriber<msg::PoseStamped>("dvpf/test/pose", Qos::status());
  auto pub = p->create_publisher<msg::PoseStamped>("dvpf/test/pose", Qos::status());
  ASSERT_TRUE(pub->wait_for_subscribers(1, 5s));
  const auto m = msg::testing::random_message<msg::PoseStamped>(3);
  ASSERT_TRUE(pub->publish(m));
  auto got = sub->wait_take(5s);
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(msg::testing::first_difference(m, *got), "");
}

// Tests that reusing a topic name with another type is reported as a TransportError.
TEST(FastDdsParticipantTest, TopicTypeMismatchThrows) {
  const DomainLease lease;
  ParticipantOptions o;
  o.domain_id = lease.id();
  auto p = make_participant(o);
  auto pub = p->create_publisher<msg::PoseStamped>("dvpf/test/t", Qos::sensor());
  EXPECT_THROW(p->create_subscriber<msg::Heartbeat>("dvpf/test/t", Qos::sensor()), TransportError);
}

}  // namespace
}  // namespace dvpf::transport::fastdds
