// Tests of the throttled-log rule (log_throttle.hpp).
#include "dvpf/node/log_throttle.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace dvpf::node {
namespace {

// Tests that the first N occurrences are logged, then exactly every M-th, and never the 0th.
TEST(LogThrottleTest, FirstInFullThenEveryMth) {
  const LogThrottle t(10, 100);
  EXPECT_FALSE(t.logged(0));
  for (std::uint64_t n = 1; n <= 10; ++n) EXPECT_TRUE(t.logged(n)) << n;
  std::vector<std::uint64_t> after;
  for (std::uint64_t n = 11; n <= 1000; ++n) {
    if (t.logged(n)) after.push_back(n);
  }
  EXPECT_EQ(after, (std::vector<std::uint64_t>{100, 200, 300, 400, 500, 600, 700, 800, 900, 1000}));
}

// Tests the switch note: only on the last occurrence logged in full, naming the period.
TEST(LogThrottleTest, SwitchNoteOnTheLastOccurrenceInFull) {
  const LogThrottle t(5, 1000);
  EXPECT_EQ(t.switch_note(5), "; logging every 1000th from now on");
  EXPECT_EQ(t.switch_note(4), "");
  EXPECT_EQ(t.switch_note(6), "");
  EXPECT_EQ(t.switch_note(1000), "");
  EXPECT_EQ(LogThrottle(0, 100).switch_note(0), "");
  EXPECT_EQ(LogThrottle(3, 0).switch_note(3), "; not logging further ones");
}

// Tests the edge cases: first 0 logs only the multiples; every 0 stops after the first N;
// first >= every logs every occurrence up to first.
TEST(LogThrottleTest, EdgeCases) {
  const LogThrottle none_in_full(0, 3);
  EXPECT_FALSE(none_in_full.logged(1));
  EXPECT_FALSE(none_in_full.logged(2));
  EXPECT_TRUE(none_in_full.logged(3));
  EXPECT_TRUE(none_in_full.logged(6));
  const LogThrottle never_after(2, 0);
  EXPECT_TRUE(never_after.logged(2));
  EXPECT_FALSE(never_after.logged(3));
  EXPECT_FALSE(never_after.logged(1'000'000));
  const LogThrottle overlap(200, 100);
  for (std::uint64_t n = 1; n <= 200; ++n) EXPECT_TRUE(overlap.logged(n)) << n;
  EXPECT_FALSE(overlap.logged(201));
  EXPECT_TRUE(overlap.logged(300));
  EXPECT_TRUE(LogThrottle(1, 1).logged(12345));  // every 1st: everything
}

// Tests that count() keeps its own counter and agrees with logged().
TEST(LogThrottleTest, CountKeepsItsOwnCounter) {
  LogThrottle t(20, 100);
  std::uint64_t logged = 0;
  for (int i = 0; i < 1000; ++i) logged += t.count() ? 1 : 0;
  EXPECT_EQ(t.occurrences(), 1000U);
  EXPECT_EQ(logged, 30U);  // 1..20, then 100, 200, ..., 1000
}

}  // namespace
}  // namespace dvpf::node
