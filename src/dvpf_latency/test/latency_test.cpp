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
