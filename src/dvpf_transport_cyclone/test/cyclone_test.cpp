#include <gtest/gtest.h>

#include <chrono>

#include "convert.hpp"
#include "dvpf/testing/message_types.hpp"
#include "dvpf/testing/messages.hpp"
#include "dvpf/testing/participant_checks.hpp"
#include "dvpf/transport/cyclone.hpp"

namespace dvpf::transport::cyclone {
namespace {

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

// The participant checks every backend passes (dvpf/testing/participant_checks.hpp).
TEST(CycloneParticipantTest, LoopbackPose) {
  testing::expect_loopback_pose(&make_participant, "cyclonedds");
}
TEST(CycloneParticipantTest, CommandDeadlineMissIsCounted) {
  testing::expect_deadline_miss_counted(&make_participant);
}
// Not checked here: expect_topic_type_mismatch_throws. Cyclone DDS (0.10) accepts a second type
// on a topic name within one participant, where Fast DDS refuses it: the transport does not
// make the two agree (found when the checks were shared; behaviour unchanged).

}  // namespace
}  // namespace dvpf::transport::cyclone
