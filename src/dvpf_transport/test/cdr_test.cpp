// Tests of the neutral CDR codec (dvpf/msg/cdr.hpp). Byte-for-byte agreement with both
// vendors' generated serializers is tested in test/cross_vendor/raw_test.cpp.
#include "dvpf/msg/cdr.hpp"

#include <gtest/gtest.h>

#include "dvpf/testing/messages.hpp"

namespace dvpf::msg {
namespace {

// Tests the layout of a small message against bytes worked out by hand from the CDR rules.
TEST(CdrTest, EncodesTheDocumentedLayout) {
  VelocityCommand c;
  c.header.stamp_ns = 0x0102030405060708;
  c.header.frame_id = "w";
  c.vx_mps = 1.0;
  const std::vector<std::uint8_t> b = cdr::encode(c);
  const std::vector<std::uint8_t> expected = {
      0x00, 0x01, 0x00, 0x00,                          // CDR little endian
      0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01,  // stamp_ns at body offset 0
      0x02, 0x00, 0x00, 0x00, 'w',  0x00,              // frame_id: length 2 incl. NUL
      0x00, 0x00,                                      // pad to body offset 16
      0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0xf0, 0x3f,  // vx_mps = 1.0
  };
  ASSERT_GE(b.size(), expected.size());
  EXPECT_EQ(std::vector<std::uint8_t>(b.begin(), b.begin() + expected.size()), expected);
  EXPECT_EQ(b.size(), expected.size() + 3 * 8);  // vy, vz, yaw rate
}

// Tests that every message type decodes to what was encoded (random contents, sequences of
// several lengths), big-endian input included.
TEST(CdrTest, RoundTripsEveryType) {
  for (std::size_t len : {0U, 1U, 7U}) {
#define DVPF_CDR_TEST_TYPE(T)                                                  \
  {                                                                            \
    const T m = testing::random_message<T>(11 + len, len);                     \
    const T back = cdr::decode<T>(cdr::encode(m));                             \
    EXPECT_EQ(testing::first_difference(m, back), "") << #T << " len " << len; \
  }
    DVPF_MSG_TOPIC_TYPES(DVPF_CDR_TEST_TYPE)
#undef DVPF_CDR_TEST_TYPE
  }
  // Big endian: a uint32 sequence count and a double, written by hand.
  const std::vector<std::uint8_t> be = {0x00, 0x00, 0x00, 0x00,              // CDR big endian
                                        0,    0,    0,    0,    0, 0, 0, 5,  // stamp_ns 5
                                        0,    0,    0,    1,    0,           // frame_id ""
                                        0,    0,    0,  // pad to body offset 16
                                        0x3f, 0xf0, 0,    0,    0, 0, 0, 0};  // x_m = 1.0
  std::vector<std::uint8_t> pose = be;
  pose.resize(pose.size() + 5 * 8, 0);
  const PoseStamped p = cdr::decode<PoseStamped>(pose);
  EXPECT_EQ(p.header.stamp_ns, 5);
  EXPECT_DOUBLE_EQ(p.x_m, 1.0);
}

// Tests that truncated or corrupt bytes are errors (never a crash or a huge allocation).
TEST(CdrTest, RejectsTruncatedAndCorruptBytes) {
  const auto m = testing::random_message<PointCloud>(5, 4);
  const std::vector<std::uint8_t> b = cdr::encode(m);
  for (std::size_t n = 0; n < b.size(); ++n) {
    EXPECT_THROW(cdr::decode<PointCloud>(std::span(b.data(), n)), cdr::DecodeError) << n;
  }
  std::vector<std::uint8_t> bad = b;
  bad[0] = 0x01;  // not plain CDR
  EXPECT_THROW(cdr::decode<PointCloud>(bad), cdr::DecodeError);
  PointCloud big;
  std::vector<std::uint8_t> huge = cdr::encode(big);
  huge[huge.size() - 8] = 0xff;  // xyz_m count 0xff...: more than the bytes left
  huge[huge.size() - 7] = 0xff;
  EXPECT_THROW(cdr::decode<PointCloud>(huge), cdr::DecodeError);
  std::vector<std::uint8_t> padded = b;
  padded.insert(padded.end(), {0, 0, 0});  // trailing padding (Cyclone) is fine
  EXPECT_EQ(testing::first_difference(m, cdr::decode<PointCloud>(padded)), "");
}

}  // namespace
}  // namespace dvpf::msg
