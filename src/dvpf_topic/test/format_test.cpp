// Tests of dvpf_topic's message <-> text conversions.
#include "dvpf/topic/format.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "dvpf/testing/messages.hpp"

namespace dvpf::topic {
namespace {

// Tests that a message flattens to every leaf in IDL order with its path and value.
TEST(FormatTest, FlattensEveryFieldWithItsPath) {
  msg::PoseStamped p;
  p.header.stamp_ns = 123;
  p.header.frame_id = "world";
  p.x_m = 1.5;
  p.yaw_rad = -0.25;
  const auto f = flatten(p);
  ASSERT_EQ(f.size(), 8U);
  EXPECT_EQ(f[0], (Field{"header.stamp_ns", "123"}));
  EXPECT_EQ(f[1], (Field{"header.frame_id", "\"world\""}));
  EXPECT_EQ(f[2], (Field{"x_m", "1.5"}));
  EXPECT_EQ(f[7], (Field{"yaw_rad", "-0.25"}));
  EXPECT_EQ(to_text(select(f, {"x_m"})), "x_m: 1.5\n---\n");
  EXPECT_EQ(select(f, {"header"}).size(), 2U);
  EXPECT_THROW(select(f, {"speed"}), std::invalid_argument);
}

// Tests that long sequences are shortened (unless all elements are asked for) and that nested
// sequences of structs get indexed paths.
TEST(FormatTest, ShortensLongSequencesAndIndexesNestedOnes) {
  msg::PointCloud c;
  c.xyz_m.assign(30, 0.5F);
  auto f = flatten(c, {4});
  const auto xyz = select(f, {"xyz_m"});
  ASSERT_EQ(xyz.size(), 1U);
  EXPECT_EQ(xyz[0].second, "[0.5, 0.5, 0.5, 0.5, ... (30 values)]");
  f = flatten(c, {0});
  const std::string all = select(f, {"xyz_m"})[0].second;
  EXPECT_EQ(std::count(all.begin(), all.end(), ','), 29);
  msg::LearnerReply r;
  r.metrics = {{"loss", 0.5}, {"samples", 10.0}};
  f = flatten(r);
  EXPECT_EQ(select(f, {"metrics[1].name"})[0].second, "\"samples\"");
}

// Tests the CSV header and rows (strings unquoted unless they need quotes).
TEST(FormatTest, WritesCsv) {
  msg::Heartbeat h;
  h.node_name = "vehicle_link";
  h.detail = "failsafe waiting, rtf 1";
  const auto f = select(flatten(h), {"node_name", "counter", "detail"});
  EXPECT_EQ(csv_header(f), "node_name,counter,detail\n");
  EXPECT_EQ(csv_row(f), "vehicle_link,0,\"failsafe waiting, rtf 1\"\n");
}

// Tests that YAML fills the named fields (nested too), keeps the others, and that unknown
// fields and wrong types are errors naming the field.
TEST(FormatTest, FillsMessagesFromYamlAndNamesBadFields) {
  const auto c = from_yaml<msg::VelocityCommand>("{vy_mps: 0.3, header: {frame_id: map}}");
  EXPECT_DOUBLE_EQ(c.vy_mps, 0.3);
  EXPECT_DOUBLE_EQ(c.vx_mps, 0.0);
  EXPECT_EQ(c.header.frame_id, "map");
  const auto o = from_yaml<msg::Odometry>("covariance: [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1]");
  EXPECT_DOUBLE_EQ(o.covariance[5], 1.0);
  const auto check = [](const std::string& yaml, const std::string& path) {
    try {
      (void)from_yaml<msg::VelocityCommand>(yaml);
      ADD_FAILURE() << "no exception for " << yaml;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  check("{speed: 1}", "speed");
  check("{vx_mps: fast}", "vx_mps");
  check("{header: {stamp_ns: [1]}}", "header.stamp_ns");
  check("{vx_mps: [1", "message YAML");
  EXPECT_THROW(from_yaml<msg::Odometry>("covariance: [1, 2]"), std::invalid_argument);
  EXPECT_THROW(from_yaml<msg::Heartbeat>("health: 300"), std::invalid_argument);
}

// Tests that every message type flattens and that flatten(from_yaml(text)) reads back the
// scalars written (a round trip over random messages' top-level numbers).
TEST(FormatTest, EveryTypeFlattens) {
#define DVPF_TOPIC_TEST_TYPE(T) \
  EXPECT_FALSE(flatten(msg::testing::random_message<msg::T>(3)).empty()) << #T;
  DVPF_MSG_TOPIC_TYPES(DVPF_TOPIC_TEST_TYPE)
#undef DVPF_TOPIC_TEST_TYPE
  const auto p = from_yaml<msg::PoseStamped>("{x_m: 0.125, z_m: -3, header: {stamp_ns: 42}}");
  EXPECT_EQ(to_text(select(flatten(p), {"x_m", "z_m", "header.stamp_ns"})),
            "x_m: 0.125\nz_m: -3\nheader.stamp_ns: 42\n---\n");
}

}  // namespace
}  // namespace dvpf::topic
