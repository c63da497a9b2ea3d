#include "dvpf/latency/latency.hpp"

#include <gtest/gtest.h>

namespace dvpf::latency {
namespace {

// Tests that commands are matched to their pose once, and unknown stamps are counted.
TEST(LatencyTest, MatchesCommandsToPoses) {
  LatencyMatcher m(2);
  m.on_pose(100, 1'000);
  m.on_pose(200, 2'000);
  EXPECT_TRUE(m.on_command(100, 51'000));
  EXPECT_FALSE(m.on_command(100, 52'000));  // duplicate
  m.on_pose(300, 3'000);                    // evicts 100
  EXPECT_FALSE(m.on_command(999, 4'000));
  ASSERT_EQ(m.latencies_us().size(), 1U);
  EXPECT_DOUBLE_EQ(m.latencies_us()[0], 50.0);
  EXPECT_EQ(m.duplicates(), 1U);
  EXPECT_EQ(m.unmatched(), 1U);
}

// Tests the split into hops: pose -> belief once per stamp, belief -> command only for commands
// whose belief came first; the hops add up to the end-to-end figure.
TEST(LatencyTest, SplitsThePathIntoTrackerAndPlannerHops) {
  LatencyMatcher m(8);
  m.on_pose(100, 1'000);
  m.on_pose(200, 2'000);
  EXPECT_TRUE(m.on_belief(100, 31'000));
  EXPECT_TRUE(m.on_belief(100, 35'000));  // a second belief of the same pose: not counted
  EXPECT_FALSE(m.on_belief(999, 36'000));
  EXPECT_TRUE(m.on_command(100, 81'000));
  EXPECT_TRUE(m.on_command(200, 12'000));  // no belief seen (pose mode): end to end only
  ASSERT_EQ(m.pose_to_belief_us().size(), 1U);
  ASSERT_EQ(m.belief_to_command_us().size(), 1U);
  ASSERT_EQ(m.latencies_us().size(), 2U);
  EXPECT_DOUBLE_EQ(m.pose_to_belief_us()[0], 30.0);
  EXPECT_DOUBLE_EQ(m.belief_to_command_us()[0], 50.0);
  EXPECT_DOUBLE_EQ(m.latencies_us()[0], m.pose_to_belief_us()[0] + m.belief_to_command_us()[0]);
  EXPECT_DOUBLE_EQ(m.latencies_us()[1], 10.0);
}

// Tests nearest-rank percentiles.
TEST(LatencyTest, SummarizesWithNearestRank) {
  std::vector<double> v;
  for (int i = 1; i <= 100; ++i) v.push_back(i);
  const LatencySummary s = summarize_latencies(v);
  EXPECT_EQ(s.samples, 100U);
  EXPECT_DOUBLE_EQ(s.median_us, 50.0);
  EXPECT_DOUBLE_EQ(s.p99_us, 99.0);
  EXPECT_DOUBLE_EQ(s.max_us, 100.0);
  EXPECT_EQ(summarize_latencies({}).samples, 0U);
}

}  // namespace
}  // namespace dvpf::latency
