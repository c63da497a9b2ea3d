#include <gtest/gtest.h>

#include <chrono>

#include "convert.hpp"
#include "dvpf/testing/message_types.hpp"
#include "dvpf/testing/messages.hpp"
#include "dvpf/testing/participant_checks.hpp"
#include "dvpf/transport/fastdds.hpp"

namespace dvpf::transport::fastdds {
namespace {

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

// The participant checks every backend passes (dvpf/testing/participant_checks.hpp).
TEST(FastDdsParticipantTest, LoopbackPose) {
  testing::expect_loopback_pose(&make_participant, "fastdds");
}
TEST(FastDdsParticipantTest, CommandDeadlineMissIsCounted) {
  testing::expect_deadline_miss_counted(&make_participant);
}
TEST(FastDdsParticipantTest, TopicTypeMismatchThrows) {
  testing::expect_topic_type_mismatch_throws(&make_participant);
}

}  // namespace
}  // namespace dvpf::transport::fastdds
